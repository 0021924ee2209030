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
build=${1:-build}
bin=$(realpath "$build/railopt")
big=${RAILOPT_MILLION_EVALUATIONS:-1000000}
small=20000
work=${RAILOPT_MILLION_DIR:-/tmp/railopt-million}
study=studies/pareto-ride-power-stroke.toml
rm -rf "$work"
mkdir -p "$work"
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

echo "== $small evaluations" >&2
run_study $small "$work/small"
echo "== $big evaluations" >&2
run_study "$big" "$work/big"

# Resume: the same study killed (SIGKILL) once 90 % of its cases are
# committed, then resumed; the replay ends at the first progress line that
# shows every replayed case (the lines come every 2 s: that is the resolution).
echo "== kill at 90 % and resume" >&2
kill_at=$((big * 9 / 10))
"$bin" run "$study" "${common[@]}" --quiet --set optimizer.max_evaluations="$big" \
  --out "$work/killed" > /dev/null 2>&1 &
pid=$!
until [ -f "$work/killed/cases.sqlite" ] &&
  [ "$(sqlite3 "$work/killed/cases.sqlite" "SELECT count(*) FROM cases" 2> /dev/null || echo 0)" -ge $kill_at ]; do
  sleep 1
done
kill -9 $pid
wait $pid 2> /dev/null || true
killed_cases=$(cases_of "$work/killed")
start=$(date +%s.%N)
timed "$work/resume.time" "$bin" resume "$work/killed" --threads 2 2>&1 > /dev/null |
  while IFS= read -r line; do echo "$(date +%s.%N) $line"; done > "$work/resume.progress"
replayed_final=$(grep -o '([0-9]* replayed' "$work/resume.progress" | tail -1 | tr -dc 0-9)
replay_end=$(grep -m1 "(${replayed_final} replayed" "$work/resume.progress" | cut -d' ' -f1)
replay_s=$(echo "$replay_end - $start" | bc -l)

echo "== cases --where" >&2
timed "$work/where.time" "$bin" cases "$work/big" --where "$where" --csv > "$work/where.csv"
where_rows=$(($(wc -l < "$work/where.csv") - 1))

echo "== report" >&2
timed "$work/report.time" "$bin" report "$work/big" > /dev/null
page="$work/big/report.html"
page_mb=$(echo "$(stat -c %s "$page") / 1048576" | bc -l)
open_s=n/a
if [ -x bench/runner/chromium-open-time.sh ]; then
  open_s=$(bench/runner/chromium-open-time.sh "$page" || echo n/a)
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
  echo "| killed (SIGKILL) with cases committed | $killed_cases |"
  printf '| resume: replay of the %s recorded cases (to the first progress line showing all, 2 s resolution) | %.1f s |\n' "$replayed_final" "$replay_s"
  printf '| resume: whole run to the end | %.1f s, peak RSS %s MiB |\n' "$(wall_s "$work/resume.time")" "$(rss_mb "$work/resume.time")"
  printf '| `cases --where "%s" --csv` (%s rows) | %.2f s, peak RSS %s MiB |\n' "$where" "$where_rows" "$(wall_s "$work/where.time")" "$(rss_mb "$work/where.time")"
  printf '| `report`: time | %.1f s, peak RSS %s MiB |\n' "$(wall_s "$work/report.time")" "$(rss_mb "$work/report.time")"
  printf '| `report`: page size | %.2f MiB |\n' "$page_mb"
  echo "| \`report\`: opened in Chromium (headless, to the load event) | $open_s |"
} > results/million-study.md
cat results/million-study.md
