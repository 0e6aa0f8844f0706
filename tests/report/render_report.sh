#!/bin/sh
# Headless check of a camimu report.html: renders it in Chromium, prints the page's own check
# marker (<div id="camimu-check">plots=N nonempty=M errors=E expected=K drawn=NAMES ...</div>) and, when a
# second argument is given, saves a screenshot there.
#
#   tests/report/render_report.sh REPORT.html [SCREENSHOT.png]
#
# Exit: 0 every plot drew and no JS error; 1 check failed; 2 usage; 77 no Chromium (skip).
# The browser runs offline-only flags; the page's Content-Security-Policy forbids any fetch.
set -u
html=${1:-}
png=${2:-}
[ -n "$html" ] && [ -f "$html" ] || { echo "usage: $0 REPORT.html [SCREENSHOT.png]" >&2; exit 2; }
browser=${CHROMIUM:-}
if [ -z "$browser" ]; then
  for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then browser=$b; break; fi
  done
fi
[ -n "$browser" ] && command -v "$browser" >/dev/null 2>&1 || { echo "chromium not installed (apt-get install -y chromium): skipping" >&2; exit 77; }

case "$html" in /*) url="file://$html" ;; *) url="file://$(pwd)/$html" ;; esac
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT INT TERM
run() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --disable-extensions \
    --disable-dev-shm-usage --hide-scrollbars --user-data-dir="$profile" --virtual-time-budget=5000 "$@" "$url"
}
dom=$(run --dump-dom 2>/dev/null)
marker=$(printf '%s' "$dom" | grep -o '<div id="camimu-check"[^<]*</div>' | head -n 1 | sed 's/<[^>]*>//g')
echo "camimu-check: ${marker:-<missing>}"
if [ -n "$png" ]; then
  run --screenshot="$png" --window-size=1400,7200 >/dev/null 2>&1
  [ -s "$png" ] && echo "screenshot: $png" || echo "screenshot failed" >&2
fi
plots=$(printf '%s' "$marker" | sed -n 's/.*plots=\([0-9]*\).*/\1/p')
nonempty=$(printf '%s' "$marker" | sed -n 's/.*nonempty=\([0-9]*\).*/\1/p')
errors=$(printf '%s' "$marker" | sed -n 's/.*errors=\([0-9]*\).*/\1/p')
expected=$(printf '%s' "$marker" | sed -n 's/.*expected=\([0-9]*\).*/\1/p')
if [ -n "$plots" ] && [ "$plots" = "$expected" ] && [ "$plots" = "$nonempty" ] && [ "$errors" = "0" ] && [ "$plots" -gt 0 ]; then
  exit 0
fi
exit 1
