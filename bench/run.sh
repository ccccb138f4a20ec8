#!/bin/sh
# Run every benchmark program in $BUILD/bench (bench_*), one after another,
# from the repository root, with a header for each; exit 1 if any failed.
#   RAYLAB=build/raylab BUILD=build sh bench/run.sh      (what `make bench` does)
BUILD=${BUILD:-build}
RAYLAB=${RAYLAB:-$BUILD/raylab}
export RAYLAB
pass=0; fail=0; failed=""
for b in "$BUILD"/bench/bench_*; do
  case $b in *.o|*.d) continue ;; esac
  [ -f "$b" ] && [ -x "$b" ] || continue
  name=${b##*/}
  echo "=== $name ($(date -u '+%Y-%m-%d %H:%M:%S UTC')) ==="
  if "$b"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed $name"; echo "=== $name FAILED"; fi
  echo
done
[ -n "$failed" ] && echo "failed benchmarks:$failed"
echo "benchmarks: $pass passed, $fail failed"
[ "$fail" = 0 ] && [ "$pass" -gt 0 ]
