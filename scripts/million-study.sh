#!/usr/bin/env bash
# The million-evaluation study and its 20 000-evaluation reference, on two
# threads: wall time, evaluations per second, the case database per case,
# resume after a SIGKILL at 90 %, `cases --where`, `report` (time, page size)
# and the peak resident set of each. Writes results/million-study.md.
#   scripts/million-study.sh [BUILD_DIR]      (RAILOPT_MILLION_EVALUATIONS=N to scale down)
# The study: studies/pareto-ride-power-stroke.toml (three gains, lag1 actuator,
# three objectives) with a population of 200; only the evaluation budget differs.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=measure-lib.sh
source scripts/measure-lib.sh  # best_of_three, browser, resume_copy
build=${1:-build}
bin=$(realpath "$build/railopt")
big=${RAILOPT_MILLION_EVALUATIONS:-1000000}
small=20000
work=${RAILOPT_MILLION_DIR:-/tmp/railopt-million}
study=studies/pareto-ride-power-stroke.toml
# RAILOPT_MILLION_REUSE=1 keeps the two studies of an earlier run in $work
# (their table rows come from their own logs) and redoes the steps after them.
if [ "${RAILOPT_MILLION_REUSE:-0}" != 1 ]; then rm -rf "$work"; fi
mkdir -p "$work"
rm -rf "$work/killed"
common=(--set optimizer.population=200 --threads 2)
where='rms_front_accel_g < 0.04 AND avg_power_kw < 4'

# timed LOG COMMAND...: runs COMMAND under /usr/bin/time -v into LOG.
timed() {
  local log=$1; shift
  /usr/bin/time -v -o "$log" "$@"
}
wall_s() {  # the elapsed time of a /usr/bin/time -v log, in s
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0;
    for (i = 1; i <= n; ++i) s = s * 60 + t[i]; print s}' "$1"
}
rss_mb() { awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$1"; }
cases_of() { sqlite3 "$1/cases.sqlite" "SELECT count(*) FROM cases"; }
db_bytes() { local s=0 f; for f in "$1"/cases.sqlite*; do s=$((s + $(stat -c %s "$f"))); done; echo $s; }

run_study() {  # run_study N DIR: the study with a budget of N evaluations
  timed "$2.time" "$bin" run "$study" "${common[@]}" --quiet \
    --set optimizer.max_evaluations="$1" --out "$2" > /dev/null
}
row() {  # row N DIR: a line of the scale table
  local n=$1 dir=$2 w c b
  w=$(wall_s "$dir.time")
  c=$(cases_of "$dir")
  b=$(db_bytes "$dir")
  printf '| %s | %s | %.1f | %.0f | %.1f | %.0f | %s |\n' "$n" "$c" "$w" \
    "$(echo "$n / $w" | bc -l)" "$(echo "$b / 1048576" | bc -l)" "$(echo "$b / $c" | bc -l)" \
    "$(rss_mb "$dir.time")"
}

for pair in "$small small" "$big big"; do
  set -- $pair
  if [ ! -s "$work/$2.time" ] || [ "${RAILOPT_MILLION_REUSE:-0}" != 1 ]; then
    echo "== $1 evaluations" >&2
    run_study "$1" "$work/$2"
  fi
done

# Resume: the same study killed (SIGKILL) at 90 % of the uninterrupted run's
# wall time, then resumed to the end (the replay of what was recorded, then the
# rest); and the replay alone: a copy of the finished study with its last case
# removed and its status set back to running, as a kill just before the end
# leaves it.
echo "== kill at 90 % and resume" >&2
big_wall=$(wall_s "$work/big.time")
"$bin" run "$study" "${common[@]}" --quiet --set optimizer.max_evaluations="$big" \
  --out "$work/killed" > /dev/null 2>&1 &
pid=$!
sleep "$(echo "0.9 * $big_wall" | bc -l)"
kill -9 $pid 2> /dev/null || true
wait $pid 2> /dev/null || true
killed_cases=$(cases_of "$work/killed")
timed "$work/resume.time" "$bin" resume "$work/killed" --threads 2 --quiet > /dev/null
resume_copy "$work/big" "$work/replay" $(($(sqlite3 "$work/big/cases.sqlite" "SELECT max(id) FROM cases") - 1))
replayed_cases=$(cases_of "$work/replay")
timed "$work/replay.time" "$bin" resume "$work/replay" --threads 2 --quiet > /dev/null

echo "== cases --where" >&2
timed "$work/where.time" "$bin" cases "$work/big" --where "$where" --csv > "$work/where.csv"
where_rows=$(($(wc -l < "$work/where.csv") - 1))

echo "== report" >&2
timed "$work/report.time" "$bin" report "$work/big" > /dev/null
page="$work/big/report.html"
page_mb=$(echo "$(stat -c %s "$page") / 1048576" | bc -l)
# Headless Chromium laying out and painting the page (--screenshot), the best
# of three, less the same for about:blank (the browser's own start), as
# scripts/report-scale.sh measures it.
open_s=n/a
if command -v chromium > /dev/null || command -v chromium-browser > /dev/null; then
  page_shot=$(best_of_three browser screenshot "file://$page")
  blank_shot=$(best_of_three browser screenshot about:blank)
  open_s=$(printf '%.1f s over about:blank (%.1f s in all)' "$(echo "$page_shot - $blank_shot" | bc -l)" "$page_shot")
fi

{
  echo "# A million evaluations"
  echo
  echo "Written by \`scripts/million-study.sh\` ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, code"
  echo "$(git rev-parse --short HEAD)). The study: \`$study\` with \`${common[*]}\`; only"
  echo "\`optimizer.max_evaluations\` differs. Evaluations that repeat a recorded point are answered"
  echo "from the database, so a study holds fewer cases than evaluations."
  echo
  echo "| evaluations | cases | wall (s) | evaluations/s | database (MiB) | database per case (bytes) | peak RSS (MiB) |"
  echo "|---:|---:|---:|---:|---:|---:|---:|"
  row $small "$work/small"
  row "$big" "$work/big"
  echo
  echo "| step, on the $big-evaluation study | figure |"
  echo "|---|---:|"
  echo "| killed (SIGKILL) at 90 % of the run's wall time, cases committed | $killed_cases |"
  printf '| resume of it to the end (replay, then the rest) | %.1f s, peak RSS %s MiB |\n' "$(wall_s "$work/resume.time")" "$(rss_mb "$work/resume.time")"
  printf '| replay alone: resume of the finished study less its last case (%s cases) | %.1f s, peak RSS %s MiB |\n' "$replayed_cases" "$(wall_s "$work/replay.time")" "$(rss_mb "$work/replay.time")"
  printf '| `cases --where "%s" --csv` (%s rows) | %.2f s, peak RSS %s MiB |\n' "$where" "$where_rows" "$(wall_s "$work/where.time")" "$(rss_mb "$work/where.time")"
  printf '| `report`: time | %.1f s, peak RSS %s MiB |\n' "$(wall_s "$work/report.time")" "$(rss_mb "$work/report.time")"
  printf '| `report`: page size | %.2f MiB |\n' "$page_mb"
  echo "| \`report\`: opened in Chromium (headless, to the load event) | $open_s |"
} > results/million-study.md
cat results/million-study.md
