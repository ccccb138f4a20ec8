#!/bin/sh
# Run every benchmark program in $BUILD/bench (bench_*), one after another,
# from the repository root, with a header for each (its output kept in
# $OUT/logs/NAME.txt); then the time-against-error sweep (bench_accuracy
# --sweep: $OUT/results.csv, $OUT/pareto-*.svg), the whole images against
# POV-Ray (bench/images.sh: $OUT/images.csv), the POV-Ray passes the
# checks need against all of them (bench/passes.sh: $OUT/passes.csv) and
# $OUT/report.md
# (bench/report.sh).  Exit 1 if any failed.
#   RAYLAB=build/raylab BUILD=build sh bench/run.sh      (what `make bench` does)
BUILD=${BUILD:-build}
RAYLAB=${RAYLAB:-$BUILD/raylab}
OUT=${BENCH_OUT:-bench}
export RAYLAB
mkdir -p "$OUT/logs"
pass=0; fail=0; failed=""
for b in "$BUILD"/bench/bench_*; do
  case $b in *.o|*.d) continue ;; esac
  [ -f "$b" ] && [ -x "$b" ] || continue
  name=${b##*/}
  echo "=== $name ($(date -u '+%Y-%m-%d %H:%M:%S UTC')) ==="
  if "$b" > "$OUT/logs/$name.txt" 2>&1; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed $name"; echo "=== $name FAILED"; fi
  cat "$OUT/logs/$name.txt"
  echo
done
echo "=== sweep ($(date -u '+%Y-%m-%d %H:%M:%S UTC')) ==="
if "$BUILD/bench/bench_accuracy" --sweep "$OUT"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed sweep"; fi
echo "=== images ($(date -u '+%Y-%m-%d %H:%M:%S UTC')) ==="
if sh bench/images.sh "$OUT"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed images"; fi
echo "=== passes ($(date -u '+%Y-%m-%d %H:%M:%S UTC')) ==="
if sh bench/passes.sh "$OUT"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed passes"; fi
sh bench/report.sh "$OUT"
[ -n "$failed" ] && echo "failed benchmarks:$failed"
echo "benchmarks: $pass passed, $fail failed"
[ "$fail" = 0 ] && [ "$pass" -gt 0 ]
