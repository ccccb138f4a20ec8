#!/bin/sh
# Whole images, raylab render against POV-Ray's beauty pass of the same
# scene, size and camera (shadows on), CPU seconds (user + sys, all threads)
# of one run each; POV-Ray at accuracy 1e-3, 1e-6 and 1e-9 for the numeric
# surfaces.  Writes OUT/images.csv: scene,size,program,setting,cpu_s,peak_kb
#   RAYLAB=build/raylab sh bench/images.sh OUT
# Example 1.8 is rendered at 160x120 (its POV-Ray render takes 20 to 30 s
# there); IMAGES_FULL=1 adds it at 640x480, the issue's image, at
# accuracy 1e-6 only (six minutes of POV-Ray).
# The raylab image is rendered with the structures on and off (`solver {
# accel off }` also turns off the tracer's object hierarchy).  spheres-1000
# is not in scenes/: bench/spheres.sh writes it (1000 spheres over a plane,
# the hierarchy's case).  A render that fails or outlasts POV_TIMEOUT is
# written as "fail".
set -u
RAYLAB=${RAYLAB:-build/raylab}
OUT=${1:-bench}
POV_TIMEOUT=${POV_TIMEOUT:-240}  # seconds a POV-Ray render may take ("fail" past it; IMAGES_FULL's: POV_FULL_TIMEOUT, 900)
mkdir -p "$OUT"
csv="$OUT/images.csv"
echo "scene,size,program,setting,cpu_s,peak_kb" > "$csv"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench_images.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

# cpu CMD...: run it, print "user+sys peak_kb" (GNU time), else wall seconds.
cpu() {
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -f "%U %S %M" -o "$tmp/time" "$@" > "$tmp/log" 2>&1 || { echo "fail"; return; }
    awk '{ printf "%.3f %d\n", $1 + $2, $3 }' "$tmp/time"
  else
    s=$(date +%s.%N); "$@" > "$tmp/log" 2>&1 || { echo "fail"; return; }
    e=$(date +%s.%N); echo "$s $e" | awk '{ printf "%.3f 0\n", $2 - $1 }'
  fi
}

sh bench/spheres.sh "$tmp/spheres-1000.rl" 1000 || exit 1
specs="example-1.7:640x480 example-1.8:160x120 example-1.9:640x480 quadrics:640x480 spheres-1000:640x480"
[ "${IMAGES_FULL:-0}" = 1 ] && specs="$specs example-1.8:640x480:0.000001"
for spec in $specs; do
  name=${spec%%:*} rest=${spec#*:} size=${rest%%:*} only=${rest#*:}
  [ "$only" = "$rest" ] && only=""
  w=${size%x*} h=${size#*x}
  scene=scenes/$name.rl
  [ -f "$scene" ] || scene=$tmp/$name.rl
  [ -f "$scene" ] || continue
  "$RAYLAB" povgen "$scene" --pass beauty --size "$size" -o "$tmp/in.pov" > /dev/null || continue
  if grep -q "accuracy " "$tmp/in.pov"; then accs=${only:-"0.001 0.000001 0.000000001"}; else accs="closed"; fi
  for a in $accs; do
    if [ "$a" = closed ]; then cp "$tmp/in.pov" "$tmp/a.pov"
    else sed "s/accuracy [0-9.e+-]*/accuracy $a/" "$tmp/in.pov" > "$tmp/a.pov"; fi
    to=$POV_TIMEOUT
    [ -n "$only" ] && to=${POV_FULL_TIMEOUT:-900}
    r=$(cd "$tmp" && cpu timeout "$to" povray +Ia.pov +Oa.png -D -A +FN16 File_Gamma=1.0 -GA +W"$w" +H"$h")
    echo "$name,$size,povray,accuracy $a,$(echo "$r" | tr ' ' ',')" >> "$csv"
    echo "images: $name $size povray accuracy $a: $r"
  done
  for acc in on off; do
    printf '%s\nsolver { accel %s }\n' "$(cat "$scene")" "$acc" > "$tmp/s.rl"
    r=$(cpu "$RAYLAB" render "$tmp/s.rl" -o "$tmp/r.png" --width "$w" --height "$h" --quiet)
    echo "$name,$size,raylab,accel $acc,$(echo "$r" | tr ' ' ',')" >> "$csv"
    echo "images: $name $size raylab accel $acc: $r"
  done
done

# Thread scaling of raylab render: wall seconds, median of 5 runs taken in
# turn at 1 and 2 threads (OUT/threads.csv: scene,size,threads,wall_s).
wall() {
  s=$(date +%s.%N); "$@" > /dev/null 2>&1 || { echo fail; return; }
  e=$(date +%s.%N); echo "$s $e" | awk '{ printf "%.4f\n", $2 - $1 }'
}
tcsv="$OUT/threads.csv"
echo "scene,size,threads,wall_s" > "$tcsv"
for spec in example-1.7:640x480 quadrics:640x480; do
  name=${spec%%:*} size=${spec#*:}
  [ -f "scenes/$name.rl" ] || continue
  : > "$tmp/t1"; : > "$tmp/t2"
  for i in 1 2 3 4 5; do
    for n in 1 2; do
      wall "$RAYLAB" render "scenes/$name.rl" -o "$tmp/r.png" --width "${size%x*}" --height "${size#*x}" \
        --threads $n --quiet >> "$tmp/t$n"
    done
  done
  for n in 1 2; do
    m=$(sort -n "$tmp/t$n" | sed -n 3p)
    echo "$name,$size,$n,$m" >> "$tcsv"
    echo "images: $name $size raylab render --threads $n: median wall $m s"
  done
done
