#!/bin/sh
# Screenshot of the validation report in headless Chromium, to look at it
# as a person would (docs/validate.md).
#   sh tests/report-screenshot.sh [REPORT_HTML] [OUT_PNG]
# defaults: report/index.html, report/screenshot.png.  Needs Debian's
# `chromium` (apt-get install chromium); skips with a reason without it.
set -u
html=${1:-report/index.html}
out=${2:-report/screenshot.png}
[ -f "$html" ] || { echo "report-screenshot: no $html (run make validate)" >&2; exit 1; }
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "report-screenshot: skipped: chromium is not installed"; exit 0; }
case "$html" in /*) url="file://$html" ;; *) url="file://$(pwd)/$html" ;; esac
case "$out" in /*) ;; *) out="$(pwd)/$out" ;; esac
profile=$(mktemp -d)
"$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --screenshot="$out" --window-size=1200,2000 "$url" > "$profile/log" 2>&1
rc=$?
rm -rf "$profile"
[ $rc = 0 ] && [ -s "$out" ] || { echo "report-screenshot: chromium failed ($rc)" >&2; exit 1; }
echo "report-screenshot: $out"
