#!/bin/sh
# compare must FAIL (exit 2) on doctored inputs (run by tests/validate.sh
# after a validation run, from the renders it made):
#   - the quadrics scene's probe file with one hit moved by 1e-2 in x;
#   - its shadow mask re-rendered with an extra hidden sphere that casts a
#     shadow the scene does not have.
# usage: sh tests/compare-doctored.sh RAYLAB WORKDIR
set -u
RAYLAB=$1 WORK=$2
scene=scenes/quadrics.rl
dir=$WORK/quadrics
[ -f "$dir/pov/probe.hits" ] || { echo "doctored: no quadrics probe output in $dir; skipped"; exit 0; }
bad=0
awk 'done != 1 && $1 != "miss" { $1 = sprintf("%.15f", $1 + 1e-2); done = 1 } { print }' \
  "$dir/pov/probe.hits" > "$dir/doctored.hits"
"$RAYLAB" compare "$scene" --probe-file "$dir/doctored.hits" > "$dir/doctored-probe.txt" 2>&1
rc=$?
if [ $rc = 2 ]; then echo "doctored probe file (one hit moved by 1e-2): FAIL, exit 2, as it must"
else echo "doctored probe file: compare exited $rc, not 2"; cat "$dir/doctored-probe.txt"; bad=1; fi

if [ -f "$dir/shadow.pov" ] && [ -f "$dir/pov/shadow.png" ]; then
  size=$(awk '$1 == "shadow" { print $2 }' "$dir/needs")
  d=$(mktemp -d)
  { cat "$dir/shadow.pov"
    echo "sphere { <-4, 1.2, -4>, 0.8 no_image texture { pigment { rgb 1 } } }"; } > "$d/in.pov"
  (cd "$d" && povray +Iin.pov +Oout.png -D -A +FN16 File_Gamma=1.0 -GA +W"${size%x*}" +H"${size#*x}" > log 2>&1)
  "$RAYLAB" compare "$scene" --image shadow="$d/out.png" > "$dir/doctored-shadow.txt" 2>&1
  rc=$?
  rm -rf "$d"
  if [ $rc = 2 ]; then echo "doctored shadow mask (an extra shadow): FAIL, exit 2, as it must"
  else echo "doctored shadow mask: compare exited $rc, not 2"; cat "$dir/doctored-shadow.txt"; bad=1; fi
fi
exit $bad
