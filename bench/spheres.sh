#!/bin/sh
# Writes a scene of N spheres (default 1000) over a ground plane, for the
# object hierarchy of the tracer (solver/trace/trace_bvh.c, issue 11):
#   sh bench/spheres.sh OUT.rl [N]
# The spheres lie on a jittered grid (awk's rand with a fixed seed: the same
# file every run), radii 0.2..0.45, so most pixels see a sphere or the plane
# between them and every shadow ray passes near many boxes.  Not under
# scenes/: make validate would compare it with POV-Ray on every run.
set -eu
out=${1:?usage: sh bench/spheres.sh OUT.rl [N]}
n=${2:-1000}
awk -v n="$n" 'BEGIN {
  srand(20261215);
  print "# " n " spheres on a jittered grid over a plane (bench/spheres.sh)";
  print "material red { color 0.8 0.25 0.2 }";
  print "material blue { color 0.2 0.35 0.8 }";
  print "material grey { color 0.6 0.6 0.6 }";
  print "object ground {\n  plane point 0 0 0 normal 0 1 0\n  material grey\n}";
  side = int(sqrt(n)); if (side * side < n) side++;
  for (k = 0; k < n; k++) {
    i = k % side; j = int(k / side);
    r = 0.2 + 0.25 * rand();
    x = (i - side / 2) * 1.0 + 0.3 * (rand() - 0.5);
    z = (j - side / 2) * 1.0 + 0.3 * (rand() - 0.5);
    y = r + 1.5 * rand();
    printf "object s%d {\n  sphere center %.6f %.6f %.6f radius %.6f\n  material %s\n}\n", k, x, y, z, r, (k % 2 ? "red" : "blue");
  }
  print "light sun { point 20 40 -30 }";
  print "camera { position 0 12 -26  look_at 0 0 2  fov 55  size 640 480 }";
}' > "$out"
