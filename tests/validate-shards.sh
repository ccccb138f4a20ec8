#!/bin/sh
# make validate-shards: a sharded validation must give the unsharded one's
# report.  Runs tests/validate.sh whole, then as SHARD=1/2 and SHARD=2/2,
# joins the shards with tests/validate-merge.sh and compares results.json,
# summary.md, index.html and the list of report images byte for byte.  The
# POV-Ray renders are cached (.cache/pov), so the runs after the first only
# compare.  Exit 0 when all agree and every run passed.
set -u
RAYLAB=${RAYLAB:-build/raylab}
export RAYLAB
work=$(mktemp -d "${TMPDIR:-/tmp}/validate-shards.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
REPORT=$work/whole sh tests/validate.sh > "$work/whole.log" 2>&1 || { tail -5 "$work/whole.log"; exit 1; }
for i in 1 2; do
  SHARD=$i/2 REPORT=$work/shard$i sh tests/validate.sh > "$work/shard$i.log" 2>&1 ||
    { tail -5 "$work/shard$i.log"; exit 1; }
done
REPORT=$work/merged sh tests/validate-merge.sh "$work/shard2" "$work/shard1" || exit 1
bad=0
for f in results.json summary.md index.html; do
  if cmp -s "$work/whole/$f" "$work/merged/$f"; then echo "validate-shards: $f: the same"
  else echo "validate-shards: $f differs:"; diff "$work/whole/$f" "$work/merged/$f" | head -20; bad=1; fi
done
(cd "$work/whole/img" && find . | sort) > "$work/a" && (cd "$work/merged/img" && find . | sort) > "$work/b"
cmp -s "$work/a" "$work/b" && echo "validate-shards: report images: the same" ||
  { echo "validate-shards: report images differ"; bad=1; }
[ $bad = 0 ] && echo "validate-shards: passed" || echo "validate-shards: FAILED"
exit $bad
