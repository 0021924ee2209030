#!/usr/bin/env bash
# The case database of one recorded study (results/case-database.md): its size
# per case, the time of `railopt cases --where` on a typical filter (and of
# --csv), and the time `railopt resume` takes after a kill at 90 % (the last
# 10 % of the cases deleted, the status set back to running, as a SIGKILL
# leaves it) and with only the last case missing (the replay alone).
# Usage: scripts/case-database.sh RAILOPT STUDY_FOLDER [WHERE]
#   STUDY_FOLDER: a complete study folder (`railopt run ... --out FOLDER`); it
#   is only read (the resumes run on copies beside it, FOLDER-kill90 and
#   FOLDER-last, removed at the end). Times: the least wall time of 3 runs for
#   the --where queries, one run for the whole --csv and for each resume;
#   /usr/bin/time's wall, CPU (user + sys) and max RSS.
set -euo pipefail
# shellcheck source=measure-lib.sh
source "$(dirname "$0")/measure-lib.sh"  # resume_copy
railopt=$1
folder=$2
where=${3:-"rms_front_accel_g < 0.025 AND avg_power_kw < 4.5 AND rms_front_stroke_in < 0.6 AND status = 'ok'"}
db="$folder/cases.sqlite"
count() { sqlite3 "file:$1?mode=ro" "SELECT count(*) FROM cases"; }
cases=$(count "$db")
bytes=$(stat -c %s "$db")
version=$(sqlite3 "file:$db?mode=ro" "SELECT value FROM railopt_meta WHERE key = 'schema_version'")
echo "binary: $railopt"
echo "folder: $folder (schema $version)"
printf "cases: %d, file: %d bytes, %.0f bytes per case\n" "$cases" "$bytes" \
  "$(echo "$bytes / $cases" | bc -l)"

least_of() {  # least_of N COMMAND...: "least_wall_s cpu_s max_rss_mb lines" of N runs
  local runs=$1 best="" cpu="" rss="" lines=""
  shift
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %U %S %M" -o "$folder.query-time" "$@" > "$folder.query-out" 2> /dev/null
    read -r wall user sys kb < "$folder.query-time"
    if [ -z "$best" ] || [ "$(echo "$wall < $best" | bc)" = 1 ]; then
      best=$wall cpu=$(echo "$user + $sys" | bc) rss=$kb
    fi
    lines=$(wc -l < "$folder.query-out")
  done
  echo "$best $cpu $((rss / 1024)) $lines"
}
read -r wall cpu rss lines < <(least_of 3 "$railopt" cases "$folder" --where "$where")
echo "cases --where \"$where\": $wall s wall, $cpu s cpu, max RSS $rss MB, $lines lines"
read -r wall cpu rss lines < <(least_of 3 "$railopt" cases "$folder" --where "$where" --csv)
echo "cases --where ... --csv: $wall s wall, $cpu s cpu, max RSS $rss MB, $lines lines"
read -r wall cpu rss lines < <(least_of 1 "$railopt" cases "$folder" --csv)
echo "cases --csv (every case, one run): $wall s wall, $cpu s cpu, max RSS $rss MB, $lines lines"

resume_after() {  # resume_after NAME KEEP: a copy with the cases after KEEP deleted, resumed
  local copy="$folder-$1"
  resume_copy "$folder" "$copy" "$2"
  /usr/bin/time -f "%e %U %S %M" -o "$copy.time" "$railopt" resume "$copy" --quiet --json \
    > "$copy.json" 2> /dev/null || true
  read -r wall user sys kb < "$copy.time"
  local replayed
  replayed=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["summary"]["replayed_evaluations"])' "$copy.json")
  echo "resume with $2 of $cases cases recorded: $wall s wall, $(echo "$user + $sys" | bc) s cpu," \
    "max RSS $((kb / 1024)) MB, $replayed replayed, $(count "$copy/cases.sqlite") cases after"
  rm -rf "$copy" "$copy.time" "$copy.json"
}
resume_after kill90 $((cases * 9 / 10))
resume_after last $((cases - 1))
rm -f "$folder.query-time" "$folder.query-out"
