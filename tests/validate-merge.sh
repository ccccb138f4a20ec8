#!/bin/sh
# Join the reports of sharded validation runs (make validate SHARD=i/N, one
# per job of a job array) into one report, the same as an unsharded run's:
#   RAYLAB=build/raylab sh tests/validate-merge.sh report-shard-1-of-2 report-shard-2-of-2
# Each argument is a shard's REPORT directory (its work/*/result.json and
# img/).  The per-scene results go to `raylab compare --report --merge`,
# which orders them by scene (the shards' order does not matter), refuses a
# scene found in two shards, and checks the baseline as validate does.
# Exit 0 when no scene fails (warnings allowed), 1 otherwise.
set -u
RAYLAB=${RAYLAB:-build/raylab}
REPORT=${REPORT:-report}
BASELINE=${BASELINE:-.cache/baseline.json}
[ $# -gt 0 ] || { echo "usage: sh tests/validate-merge.sh SHARD_REPORT..." >&2; exit 1; }
results=""
for d in "$@"; do
  [ -d "$d/work" ] || { echo "validate-merge: $d is not a shard's report (no work/)" >&2; exit 1; }
  for r in "$d"/work/*/result.json; do [ -f "$r" ] && results="$results $r"; done
done
[ -n "$results" ] || { echo "validate-merge: no results in $*" >&2; exit 1; }
rm -rf "$REPORT"
mkdir -p "$REPORT/img" || exit 1
for d in "$@"; do
  [ -d "$d/img" ] && cp -R "$d/img/." "$REPORT/img/"
done
base=""
[ -f "$BASELINE" ] && base="--baseline $BASELINE"
# shellcheck disable=SC2086
"$RAYLAB" compare --report "$REPORT" --merge $base $results > /dev/null
rc=$?
n=$(echo $results | wc -w | tr -d ' ')
[ -f "$REPORT/index.html" ] || { echo "validate-merge: no report written" >&2; exit 1; }
[ -n "$base" ] && echo "validate-merge: against $BASELINE: $(grep -c '"regression": true' "$REPORT/results.json") regressions"
echo "validate-merge: $n scenes from $# shards in $REPORT/index.html"
[ $rc = 0 ] || [ $rc = 1 ] || { echo "validate-merge: FAILED"; exit 1; }
echo "validate-merge: passed"
