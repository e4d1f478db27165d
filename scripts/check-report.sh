#!/usr/bin/env bash
# Opens a report in headless Chromium, fails on any console error, and saves a PNG of the
# page. Usage: scripts/check-report.sh REPORT_DIR [OUT.png]
set -euo pipefail
dir=${1:?usage: check-report.sh REPORT_DIR [OUT.png]}
png=${2:-$dir/report.png}
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$browser" ]; then
    echo "check-report: no Chromium found (Debian: apt-get install chromium)" >&2
    exit 2
fi
page="file://$(cd "$dir" && pwd)/index.html"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --enable-logging=stderr --v=0 --window-size=1200,9000 \
    --screenshot="$png" "$page" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
# Console messages are logged as "CONSOLE(line)] message"; any of them on a script-free
# page is an error (a failed resource, a parse problem).
if grep -E ':CONSOLE\(|Uncaught|Failed to load' "$log" >&2; then
    echo "check-report: console errors in $page" >&2
    exit 1
fi
[ -s "$png" ] || { echo "check-report: no screenshot written" >&2; exit 1; }
echo "check-report: $page renders without console errors → $png"
