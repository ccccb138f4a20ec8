#!/bin/sh
# make validate: every scene in scenes/ against POV-Ray (docs/validate.md).
#
#   RAYLAB=build/raylab sh tests/validate.sh            the whole run
#   RAYLAB=build/raylab sh tests/validate.sh --baseline keep report/results.json
#                                                       as the baseline
# For each scene: the passes its checks need (raylab compare --needs), their
# SDL (raylab povgen), POV-Ray renders cached under .cache/pov/ by a hash of
# the .pov text, the ray list, the render options and the POV-Ray version
# (an unchanged scene is not rendered again), rendered in parallel under
# make -jN (or JOBS=N); then raylab check and raylab compare, and the report
# in report/ (index.html, summary.md, results.json).  Finally compare is fed
# doctored POV-Ray outputs and must FAIL (or not) as each one says.
# POV-Ray failing (not installed: validate stops at once; a non-zero exit,
# a crash, a run longer than POV_TIMEOUT seconds, an output that is
# missing, truncated or of the wrong size) is an ERROR of that scene and
# pass: validate says why, goes on with the other scenes, never caches the
# bad output, and the report shows the scene as ERROR.  The report is
# built in REPORT.new and moved into place at the end; the baseline is
# copied under a temporary name and renamed, and never from a run with
# errors.  Finally tests/validate-povfail.sh runs this script with fake
# POV-Rays to show all of that still holds (VALIDATE_SELFTEST=0 skips it).
# Exit 0 when nothing fails (warnings allowed), 1 otherwise.
set -u
RAYLAB=${RAYLAB:-build/raylab}
CACHE=${POV_CACHE:-.cache/pov}
REPORT=${REPORT:-report}
POV_TIMEOUT=${POV_TIMEOUT:-300}
BASELINE=${BASELINE:-.cache/baseline.json}
SCENES=${SCENES:-$(ls scenes/*.rl)}
# SHARD=i/N (1 <= i <= N): the i-th of N shares of the sorted scenes, round
# robin, so shards are deterministic and even; its report goes to
# report-shard-i-of-N unless REPORT is set.  raylab compare --merge joins
# them (tests/validate-merge.sh, docs/validate.md).
if [ -n "${SHARD:-}" ]; then
  SCENES=$(printf '%s\n' $SCENES | LC_ALL=C sort | awk -v s="$SHARD" 'BEGIN { split(s, a, "/");
    if (!(a[1] >= 1 && a[1] <= a[2])) { print "bad SHARD " s > "/dev/stderr"; exit 1 } }
    (NR - 1) % a[2] == a[1] - 1') || { echo "validate: SHARD is i/N with 1 <= i <= N" >&2; exit 1; }
  [ "$REPORT" = report ] && REPORT="report-shard-$(echo "$SHARD" | sed 's|/|-of-|')"
fi

if [ "${1:-}" = "--baseline" ]; then
  [ -f "$REPORT/results.json" ] || { echo "baseline: no $REPORT/results.json; run make validate first" >&2; exit 1; }
  if grep -q '"verdict": "ERROR"' "$REPORT/results.json"; then
    echo "baseline: $REPORT/results.json has scenes in ERROR (POV-Ray failed); not kept" >&2
    exit 1
  fi
  mkdir -p "$(dirname "$BASELINE")" && cp "$REPORT/results.json" "$BASELINE.tmp.$$" &&
    mv "$BASELINE.tmp.$$" "$BASELINE" && echo "baseline: $REPORT/results.json kept as $BASELINE"
  rc=$?
  rm -f "$BASELINE.tmp.$$"
  exit $rc
fi

die() { echo "validate: $*" >&2; exit 1; }

# Why POV-Ray's run in DIR failed, or nothing when its output OUT is whole:
# exit status (timeout's 124, or 128 + a signal), then the output itself (a
# probe file has one line per ray, the count heads probe.rays; a PNG has
# the pass's size and ends with its IEND chunk).
pov_failure() { # rc dir out size
  rc=$1 dir=$2 out=$3 size=$4
  case "$rc" in
    0) ;;
    124|137) echo "POV-Ray timed out after ${POV_TIMEOUT} s (POV_TIMEOUT)"; return ;;
    *) if [ "$rc" -gt 128 ]; then echo "POV-Ray crashed (signal $((rc - 128)))"
       else echo "POV-Ray exited with status $rc"; fi
       return ;;
  esac
  [ -s "$dir/$out" ] || { echo "POV-Ray exited 0 but wrote no $out"; return; }
  if [ "$out" = probe.hits ]; then
    want=$(head -1 "$dir/probe.rays" | tr -dc 0-9) got=$(wc -l < "$dir/$out" | tr -d ' ')
    last=$(tail -c 1 "$dir/$out" | od -An -tx1 | tr -d ' \n')
    [ "$got" = "$want" ] && [ "$last" = 0a ] ||
      echo "POV-Ray wrote a truncated probe output: $got complete lines for $want rays"
    return
  fi
  sig=$(head -c 8 "$dir/$out" | od -An -tx1 | tr -d ' \n')
  [ "$sig" = 89504e470d0a1a0a ] || { echo "POV-Ray wrote $out, which is not a PNG"; return; }
  set -- $(od -An -tu1 -j16 -N8 "$dir/$out")
  [ $# = 8 ] || { echo "POV-Ray wrote a truncated PNG (no image header)"; return; }
  wh="$(($1 * 16777216 + $2 * 65536 + $3 * 256 + $4))x$(($5 * 16777216 + $6 * 65536 + $7 * 256 + $8))"
  [ "$wh" = "$size" ] || { echo "POV-Ray wrote a $wh picture; the pass needs $size"; return; }
  [ "$(tail -c 8 "$dir/$out" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ||
    echo "POV-Ray wrote a truncated PNG (no IEND chunk)"
}

# One render job (xargs runs this script again with VALIDATE_RENDER_ONE=1).  Each job renders in its own directory and moves its output into
# the cache only when POV-Ray succeeded and its output is whole, so the cache
# never holds a partial file.  A failure is written where compare looks for
# the reason (the output's name + .error) and listed in $WORK/errors.
render_one() { # name pass size key
  name=$1 pass=$2 size=$3 key=$4
  t0=$(date +%s)
  d=$(mktemp -d "$CACHE/tmp.XXXXXX")
  if [ "$pass" = probe ]; then
    cp "$WORK/$name/probe.pov" "$WORK/$name/probe.rays" "$d/"
    (cd "$d" && timeout -k 5 "$POV_TIMEOUT" povray +Iprobe.pov $FLAGS_PROBE > render.log 2>&1)
    rc=$? out=probe.hits dest="$CACHE/$key.hits" seen="$WORK/$name/pov/probe.hits"
  else
    w=${size%x*} h=${size#*x}
    cp "$WORK/$name/$pass.pov" "$d/in.pov"
    (cd "$d" && timeout -k 5 "$POV_TIMEOUT" povray +Iin.pov +Oout.png $FLAGS_IMG +W"$w" +H"$h" > render.log 2>&1)
    rc=$? out=out.png dest="$CACHE/$key.png" seen="$WORK/$name/pov/$pass.png"
  fi
  why=$(pov_failure "$rc" "$d" "$out" "$size")
  if [ -z "$why" ] && mv "$d/$out" "$dest"; then
    ok=0
  else
    ok=1
    why=${why:-"cannot move the output of POV-Ray into $CACHE"}
    echo "validate: ERROR $name pass $pass: $why (log: $FINAL/work/$name/$pass.log)" >&2
    tail -3 "$d/render.log" | sed 's/^/  /' >&2
    cp "$d/render.log" "$WORK/$name/$pass.log" 2>/dev/null
    echo "$why" > "$seen.error"
    echo "$name $pass $why" >> "$WORK/errors"
  fi
  rm -rf "$d"
  if command -v flock >/dev/null 2>&1; then
    i=$( { flock 9; echo "$name $pass" >> "$WORK/done"; wc -l < "$WORK/done"; } 9> "$WORK/done.lock" | tr -d ' ')
  else
    echo "$name $pass" >> "$WORK/done"
    i=$(wc -l < "$WORK/done" | tr -d ' ')
  fi
  now=$(date +%s)
  el=$((now - START)); left=$((el * (NJOBS - i) / i))
  echo "render $i of $NJOBS: $name $pass $size in $((now - t0)) s; elapsed $el s, about $left s left"
  return $ok
}
if [ "${VALIDATE_RENDER_ONE:-}" = 1 ]; then render_one "$@"; exit $?; fi

[ -x "$RAYLAB" ] || die "no $RAYLAB (build it first)"
command -v povray >/dev/null 2>&1 ||
  die "POV-Ray is not installed or not on PATH: no 'povray' command (make deps installs it; PATH=$PATH)"
"$RAYLAB" compare --help >/dev/null 2>&1 || die "$RAYLAB has no compare command"

# Parallel renders: JOBS, else make's -jN (MAKEFLAGS), else one at a time.
if [ -z "${JOBS:-}" ]; then
  JOBS=1
  for w in ${MAKEFLAGS:-}; do
    case "$w" in
      -j) JOBS=$(nproc 2>/dev/null || echo 2) ;;
      -j[0-9]*) JOBS=${w#-j} ;;
      --jobs=*) JOBS=${w#--jobs=} ;;
      [a-zA-Z]*j) JOBS=$(nproc 2>/dev/null || echo 2) ;;
    esac
  done
fi

POVVER=$(povray --version 2>&1 | grep -m1 '^POV-Ray [0-9]' || echo unknown)
FLAGS_IMG="-D -A +FN16 File_Gamma=1.0 -GA +Q9"
FLAGS_PROBE="-D -GA +W1 +H1 -F"
START=$(date +%s)
# The run builds REPORT.new; the last step moves it to REPORT.
FINAL=$REPORT REPORT="$REPORT.new"
rm -rf "$REPORT"
WORK="$REPORT/work"
mkdir -p "$WORK" "$REPORT/img" "$CACHE" || die "cannot create $REPORT or $CACHE"
: > "$WORK/jobs"
: > "$WORK/errors"

key_of() { # files... -> hash of their text, the flags and the POV-Ray version
  { cat "$@"; echo "$FLAGS_IMG|$FLAGS_PROBE|$POVVER"; } | sha256sum | cut -c1-32
}

# 1. SDL for every needed pass; a job for every pass not in the cache.
nscenes=0; npasses=0; ncached=0
for scene in $SCENES; do
  name=$(basename "$scene" .rl)
  nscenes=$((nscenes + 1))
  mkdir -p "$WORK/$name/pov"
  "$RAYLAB" compare "$scene" --needs > "$WORK/$name/needs" || die "$scene: cannot list its passes"
  while read -r pass size; do
    npasses=$((npasses + 1))
    if [ "$pass" = probe ]; then
      "$RAYLAB" povgen "$scene" --pass probe -o "$WORK/$name/probe.pov" > /dev/null || die "$scene: povgen probe"
      key=$(key_of "$WORK/$name/probe.pov" "$WORK/$name/probe.rays")
      out="$CACHE/$key.hits"
    else
      "$RAYLAB" povgen "$scene" --pass "$pass" --size "$size" -o "$WORK/$name/$pass.pov" > /dev/null ||
        die "$scene: povgen $pass"
      key=$(key_of "$WORK/$name/$pass.pov")
      out="$CACHE/$key.png"
    fi
    echo "$name $pass $out" >> "$WORK/$name/outputs"
    if [ -s "$out" ]; then
      ncached=$((ncached + 1))
    else
      echo "$name $pass $size $key" >> "$WORK/jobs"
    fi
  done < "$WORK/$name/needs"
done
njobs=$(wc -l < "$WORK/jobs" | tr -d ' ')
echo "validate: $nscenes scenes, $npasses passes: $ncached cached in $CACHE, $njobs to render ($JOBS at a time; $POVVER)"

# 2. Render (render_one above).

if [ "$njobs" -gt 0 ]; then
  : > "$WORK/done"
  export RAYLAB CACHE REPORT FINAL WORK START FLAGS_IMG FLAGS_PROBE POVVER POV_TIMEOUT
  export NJOBS="$njobs" VALIDATE_RENDER_ONE=1
  # parametric and probe jobs first: they are the slow ones.  A failed job
  # (xargs: 123) is in $WORK/errors and its scene becomes ERROR below.
  sort -k2,2r "$WORK/jobs" | xargs -P "$JOBS" -L 1 sh "$0"
  rc=$?
  [ $rc = 0 ] || [ $rc = 123 ] || die "rendering: xargs failed (status $rc)"
  unset VALIDATE_RENDER_ONE
fi

# 3. Check and compare every scene.
failed=""
XFAIL_LIST=tests/data/compare/xfail.list
for scene in $SCENES; do
  name=$(basename "$scene" .rl)
  while read -r n pass out; do
    case "$out" in /*) ;; *) out="$(pwd)/$out" ;; esac
    if [ "$pass" = probe ]; then ln -sf "$out" "$WORK/$name/pov/probe.hits"
    else ln -sf "$out" "$WORK/$name/pov/$pass.png"; fi
  done < "$WORK/$name/outputs"
  xf=""
  if [ -f "$XFAIL_LIST" ]; then
    xf=$(awk -v s="$name" '$1 == s { printf " --xfail %s", $2 }' "$XFAIL_LIST")
  fi
  "$RAYLAB" check --quiet "$scene" > "$WORK/$name/check.txt" 2>&1
  crc=$?
  mkdir -p "$REPORT/img/$name"
  # shellcheck disable=SC2086
  "$RAYLAB" compare "$scene" --pov-dir "$WORK/$name/pov" --expects --json "$WORK/$name/result.json" \
    --out-dir "$REPORT/img/$name" --rel "img/$name" $xf > "$WORK/$name/compare.txt" 2>&1
  rc=$?
  verdict=$(tail -1 "$WORK/$name/compare.txt")
  echo "$verdict; $(tail -1 "$WORK/$name/check.txt")"
  grep -E '^  (FAIL|XPASS|WARN|ERROR) |finding' "$WORK/$name/compare.txt" | cut -c1-220
  povfail=$(awk -v s="$name" '$1 == s { printf "%s%s", sep, $2; sep = "," }' "$WORK/errors")
  [ -n "$povfail" ] && failed="$failed $name(ERROR:POV-Ray:$povfail)"
  grep -q '"verdict": "ERROR"' "$WORK/$name/result.json" 2>/dev/null && [ -z "$povfail" ] &&
    failed="$failed $name(ERROR)"
  [ $rc = 2 ] && [ -z "$povfail" ] && failed="$failed $name(compare)"
  [ $crc != 0 ] && failed="$failed $name(check)"
  [ -s "$WORK/$name/result.json" ] || failed="$failed $name(no-result)"
done

# 4. The report, against the baseline when there is one.
base=""
[ -f "$BASELINE" ] && base="--baseline $BASELINE"
# shellcheck disable=SC2086
"$RAYLAB" compare --report "$REPORT" $base "$WORK"/*/result.json > /dev/null
[ -f "$REPORT/index.html" ] || failed="$failed report"
regs=$(grep -c '"regression": true' "$REPORT/results.json" 2>/dev/null || true)
[ -n "$base" ] && echo "validate: against $BASELINE: ${regs:-0} regressions"

# 5. compare's self-test on doctored POV-Ray outputs (tests/compare-doctored.sh):
# each metric at 10x its documented limit must FAIL by that metric, at 0.5x
# must not; probes moved or missing, masks turned, strips at the border.
sh tests/compare-doctored.sh "$RAYLAB" "$WORK" || failed="$failed doctored-inputs"

# 6. POV-Ray failing in every way validate knows must still give ERROR, a
# non-zero exit and an untouched baseline (fake POV-Rays on PATH).
if [ "${VALIDATE_SELFTEST:-1}" = 1 ]; then
  sh tests/validate-povfail.sh "$RAYLAB" || failed="$failed povray-failure-handling"
fi

# 7. The new report replaces the former one in two renames.
rm -rf "$FINAL.old"
{ [ ! -e "$FINAL" ] || mv "$FINAL" "$FINAL.old"; } && mv "$REPORT" "$FINAL" && rm -rf "$FINAL.old" ||
  die "cannot move $REPORT to $FINAL"
el=$(( $(date +%s) - START ))
echo "validate: report in $FINAL/index.html ($el s)"
if [ -n "$failed" ]; then
  echo "validate: FAILED:$failed"
  exit 1
fi
echo "validate: passed"
