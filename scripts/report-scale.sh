#!/usr/bin/env bash
# `railopt report` at a study's real size and at a million cases
# (results/report-scale.md; the method is in docs/reports.md, "A study of many
# evaluations"):
#  1. runs the joint study studies/pareto-full-car-pneumatic.toml (20 000
#     evaluations, 2 threads) without its [verify] section (the time-domain
#     verification is not the report's business and takes minutes);
#  2. grows a copy of its database to N cases with
#     scripts/dashboard-synth-cases.py (the real rows appended again in order:
#     real shape and size, the real front; for timing, never for results);
#  3. for each folder: `railopt report` under /usr/bin/time -v (wall time, peak
#     RSS), the page's size, and headless Chromium's time to open it
#     (--screenshot of 1400 x 3000, which lays out and paints the page; and
#     --dump-dom), each the best of three, less the same on about:blank
#     (Chromium's own start).
# Usage: scripts/report-scale.sh RAILOPT_BINARY WORK_DIR [N]
# Prints a markdown table. Needs ~1 GB of disk per million cases in WORK_DIR.
set -euo pipefail
railopt=$1
work=$2
total=${3:-1000000}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
chromium=$(command -v chromium || command -v chromium-browser)
mkdir -p "$work"

study="$work/joint.toml"
# Without [verify] (the last section of the file), the model path absolute.
sed -e '/^\[verify\]/,$d' -e "s#^model = \"vehicle.toml\"#model = \"$source_dir/studies/vehicle.toml\"#" \
  "$source_dir/studies/pareto-full-car-pneumatic.toml" > "$study"
if [ ! -f "$work/joint/cases.sqlite" ]; then
  "$railopt" run "$study" --out "$work/joint" --threads 2 --quiet > /dev/null
fi
big="$work/joint-$total"
if [ ! -f "$big/cases.sqlite" ]; then
  /usr/bin/python3 "$source_dir/scripts/dashboard-synth-cases.py" "$work/joint" "$big" "$total" >&2
fi

# best_of_three, browser
source "$source_dir/scripts/measure-lib.sh"

echo "| folder | cases | database | report wall | report peak RSS | page | Chromium screenshot (over about:blank) | Chromium --dump-dom (over about:blank) |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
blank_shot=$(best_of_three browser screenshot about:blank)
blank_dom=$(best_of_three browser dom about:blank)
for dir in "$work/joint" "$big"; do
  cases=$(/usr/bin/python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT count(*) FROM cases').fetchone()[0])" "$dir/cases.sqlite")
  db_mb=$(du -m "$dir/cases.sqlite" | cut -f1)
  /usr/bin/time -v "$railopt" report "$dir" 2> "$dir/report.time" > /dev/null
  wall=$(grep "Elapsed (wall clock)" "$dir/report.time" | awk '{print $NF}')
  rss_kb=$(grep "Maximum resident set size" "$dir/report.time" | awk '{print $NF}')
  page_b=$(stat -c %s "$dir/report.html")
  shot=$(best_of_three browser screenshot "file://$dir/report.html")
  dom=$(best_of_three browser dom "file://$dir/report.html")
  /usr/bin/python3 - "$dir" "$cases" "$db_mb" "$wall" "$rss_kb" "$page_b" "$shot" "$blank_shot" "$dom" "$blank_dom" <<'PY'
import os, sys
d, cases, db, wall, rss, page, shot, bshot, dom, bdom = sys.argv[1:]
print("| %s | %d | %s MB | %s | %.0f MB | %.2f MB | %.2f s (%.2f s) | %.2f s (%.2f s) |" % (
    os.path.basename(d), int(cases), db, wall, int(rss) / 1024, int(page) / 1e6,
    float(shot), float(shot) - float(bshot), float(dom), float(dom) - float(bdom)))
PY
done
