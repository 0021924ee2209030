#!/usr/bin/env bash
# Distributed design studies under OpenMPI's mpirun (3 ranks oversubscribed on
# this machine, TCP over loopback): docs/distributed.md.
#   - every algorithm gives the plain run's summary, front and recorded cases
#     on 1, 2 and 3 ranks, with 1 or 2 threads per rank;
#   - a worker killed with SIGKILL aborts the job (OpenMPI's default), and
#     `railopt resume` completes it: the plain run's cases, none twice;
#   - rank 0 killed: the same; a study stopped by --max-time is resumed under
#     mpirun to the same result;
#   - a study file that does not exist: exit 2 and one message, not three.
# Usage: mpi_test.sh RAILOPT_BINARY SOURCE_DIR. Skipped (77) without mpirun.
set -uo pipefail
railopt=$1
source_dir=$2
command -v mpirun > /dev/null || { echo "mpirun not found: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Root in CI containers: OpenMPI refuses root unless told it is meant.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi() {
  local ranks=$1
  shift
  mpirun --oversubscribe -np "$ranks" --mca btl self,tcp --mca btl_tcp_if_include lo \
    --mca oob_tcp_if_include lo "$railopt" "$@"
}
fail() { echo "FAIL: $*"; exit 1; }

gain_study() {  # gain_study KIND TABLES...: a design study of the two local-control gains
  cat <<TOML
[study]
kind = "$1"
model = "$source_dir/studies/vehicle.toml"
set = { "control.law" = "local", "solver.compute_critical_speed" = false }
[[variables]]
key = "control.cv"
lower = 0.0
upper = 30000.0
$2
[[variables]]
key = "control.ca"
lower = 0.0
upper = 3000.0
$3
$4
TOML
}
gain_study sweep "levels = 7" "levels = 6" '[sweep]
method = "grid"' > "$work/grid.toml"
gain_study sweep "" "" '[sweep]
method = "lhs"
samples = 60
seed = 4' > "$work/lhs.toml"
pareto_tables='[objectives]
metrics = ["rms_front_accel_g", "avg_power_kw"]
reference_point = [0.08, 12.0]
[[constraints]]
metric = "rms_rear_stroke_in"
max = 0.5'
gain_study pareto "" "" "$pareto_tables
[optimizer]
method = \"nsga2\"
population = 20
max_evaluations = 300
seed = 2" > "$work/nsga2.toml"
gain_study pareto "" "" "$pareto_tables
[optimizer]
method = \"epsilon\"
levels = 4" > "$work/epsilon.toml"
gain_study optimize "" "" '[objective]
terms = [{ metric = "rms_front_accel_g", weight = 1.0, scale = 0.05 }]
[[constraints]]
metric = "rms_rear_stroke_in"
max = 0.5
[optimizer]
algorithm = "nlopt:LN_COBYLA"
starts = 4
seed = 1
max_evaluations = 600' > "$work/cobyla.toml"
sed 's/algorithm = "nlopt:LN_COBYLA"/algorithm = "ipopt"/; s/starts = 4/starts = 2/' \
  "$work/cobyla.toml" > "$work/ipopt.toml"

# same_study PLAIN_DIR PLAIN.json OTHER_DIR OTHER.json: the same summary (no
# times, no recorder counters) and the same set of recorded cases.
same_study() {
  "$railopt" cases "$1" --json > "$work/a-cases.json" || return 1
  "$railopt" cases "$3" --json > "$work/b-cases.json" || return 1
  python3 - "$2" "$4" "$work/a-cases.json" "$work/b-cases.json" <<'PY'
import json, sys
def summary(path):
    s = json.load(open(path))["summary"]
    # replayed_evaluations: what a resume took from the record, not a result
    return {k: v for k, v in s.items()
            if k not in ("recorder", "replayed_evaluations") and not k.endswith("_s")}
def cases(path):
    out = []
    for c in json.load(open(path))["cases"]:
        c = {k: v for k, v in c.items() if k not in ("id", "wall_time_s", "thread")}
        out.append(json.dumps(c, sort_keys=True))
    return sorted(out)
a, b = summary(sys.argv[1]), summary(sys.argv[2])
assert a == b, f"summaries differ:\n{a}\n{b}"
ca, cb = cases(sys.argv[3]), cases(sys.argv[4])
assert ca == cb, f"recorded cases differ ({len(ca)} and {len(cb)})"
print(f"    same summary and {len(ca)} recorded cases")
PY
}

for study in grid lhs nsga2 epsilon cobyla ipopt; do
  "$railopt" run "$work/$study.toml" --out "$work/$study-plain" --json --quiet \
    > "$work/$study-plain.json" 2> /dev/null || fail "$study: the plain run failed"
  for setup in "1 1" "2 1" "3 1" "3 2"; do
    read -r ranks threads <<< "$setup"
    out="$work/$study-$ranks-$threads"
    mpi "$ranks" run "$work/$study.toml" --out "$out" --json --quiet --threads "$threads" \
      > "$out.json" 2> "$out.err" || { cat "$out.err"; fail "$study on $ranks ranks failed"; }
    echo "$study: $ranks ranks x $threads threads"
    same_study "$work/$study-plain" "$work/$study-plain.json" "$out" "$out.json" \
      || fail "$study on $ranks ranks x $threads threads differs from the plain run"
  done
done

# kill_rank RANK: a 3-rank NSGA-II study killed (SIGKILL) at rank RANK once it
# has recorded some cases; resume (without mpirun) must complete it exactly.
gain_study pareto "" "" "$pareto_tables
[optimizer]
method = \"nsga2\"
population = 40
max_evaluations = 6000
seed = 5" > "$work/long.toml"
"$railopt" run "$work/long.toml" --out "$work/long-plain" --json --quiet > "$work/long-plain.json" 2> /dev/null \
  || fail "the long plain run failed"
kill_rank() {
  local rank=$1 out="$work/long-killed-$1"
  mpi 3 run "$work/long.toml" --out "$out" --json --quiet > "$out.json" 2> "$out.err" &
  local job=$!
  local victim=""
  for _ in $(seq 1 600); do
    sleep 0.05
    if [ -f "$out/cases.sqlite" ] && [ -z "$victim" ]; then
      for pid in $(pgrep -f "$railopt run $work/long.toml"); do
        if tr '\0' '\n' < "/proc/$pid/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then
          victim=$pid
        fi
      done
    fi
    if [ -n "$victim" ]; then
      local recorded
      recorded=$(python3 -c "import sqlite3,sys; print(sqlite3.connect('file:$out/cases.sqlite?mode=ro', uri=True).execute('select count(*) from cases').fetchone()[0])" 2> /dev/null || echo 0)
      if [ "${recorded:-0}" -ge 500 ]; then break; fi
    fi
  done
  [ -n "$victim" ] || fail "rank $rank was not found"
  kill -9 "$victim"
  wait "$job"
  local code=$?
  [ "$code" -ne 0 ] || fail "the job went on after rank $rank was killed (exit 0)"
  echo "rank $rank killed after ${recorded:-0} recorded cases: the job ended with exit $code"
  # mpirun has ended, but a rank it signalled may still be exiting and hold the
  # folder's lock: resume would rightly refuse. Its command line is gone once
  # its main thread has exited while other threads still hold the files, so
  # wait for the lock itself to be free (util-linux flock).
  if ! flock -w 60 "$out/.railopt.lock" true; then
    local holder
    holder=$(cat "$out/.railopt.lock" 2> /dev/null)
    ps -o pid,stat,wchan:32,etime,args -p "$holder" || true
    grep -E "^(State|Threads)" "/proc/$holder/status" 2> /dev/null || true
    fail "the killed job's folder was still locked 60 s after mpirun ended (pid $holder)"
  fi
  "$railopt" resume "$out" --json --quiet > "$out-resumed.json" 2> "$out-resumed.err"
  code=$?
  [ "$code" -eq 0 ] || { cat "$out-resumed.err"; fail "resume after rank $rank was killed failed (exit $code)"; }
  same_study "$work/long-plain" "$work/long-plain.json" "$out" "$out-resumed.json" \
    || fail "the resumed study differs from the plain run (rank $rank killed)"
  python3 - "$out/cases.sqlite" <<'PY' || fail "a case was recorded twice"
import sqlite3, sys
total, distinct = sqlite3.connect(sys.argv[1]).execute("select count(*), count(distinct point) from cases").fetchone()
assert total == distinct, (total, distinct)
print(f"    {total} evaluations recorded once each")
PY
}
kill_rank 1
kill_rank 0

# A study stopped by its time budget under mpirun, resumed under mpirun.
mpi 3 run "$work/cobyla.toml" --out "$work/budget" --json --quiet --threads 1 --max-time 0.3 \
  > "$work/budget-first.json" 2> /dev/null || fail "the budgeted run failed"
mpi 3 resume "$work/budget" --json --quiet > "$work/budget.json" 2> /dev/null \
  || fail "resume under mpirun failed"
echo "cobyla stopped by --max-time 0.3, resumed under mpirun"
same_study "$work/cobyla-plain" "$work/cobyla-plain.json" "$work/budget" "$work/budget.json" \
  || fail "the study resumed under mpirun differs from the plain run"

# A study that does not exist: exit 2 on every rank, one message.
mpi 3 run "$work/no-such-study.toml" > "$work/missing.out" 2> "$work/missing.err"
code=$?
[ "$code" -eq 2 ] || { cat "$work/missing.err"; fail "a missing study file gave exit $code, not 2"; }
messages=$(grep -c "railopt: error" "$work/missing.err")
[ "$messages" -eq 1 ] || { cat "$work/missing.err"; fail "$messages error messages, not one"; }
echo "missing study: exit 2, one message"
echo "mpi: all checks passed"
