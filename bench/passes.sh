#!/bin/sh
# Only the POV-Ray passes a scene's checks need (issue 11, item 2), with
# and without the skip: for one scene of each kind, POV-Ray's CPU seconds
# (user + sys, one run each) for every pass povgen can write, marked
# whether `raylab compare --needs` asks for it.  make validate renders the
# needed ones only; the "all" column is what rendering every pass would
# cost.  All passes at one small size (PASS_SIZE, default 80x60) so the
# slow parametric passes keep the bench short; the probe pass is trace()
# queries, its size is 1x1 whatever the picture size.
#   RAYLAB=build/raylab sh bench/passes.sh OUT     (OUT/passes.csv)
set -u
RAYLAB=${RAYLAB:-build/raylab}
OUT=${1:-bench}
SIZE=${PASS_SIZE:-80x60}
POV_TIMEOUT=${POV_TIMEOUT:-240}
mkdir -p "$OUT"
csv="$OUT/passes.csv"
echo "scene,pass,needed,cpu_s" > "$csv"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_passes.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
w=${SIZE%x*} h=${SIZE#*x}
status=0
for name in example-1.7 example-1.8 example-1.9 example-1.12 quadrics; do
  scene=scenes/$name.rl
  [ -f "$scene" ] || continue
  "$RAYLAB" compare "$scene" --needs > "$tmp/needs" || { status=1; continue; }
  need_s=0 all_s=0 nneed=0 nall=0
  for pass in beauty position object shadow mirror refraction probe; do
    needed=no
    grep -q "^$pass " "$tmp/needs" && needed=yes
    if [ "$pass" = probe ]; then
      "$RAYLAB" povgen "$scene" --pass probe -o "$tmp/in.pov" > /dev/null 2>&1 || continue
      args="+W1 +H1"
    else
      "$RAYLAB" povgen "$scene" --pass "$pass" --size "$SIZE" -o "$tmp/in.pov" > /dev/null 2>&1 || continue
      args="+W$w +H$h"
    fi
    # shellcheck disable=SC2086
    if ! (cd "$tmp" && /usr/bin/time -f "%U %S" -o time timeout "$POV_TIMEOUT" \
          povray +Iin.pov +Oout.png -D -A +FN16 File_Gamma=1.0 -GA $args > log 2>&1); then
      echo "passes: $name $pass: POV-Ray failed (see its log)"; status=1; continue
    fi
    s=$(awk '{ printf "%.3f", $1 + $2 }' "$tmp/time")
    echo "$name,$pass,$needed,$s" >> "$csv"
    nall=$((nall + 1)); all_s=$(echo "$all_s $s" | awk '{ print $1 + $2 }')
    if [ $needed = yes ]; then nneed=$((nneed + 1)); need_s=$(echo "$need_s $s" | awk '{ print $1 + $2 }'); fi
  done
  echo "passes: $name: $nneed of $nall passes needed, POV-Ray $need_s s of $all_s s ($SIZE)"
done
exit $status
