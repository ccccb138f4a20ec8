#!/bin/sh
# validate against a POV-Ray that fails (run by tests/validate.sh at its
# end, or alone: sh tests/validate-povfail.sh RAYLAB).  A fake `povray`
# first on PATH misbehaves on Example 1.9 only and hands Example 1.10 to
# the real one; each way of failing must make validate exit non-zero, name
# the scene and the pass with the reason, report Example 1.9 as ERROR and
# Example 1.10 not, cache nothing bad, and leave the baseline as it was:
#   exit1, crash (SIGSEGV), timeout (POV_TIMEOUT=2), truncated probe
#   output, truncated PNG, wrong-size PNG, malformed probe lines (whole
#   lines, so only compare's reader can tell), and povray not on PATH.
# Last, a run killed half-way must leave the former report in place, and
# `validate.sh --baseline` must refuse a report with scenes in ERROR.
set -u
RAYLAB=${1:-build/raylab}
REAL=$(command -v povray) || { echo "povfail: no povray to wrap; skipped"; exit 0; }
T=$(mktemp -d "${TMPDIR:-/tmp}/raylab-povfail.XXXXXX")
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/bin"
cat > "$T/bin/povray" <<'FAKE'
#!/bin/sh
# Fake POV-Ray: FAKE_MODE on the scene FAKE_SCENE, the real one otherwise.
in=; for a in "$@"; do case "$a" in +I*) in=${a#+I} ;; esac; done
if [ -z "$in" ] || ! grep -q "^// scene: scenes/$FAKE_SCENE.rl" "$in" 2>/dev/null; then
  exec "$REAL_POVRAY" "$@"
fi
case "$FAKE_MODE" in
  exit1) echo "Parse Error: fake failure" >&2; exit 1 ;;
  crash) kill -SEGV $$ ;;
  timeout) sleep 30; exit 0 ;;
  wrongsize) exec "$REAL_POVRAY" "$@" +W80 +H60 ;;
esac
"$REAL_POVRAY" "$@" || exit $?
for f in probe.hits out.png; do
  [ -f "$f" ] || continue
  n=$(wc -c < "$f")
  case "$FAKE_MODE.$f" in
    truncated.*) head -c $((n / 2)) "$f" > "$f.part" && mv "$f.part" "$f" ;;
    malformed.probe.hits) sed 's/^.*$/garbage/' "$f" > "$f.part" && mv "$f.part" "$f" ;;
  esac
done
exit 0
FAKE
chmod +x "$T/bin/povray"
echo "sentinel baseline" > "$T/baseline.json"
export REAL_POVRAY="$REAL" FAKE_SCENE=example-1.9 POV_CACHE="$T/cache" BASELINE="$T/baseline.json"
export SCENES="scenes/example-1.9.rl scenes/example-1.10.rl" VALIDATE_SELFTEST=0 RAYLAB
# the self-test picks its own scenes: a shard's SHARD (make validate SHARD=i/N)
# would leave example-1.9 out of them
unset SHARD
bad=0
fail() { echo "povfail $1: $2"; bad=1; }

# run MODE EXPECTED-REASON [PATH]: one validation, then its checks
run() {
  mode=$1 reason=$2 path=${3:-$T/bin:$PATH}
  rm -rf "$T/report" "$T/cache"/*.hits   # a probe is one ray: render it again
  FAKE_MODE=$mode REPORT="$T/report" POV_TIMEOUT=2 PATH=$path sh tests/validate.sh > "$T/$mode.log" 2>&1
  rc=$?
  [ $rc != 0 ] || fail "$mode" "validate exited 0"
  grep -q -- "$reason" "$T/$mode.log" || { fail "$mode" "no '$reason' in its output:"; tail -15 "$T/$mode.log"; }
  [ "$(cat "$T/baseline.json")" = "sentinel baseline" ] || fail "$mode" "the baseline changed"
  if [ "$mode" = missing ]; then
    [ $bad = 0 ] && echo "povfail missing: validate stops at once ($reason)"
    return
  fi
  grep -q '| example-1.9 | ERROR |' "$T/report/summary.md" 2>/dev/null || fail "$mode" "example-1.9 is not ERROR"
  grep -q '| example-1.10 | \(PASS\|WARN\) |' "$T/report/summary.md" 2>/dev/null ||
    fail "$mode" "example-1.10 was not compared as usual"
  grep -q 'FAILED:.*example-1.9(ERROR' "$T/$mode.log" || fail "$mode" "the closing line does not name example-1.9"
  [ -z "$(find "$T/cache" -name '*.tmp*' 2>/dev/null)" ] || fail "$mode" "a temporary file is left in the cache"
  [ $bad = 0 ] && echo "povfail $mode: ERROR as it must ($reason)"
}

run exit1 'ERROR example-1.9 pass .*: POV-Ray exited with status 1'
run crash 'ERROR example-1.9 pass .*: POV-Ray crashed (signal 11)'
run timeout 'ERROR example-1.9 pass .*: POV-Ray timed out after 2 s'
run truncated 'ERROR example-1.9 pass probe: POV-Ray wrote a truncated probe output'
run truncated 'ERROR example-1.9 pass beauty: POV-Ray wrote a truncated PNG'
run wrongsize 'ERROR example-1.9 pass beauty: POV-Ray wrote a 80x60 picture; the pass needs 160x120'
run malformed 'ERROR probes .*POV-Ray output .*example-1.9, pass probes: .*expected'

# povray not on PATH: a PATH of links to every other command
mkdir -p "$T/nopov"
for d in /usr/local/bin /usr/bin /bin; do
  for f in "$d"/*; do
    b=${f##*/}
    [ "$b" = povray ] || [ -e "$T/nopov/$b" ] || ln -s "$f" "$T/nopov/$b" 2>/dev/null
  done
done
run missing "POV-Ray is not installed or not on PATH" "$T/nopov"

# An interrupted run leaves the former report whole; --baseline refuses ERROR.
FAKE_MODE=exit1 REPORT="$T/report" PATH="$T/bin:$PATH" sh tests/validate.sh > /dev/null 2>&1
before=$(cat "$T/report/index.html" | cksum)
FAKE_MODE=timeout REPORT="$T/report" POV_TIMEOUT=20 PATH="$T/bin:$PATH" timeout 8 sh tests/validate.sh > /dev/null 2>&1
[ "$(cat "$T/report/index.html" 2>/dev/null | cksum)" = "$before" ] || fail interrupted "the former report changed"
REPORT="$T/report" sh tests/validate.sh --baseline > "$T/baseline.log" 2>&1 && fail baseline "kept a report in ERROR"
grep -q "not kept" "$T/baseline.log" || fail baseline "no reason given"
[ "$(cat "$T/baseline.json")" = "sentinel baseline" ] || fail baseline "the baseline changed"
[ $bad = 0 ] && echo "povfail: every POV-Ray failure is an ERROR; the report and the baseline stay whole"
exit $bad
