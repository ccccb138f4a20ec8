#!/bin/sh
# Run each test binary; print a closing line "N passed, N failed".
pass=0; fail=0; failed=""
for t in "$@"; do
  if "$t"; then pass=$((pass+1)); else fail=$((fail+1)); failed="$failed ${t##*/}"; fi
done
[ -n "$failed" ] && echo "failed test programs:$failed"
echo "programs: $pass passed, $fail failed"
[ "$fail" = 0 ]
