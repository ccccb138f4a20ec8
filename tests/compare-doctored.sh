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
#   - each metric at its limit, on the real renders: a doctored input at about
#     10x the limit must FAIL that very metric (a FAIL line of it, so a
#     loosened limit shows even when other checks fail too), one at 0.5x must
#     not: probe hit distance (a quadric hit and an isosurface hit moved along
#     the ray by 10x and 0.5x the limit written below, not read from compare),
#     normal angle (a normal turned by 10x and 0.5x the 1e-9 rad floor), IoU
#     and outline mean and max (a mask turned by 10 and by 0.5 pixels), the
#     count of differing pixels (a one-pixel strip at the last row and at the
#     last column), the position error (one position sample 10 quanta off),
#     a `miss` in place of a clear isosurface hit.
# The same metrics are doctored in memory in tests/test_compare_limits.c and
# tests/test_compare_masks.c (make test).
#
# The limits the 10x inputs are built from are the documented ones
# (docs/validate.md), written here and not read from compare, so a compare
# whose tolerance grew fails: an isosurface hit is good to POV-Ray's
# `accuracy` (read from the probe SDL); a closed-form quadric hit of the
# quadrics scene to QUAD_TOL (1e-11: ten times the largest tolerance compare
# allows there today, 1.07e-12; POV-Ray's double-precision closed form
# rounds to about 1e-14 at this scene's unit scale); a parametric hit of
# Example 1.8 to PARAM_TOL (1e-2: ten times the largest there today, 9.0e-4,
# POV-Ray's patch size at accuracy 1e-6 over the surface's gradient).
# usage: sh tests/compare-doctored.sh RAYLAB WORKDIR
set -u
RAYLAB=$1 WORK=$2
scene=scenes/quadrics.rl
dir=$WORK/quadrics
[ -f "$dir/pov/probe.hits" ] || { echo "doctored: no quadrics probe output in $dir; skipped"; exit 0; }
bad=0

DOCTOR=${DOCTOR:-$(dirname "$RAYLAB")/tests/tool_doctor}
QUAD_TOL=1e-11 PARAM_TOL=1e-2 NORMAL_FLOOR=1e-9

# expect_fail LABEL SCENE OUT ARGS...: compare must exit 2
expect_fail() {
  label=$1 sc=$2 out=$3; shift 3
  "$RAYLAB" compare "$sc" "$@" > "$out" 2>&1
  rc=$?
  if [ $rc = 2 ]; then echo "doctored $label: FAIL, exit 2, as it must"
  else echo "doctored $label: compare exited $rc, not 2"; cat "$out"; bad=1; fi
}

# expect_metric LABEL fail|pass SCENE OUT "PASS METRIC;..." ARGS...: with
# fail, compare exits 2 and prints a FAIL line of every metric named; with
# pass, no FAIL line of any of them.
expect_metric() {
  label=$1 want=$2 sc=$3 out=$4 metrics=$5; shift 5
  "$RAYLAB" compare "$sc" "$@" > "$out" 2>&1
  rc=$?
  ok=1 why=""
  [ "$want" = fail ] && [ $rc != 2 ] && ok=0 why="compare exited $rc, not 2"
  oldifs=$IFS IFS=';'
  for m in $metrics; do
    IFS=$oldifs
    set -- $m
    pass=$1; shift
    if grep -Eq "^  FAIL  $pass +$* " "$out"; then
      [ "$want" = pass ] && ok=0 why="$why; $pass $* FAILs"
    else
      [ "$want" = fail ] && ok=0 why="$why; $pass $* does not FAIL"
    fi
    IFS=';'
  done
  IFS=$oldifs
  if [ $ok = 1 ]; then
    [ "$want" = fail ] && echo "doctored $label: FAIL, exit 2, as it must (by $metrics)"
    [ "$want" = pass ] && echo "doctored $label: no FAIL of $metrics, as it must"
  else
    echo "doctored $label: ${why#; }"; grep -E "^  (FAIL|WARN) " "$out" | cut -c1-200; bad=1
  fi
}

# move_hit HITS RAYS K D: the probe output with its K-th hit (K = all: every
# hit) moved by D along its ray (the unit direction of line K + 1 of the ray
# list)
move_hit() {
  awk -v k="$3" -v d="$4" 'FNR == NR { if (FNR > 1) { gsub(/,/, " "); split($0, a, " ")
      n = sqrt(a[4] ^ 2 + a[5] ^ 2 + a[6] ^ 2); for (i = 1; i <= 3; i++) v[FNR - 1, i] = a[i + 3] / n } next }
    (k == "all" || FNR == k) && $1 != "miss" { for (i = 1; i <= 3; i++) $i = sprintf("%.15f", $i + d * v[FNR, i]) }
    { print }' "$2" "$1"
}
# turn_normal HITS K A: the K-th hit's normal turned by the angle A
turn_normal() {
  awk -v k="$2" -v a="$3" 'FNR == k { nx = $4; ny = $5; nz = $6
      # u: a unit vector normal to n (n x e, e the axis n is least along)
      if (nx * nx <= ny * ny && nx * nx <= nz * nz) { ux = 0; uy = nz; uz = -ny }
      else if (ny * ny <= nz * nz) { ux = -nz; uy = 0; uz = nx } else { ux = ny; uy = -nx; uz = 0 }
      u = sqrt(ux * ux + uy * uy + uz * uz); c = cos(a); s = sin(a)
      $4 = sprintf("%.15f", c * nx + s * ux / u); $5 = sprintf("%.15f", c * ny + s * uy / u)
      $6 = sprintf("%.15f", c * nz + s * uz / u) } { print }' "$1"
}
# first_hit HITS: the line number of the first hit
first_hit() { awk '$1 != "miss" { print NR; exit }' "$1"; }

awk 'done != 1 && $1 != "miss" { $1 = sprintf("%.15f", $1 + 1e-2); done = 1 } { print }' \
  "$dir/pov/probe.hits" > "$dir/doctored.hits"
expect_fail "probe file (one hit moved by 1e-2)" "$scene" "$dir/doctored-probe.txt" --probe-file "$dir/doctored.hits"

# compare's own tolerances on the true probe output: the largest (tol) and the
# smallest (lo, for the 0.5x inputs below)
"$RAYLAB" compare "$scene" --probe-file "$dir/pov/probe.hits" > "$dir/probe-compare.txt" 2>/dev/null
tol=$(sed -n 's/.*solver err = [^ ]* \.\. \([^;]*\);.*/\1/p' "$dir/probe-compare.txt")
lo=$(sed -n 's/.*solver err = \([^ ]*\) \.\. .*/\1/p' "$dir/probe-compare.txt")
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

# Probe metrics at their limits.  A hit off by more than its tolerance is a
# disagreement (cmp_probes.c), so that is the check the 10x inputs must fail.
hits=$dir/pov/probe.hits k=$(first_hit "$hits")
move_hit "$hits" "$dir/probe.rays" "$k" "$(awk -v t=$QUAD_TOL 'BEGIN { print 10 * t }')" > "$dir/doctored-q10.hits"
expect_metric "quadric hit moved by 10 x $QUAD_TOL" fail "$scene" "$dir/doctored-q10.txt" \
  "probes disagreements" --probe-file "$dir/doctored-q10.hits"
for sign in 1 -1; do
  move_hit "$hits" "$dir/probe.rays" "$k" "$(awk -v t="$lo" -v s=$sign 'BEGIN { print s * 0.5 * t }')" \
    > "$dir/doctored-q05.hits"
  expect_metric "quadric hit moved by $sign x 0.5 x $lo (compare's smallest tolerance)" pass "$scene" \
    "$dir/doctored-q05.txt" "probes disagreements;probes hit distance / tolerance" --probe-file "$dir/doctored-q05.hits"
done
for f in 10 0.5; do
  want=fail; [ $f = 0.5 ] && want=pass
  turn_normal "$hits" "$k" "$(awk -v f=$f -v t=$NORMAL_FLOOR 'BEGIN { print f * t }')" > "$dir/doctored-n$f.hits"
  expect_metric "normal turned by $f x $NORMAL_FLOOR rad" $want "$scene" "$dir/doctored-n$f.txt" \
    "probes normal angle / tolerance" --probe-file "$dir/doctored-n$f.hits"
done
# every hit moved by 10x its kind's limit: then no ray with a hit may agree
# (a tolerance loosened on some rays only lets those agree)
# all_moved LABEL SCENE DIR D: the probe output of DIR with every hit moved
all_moved() {
  label=$1 sc=$2 pd=$3
  move_hit "$pd/pov/probe.hits" "$pd/probe.rays" all "$4" > "$pd/doctored-all.hits"
  nmiss=$(grep -c '^miss' "$pd/doctored-all.hits")
  "$RAYLAB" compare "$sc" --probe-file "$pd/doctored-all.hits" > "$pd/doctored-all.txt" 2>&1
  agree=$(sed -n 's/^  [A-Z]*  probes  *disagreements  *\([0-9]*\) of .*/\1/p' "$pd/doctored-all.txt")
  if [ -n "$agree" ] && [ "$agree" -le "$nmiss" ]; then
    echo "doctored $label: every hit moved by $4, none agrees ($agree rays agree, $nmiss POV-Ray misses), as it must"
  else
    echo "doctored $label: every hit moved by $4, yet ${agree:-?} rays agree (only the $nmiss misses may)"; bad=1
  fi
}
all_moved "quadrics probes" "$scene" "$dir" "$(awk -v t=$QUAD_TOL 'BEGIN { print 10 * t }')"
if [ -f "$WORK/example-1.8/pov/probe.hits" ]; then
  all_moved "Example 1.8 probes (parametric)" scenes/example-1.8.rl "$WORK/example-1.8" \
    "$(awk -v t=$PARAM_TOL 'BEGIN { print 10 * t }')"
elif [ -d "$WORK/example-1.8" ]; then
  echo "doctored: no Example 1.8 probe output"; bad=1
fi

# an isosurface hit (Example 1.7) at 10x and 0.5x POV-Ray's accuracy, and a miss
id=$WORK/example-1.7 ih=$WORK/example-1.7/pov/probe.hits
if [ ! -d "$id" ]; then
  echo "doctored: example-1.7 is not in this run (a shard); its inputs skipped"
elif [ -f "$ih" ]; then
  acc=$(awk '$1 == "accuracy" { print $2; exit }' "$id/probe.pov")
  ik=$(first_hit "$ih")
  for f in 10 0.5 -0.5; do
    want=pass m="probes disagreements;probes hit distance / tolerance"
    [ $f = 10 ] && want=fail m="probes disagreements"
    move_hit "$ih" "$id/probe.rays" "$ik" "$(awk -v f=$f -v a="$acc" 'BEGIN { print f * a }')" > "$id/doctored-$f.hits"
    expect_metric "isosurface hit moved by $f x its accuracy $acc" $want scenes/example-1.7.rl \
      "$id/doctored-$f.txt" "$m" --probe-file "$id/doctored-$f.hits"
  done
  # POV-Ray can miss an isosurface root (SPEC 8): a miss in place of a
  # certified hit is a proven POV-Ray defect (WARN, exit 1), never agreement
  awk -v k="$ik" 'NR == k { print "miss"; next } { print }' "$ih" > "$id/doctored-miss.hits"
  "$RAYLAB" compare scenes/example-1.7.rl --probe-file "$id/doctored-miss.hits" > "$id/doctored-miss.txt" 2>&1
  rc=$?
  if [ $rc = 1 ] && grep -Eq "^  WARN  probes +POV-Ray defects +1 rays" "$id/doctored-miss.txt" &&
     grep -q "POV-Ray is wrong" "$id/doctored-miss.txt"; then
    echo "doctored isosurface: a miss in place of its hit: a proven POV-Ray defect (WARN), as it must"
  else
    echo "doctored isosurface: a miss in place of its hit: exit $rc, not a proven POV-Ray defect"; bad=1
  fi
else
  echo "doctored: no Example 1.7 probe output in $id"; bad=1
fi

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
                printf "  direction <%.17g, %.17g, %.17g>\n", dv[1] + k / w * rv[1], dv[2] + k / w * rv[2], dv[3] + k / w * rv[3] }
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
# Mask metrics at their limits: IoU, outline mean (limit 1 px) and max
# (1.5 px) must each FAIL with the picture turned by 10 pixels; a one-pixel
# strip painted at the last row or column must FAIL the count of differing
# pixels.  Turned by half a pixel, the mirror mask must FAIL none of the
# three.  The shadow and refraction masks are not held to that: the shadow
# mask is POV-Ray's black on the solver's receivers, so a turned picture puts
# black casters on receiver pixels along every silhouette, and half a pixel
# drops or adds one-pixel slivers of the refracted image; there a half-pixel
# turn is more than half the outline limit (test_compare_masks.c doctors the
# outline itself by half the limit).
for sp in quadrics:shadow:0:10 example-1.12:mirror:1:10,0.5 example-1.13:refraction:1:10; do
  s=${sp%%:*} rest=${sp#*:}; p=${rest%%:*} rest=${rest#*:}; paint=${rest%:*} turns=${rest#*:}; sd=$WORK/$s
  [ -d "$sd" ] || { echo "doctored: $s is not in this run (a shard); its inputs skipped"; continue; }
  [ -f "$sd/$p.pov" ] && [ -f "$sd/pov/$p.png" ] || { echo "doctored: no $p pass of $s in $sd"; bad=1; continue; }
  size=$(awk -v p="$p" '$1 == p { print $2 }' "$sd/needs")
  for k in $(echo "$turns" | tr , ' '); do
    want=fail; [ $k = 0.5 ] && want=pass
    d=$(render_doctored "$sd" "$p" "$size" $k "")
    expect_metric "$p mask of $s turned by $k pixels" $want "scenes/$s.rl" "$sd/doctored-$p-$k.txt" \
      "$p IoU;$p outline distance mean;$p outline distance max" --image "$p=$d/out.png"
    rm -rf "$d"
  done
  for edge in last-row last-col; do
    "$DOCTOR" "$sd/pov/$p.png" "$sd/doctored-$edge.png" $edge $paint || { bad=1; continue; }
    expect_metric "$p mask of $s with its $edge painted $paint" fail "scenes/$s.rl" "$sd/doctored-$p-$edge.txt" \
      "$p differing pixels off band" --image "$p=$sd/doctored-$edge.png"
  done
done
# POV-Ray black where the solver predicts a clear mirror: the middle of the
# 1.12 mirror mask cleared must FAIL the count of differing pixels (a mask
# that took the solver's word for those pixels would not).
md=$WORK/example-1.12
if [ -f "$md/pov/mirror.png" ]; then
  "$DOCTOR" "$md/pov/mirror.png" "$md/doctored-cleared.png" clear-middle 0 &&
  expect_metric "mirror mask of example-1.12 with its middle rendered black" fail scenes/example-1.12.rl \
    "$md/doctored-cleared.txt" "mirror differing pixels off band" --image "mirror=$md/doctored-cleared.png"
fi
# The position pass: one sample of the centre pixel 10 quanta off.
if [ -f "$dir/pov/position.png" ] && [ -f "$dir/pov/object.png" ]; then
  size=$(awk '$1 == "position" { print $2 }' "$dir/needs") w=${size%x*} h=${size#*x}
  "$DOCTOR" "$dir/pov/position.png" "$dir/doctored-position.png" pixel $((w / 2)) $((h / 2)) 0 10 &&
  expect_metric "position sample of pixel ($((w / 2)), $((h / 2))) moved by 10 quanta" fail "$scene" \
    "$dir/doctored-position.txt" "position hit point error / tolerance" \
    --image position="$dir/doctored-position.png" --image object="$dir/pov/object.png"
else
  echo "doctored: no position and object passes of quadrics in $dir"; bad=1
fi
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
