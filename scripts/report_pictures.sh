#!/usr/bin/env bash
# Pictures of a `grasp report` page, one PNG per section, as docs/results.md
# shows them: the page opened from disk by headless Chromium, one section at a
# time (index.html?only=ID), cropped to what it drew.
#   scripts/report_pictures.sh REPORT_DIR OUT_DIR [ID...]
# IDs default to every section and 3-D view the page has. Needs chromium
# (scripts/setup.sh installs it); with ImageMagick's `convert` on PATH each
# picture is trimmed to what was drawn, else it is left at the window's size.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: scripts/report_pictures.sh REPORT_DIR OUT_DIR [ID...]" >&2
  exit 2
fi
report=$(cd "$1" && pwd)/index.html
out=$2
shift 2
[ -f "$report" ] || { echo "report_pictures: $report: not found (a folder made by grasp report?)" >&2; exit 2; }
mkdir -p "$out"
if [ $# -eq 0 ]; then
  mapfile -t ids < <(grep -o '<section id="[^"]*"\|<div class="view" id="[^"]*"' "$report" | sed 's/.*id="//; s/"$//')
else
  ids=("$@")
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
for id in "${ids[@]}"; do
  png="$out/$id.png"
  timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars \
    --user-data-dir="$profile" --window-size=1200,2400 --virtual-time-budget=15000 --screenshot="$png" \
    "file://$report?only=$id" > /dev/null 2>&1
  if command -v convert > /dev/null; then convert "$png" -trim -bordercolor white -border 12 "$png"; fi
  echo "$png"
done
