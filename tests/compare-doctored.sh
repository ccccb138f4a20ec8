#!/bin/sh
# compare must FAIL (exit 2) on doctored inputs (run by tests/validate.sh
# after a validation run, from the renders it made):
#   - the quadrics scene's probe file with one hit moved by 1e-2 in x, and
#     with one moved by 10x the largest tolerance compare itself reports
#     (read from its output, so a compare whose tolerance grew 1000x fails
#     here), and with a `miss` in place of its first clear hit;
#   - its shadow mask re-rendered with an extra hidden sphere that casts a
#     shadow the scene does not have;
#   - the mirror mask of Example 1.12 and the refraction mask of Example
#     1.13 re-rendered with the picture moved by 3 pixels (the camera's
#     direction turned by 3 pixel widths along its right vector).
#   - the effects (compare/cmp_effect.c): Example 1.10's shadow with one
#     shadow vertex moved (the caster's p4 moved by 1, its shadow p'_4 by
#     about 12 pixels) and Example 1.12's mirror image with one image point
#     moved (p1 moved by 0.3, its image by about 5 pixels): compare must
#     fail, and by the effect check itself (a FAIL line of fx-shadow /
#     fx-mirror), against the renders of the true scenes.
# The metric-by-metric doctoring at 0.5x and 10x of each limit is in
# tests/test_compare_limits.c and tests/test_compare_masks.c.
# usage: sh tests/compare-doctored.sh RAYLAB WORKDIR
set -u
RAYLAB=$1 WORK=$2
scene=scenes/quadrics.rl
dir=$WORK/quadrics
[ -f "$dir/pov/probe.hits" ] || { echo "doctored: no quadrics probe output in $dir; skipped"; exit 0; }
bad=0

# expect_fail LABEL SCENE OUT ARGS...: compare must exit 2
expect_fail() {
  label=$1 sc=$2 out=$3; shift 3
  "$RAYLAB" compare "$sc" "$@" > "$out" 2>&1
  rc=$?
  if [ $rc = 2 ]; then echo "doctored $label: FAIL, exit 2, as it must"
  else echo "doctored $label: compare exited $rc, not 2"; cat "$out"; bad=1; fi
}

awk 'done != 1 && $1 != "miss" { $1 = sprintf("%.15f", $1 + 1e-2); done = 1 } { print }' \
  "$dir/pov/probe.hits" > "$dir/doctored.hits"
expect_fail "probe file (one hit moved by 1e-2)" "$scene" "$dir/doctored-probe.txt" --probe-file "$dir/doctored.hits"

tol=$("$RAYLAB" compare "$scene" --probe-file "$dir/pov/probe.hits" 2>/dev/null |
  sed -n 's/.*solver err = [^ ]* \.\. \([^;]*\);.*/\1/p')
if [ -n "$tol" ]; then
  awk -v d="$tol" 'done != 1 && $1 != "miss" { $1 = sprintf("%.15f", $1 + 10 * d); done = 1 } { print }' \
    "$dir/pov/probe.hits" > "$dir/doctored10.hits"
  expect_fail "probe file (one hit moved by 10 x $tol, compare's largest tolerance)" "$scene" \
    "$dir/doctored-probe10.txt" --probe-file "$dir/doctored10.hits"
else
  echo "doctored: compare printed no tolerance"; bad=1
fi
awk 'done != 1 && $1 != "miss" { print "miss"; done = 1; next } { print }' "$dir/pov/probe.hits" > "$dir/doctored-miss.hits"
expect_fail "probe file (a miss in place of the first hit)" "$scene" "$dir/doctored-miss.txt" \
  --probe-file "$dir/doctored-miss.hits"

# render_doctored DIR PASS SIZE SED-SCRIPT|- EXTRA: re-render a pass's SDL
render_doctored() {
  d=$(mktemp -d)
  { cat "$1/$2.pov"; printf '%s\n' "$5"; } > "$d/in.pov"
  if [ "$4" != 0 ]; then
    # turn the direction by k pixel widths: direction + (k / W) right
    awk -v k="$4" -v w="${3%x*}" '
      function vec(s, a) { gsub(/[<>,]/, " ", s); split(s, a, " "); }
      /^  right </ { r = $0 } { line[NR] = $0 }
      END { sub(/^  right /, "", r);
            for (i = 1; i <= NR; i++) {
              if (line[i] ~ /^  direction </) { s = line[i]; sub(/^  direction /, "", s); vec(s, dv); vec(r, rv)
                printf "  direction <%.17g, %.17g, %.17g>\n", dv[1] + k / w * rv[2], dv[2] + k / w * rv[3], dv[3] + k / w * rv[4] }
              else print line[i] } }' "$d/in.pov" > "$d/in2.pov" && mv "$d/in2.pov" "$d/in.pov"
  fi
  (cd "$d" && povray +Iin.pov +Oout.png -D -A +FN16 File_Gamma=1.0 -GA +W"${3%x*}" +H"${3#*x}" > log 2>&1)
  echo "$d"
}

if [ -f "$dir/shadow.pov" ] && [ -f "$dir/pov/shadow.png" ]; then
  size=$(awk '$1 == "shadow" { print $2 }' "$dir/needs")
  d=$(render_doctored "$dir" shadow "$size" 0 \
    "sphere { <-4, 1.2, -4>, 0.8 no_image texture { pigment { rgb 1 } } }")
  expect_fail "shadow mask (an extra shadow)" "$scene" "$dir/doctored-shadow.txt" --image shadow="$d/out.png"
  rm -rf "$d"
fi

for sp in example-1.12:mirror example-1.13:refraction; do
  s=${sp%:*} p=${sp#*:} sd=$WORK/${sp%:*}
  [ -f "$sd/$p.pov" ] || continue
  size=$(awk -v p="$p" '$1 == p { print $2 }' "$sd/needs")
  d=$(render_doctored "$sd" "$p" "$size" 3 "")
  expect_fail "$p mask of $s moved by 3 pixels" "scenes/$s.rl" "$sd/doctored-$p.txt" --image "$p=$d/out.png"
  rm -rf "$d"
done
# doctor_vertex SCENE N DX: the scene with the N-th `vertex` line's x moved by DX
doctor_vertex() {
  awk -v n="$2" -v dx="$3" '$1 == "vertex" && ++k == n { $2 = $2 + dx } { print }' "$1"
}
for sv in example-1.10:shadow:4:1 example-1.12:mirror:1:0.3; do
  s=${sv%%:*} rest=${sv#*:}; p=${rest%%:*} rest=${rest#*:}; v=${rest%:*} dx=${rest#*:}
  sd=$WORK/$s png=$(awk -v p="$p" '$2 == p { print $3 }' "$sd/outputs" 2>/dev/null)
  [ -n "$png" ] && [ -f "$png" ] || continue
  doctor_vertex "scenes/$s.rl" "$v" "$dx" > "$sd/doctored-fx.rl"
  expect_fail "$s $p effect with vertex $v moved by $dx" "$sd/doctored-fx.rl" "$sd/doctored-fx.txt" --image "$p=$png"
  if ! grep -q "FAIL  fx-$p" "$sd/doctored-fx.txt"; then
    echo "doctored $s effect: the fx-$p check did not fail"; bad=1
  fi
done
exit $bad
