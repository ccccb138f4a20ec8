#!/bin/sh
# bench/report.md from one `make bench` run: the time-against-error points
# (results.csv, written by bench_accuracy --sweep) with their plots, the
# whole images against POV-Ray (images.csv, bench/images.sh) as ratios, and
# the other programs' output as they printed it (OUT/logs/*.txt).
#   sh bench/report.sh OUT
set -u
OUT=${1:-bench}
r="$OUT/report.md"
{
  echo "# raylab benchmarks"
  echo
  echo "Written by \`make bench\` on $(date -u '+%Y-%m-%d %H:%M UTC'), $(uname -m), $(nproc 2>/dev/null || echo '?') cores"
  echo "(load average $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')): one run; the machine may be shared, so read"
  echo "ratios measured in the same run rather than absolute times.  docs/benchmarks.md says how each number is made."
  echo
  echo "## Error against time per ray (the Pareto front)"
  echo
  echo "Same seeded rays for every run; error = largest distance from the independent reference's first hit"
  echo "(bench_accuracy) out of the tangency band; missed = first hits the reference has that the run lacks."
  echo
  for k in explicit parametric quadric; do
    [ -f "$OUT/pareto-$k.svg" ] && echo "![$k](pareto-$k.svg)" && echo
  done
  if [ -f "$OUT/results.csv" ]; then
    echo "| surface | solver | setting | ns / ray | max error | missed |"
    echo "|---|---|---|---:|---:|---:|"
    tail -n +2 "$OUT/results.csv" | awk -F, '{ printf "| %s | %s | %s | %.0f | %s | %s |\n", $1, $2, $3, $5, $6, $7 }'
    echo
  fi
  if [ -f "$OUT/images.csv" ]; then
    echo "## Whole images with shadows: raylab render against POV-Ray (CPU seconds, one run)"
    echo
    echo "| scene | size | program | setting | CPU s | peak KiB | POV-Ray at 1e-6 (or closed) / this |"
    echo "|---|---|---|---|---:|---:|---:|"
    awk -F, 'NR > 1 { row[NR] = $0; if ($3 == "povray" && ($4 == "accuracy 0.000001" || $4 == "accuracy closed")) ref[$1 "," $2] = $5 }
      END { for (i = 2; i <= NR; i++) { split(row[i], f, ","); k = f[1] "," f[2];
        ratio = (f[5] > 0 && ref[k] > 0) ? sprintf("%.2f", ref[k] / f[5]) : "-";
        printf "| %s | %s | %s | %s | %s | %s | %s |\n", f[1], f[2], f[3], f[4], f[5], f[6], ratio } }' "$OUT/images.csv"
    echo
  fi
  if [ -f "$OUT/threads.csv" ]; then
    echo "## raylab render from 1 to 2 threads (wall seconds, median of 5)"
    echo
    echo "| scene | size | threads | wall s | speed-up over 1 thread |"
    echo "|---|---|---:|---:|---:|"
    awk -F, 'NR > 1 { if ($3 == 1) one[$1] = $4
      printf "| %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, (one[$1] > 0 && $4 > 0) ? sprintf("%.2f", one[$1] / $4) : "-" }' \
      "$OUT/threads.csv"
    echo
  fi
  if [ -f "$OUT/passes.csv" ]; then
    echo "## POV-Ray passes: the ones the checks need against all (bench/passes.sh, CPU seconds, one run)"
    echo
    echo "| scene | passes needed | of | POV-Ray s needed | POV-Ray s all | all / needed |"
    echo "|---|---:|---:|---:|---:|---:|"
    awk -F, 'NR > 1 { if (!($1 in all)) order[++n] = $1; all[$1] += $4; na[$1]++
        if ($3 == "yes") { need[$1] += $4; nn[$1]++ } }
      END { for (i = 1; i <= n; i++) { k = order[i]
        printf "| %s | %d | %d | %.2f | %.2f | %s |\n", k, nn[k], na[k], need[k], all[k],
          (need[k] > 0 ? sprintf("%.1f", all[k] / need[k]) : "-") } }' "$OUT/passes.csv"
    echo
  fi
  for f in "$OUT"/logs/*.txt; do
    [ -f "$f" ] || continue
    echo "## $(basename "$f" .txt)"
    echo
    echo '```'
    cat "$f"
    echo '```'
    echo
  done
} > "$r"
echo "bench: report in $r"
