#!/bin/sh
# Run every libFuzzer harness in DIR (build-fuzz/fuzz) for FUZZ_SECONDS each,
# one after the other, one process each (the machine's other core stays usable).
# Each starts from tests/fuzz/corpus/NAME; what it finds new goes to
# DIR/../corpus/NAME (not into the repository: a finding worth keeping is
# minimized and added by hand, with its fix).  A crash, leak, sanitizer
# report or input slower than 10 s stops it; the artifact is in
# DIR/../artifacts/ and the exit is non-zero.
dir=${1:-build-fuzz/fuzz}
secs=${FUZZ_SECONDS:-20}
out=$(dirname "$dir")
fail=0
for bin in "$dir"/fuzz_*; do
  name=${bin##*/fuzz_}
  mkdir -p "$out/corpus/$name" "$out/artifacts"
  log="$out/fuzz-$name.log"
  if "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$out/artifacts/$name-" \
      "$out/corpus/$name" "tests/fuzz/corpus/$name" >"$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    echo "fuzz $name: ${secs}s, ${execs:-?} executions, no finding"
  else
    echo "fuzz $name: FINDING, see $log and $out/artifacts/" >&2
    fail=1
  fi
done
exit $fail
