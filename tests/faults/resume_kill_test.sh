#!/usr/bin/env bash
# Kill a running study with SIGKILL at a random moment; `railopt resume` must
# finish it with no evaluation lost or duplicated and the same result as an
# uninterrupted run with the same seed. Runs for a sweep, an optimization and
# an optimization over operating scenarios of the pneumatic single-mass model
# (each evaluation ~0.5 ms, so the kill lands mid-study).
#   resume_kill_test.sh RAILOPT_BINARY SOURCE_DIR
set -euo pipefail
railopt=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# shellcheck source=tests/faults/common.sh
source "$(dirname "$0")/common.sh"

{ airmass_study sweep "$source_dir/studies/airmass.toml"; cat <<TOML
[sweep]
method = "lhs"
samples = 3000
seed = 5
TOML
} > "$work/sweep.toml"

{ airmass_study optimize "$source_dir/studies/airmass.toml"; cat <<TOML
[objective]
terms = [{ metric = "rms_accel_g", weight = 1.0, scale = 0.03 }, { metric = "avg_flow_lbm_s", weight = 1.0, scale = 0.1 }]
[[constraints]]
metric = "rms_stroke_in"
max = 0.5
[optimizer]
algorithm = "nlopt:GN_CRS2_LM"  # stochastic and global: uses its whole budget
starts = 2
seed = 3
max_evaluations = 3000
TOML
} > "$work/optimize.toml"

# The optimization over four operating scenarios (input roughness and car
# mass): each design is its four scenario evaluations, recorded as one case.
{ airmass_study optimize "$source_dir/studies/airmass.toml"; cat <<TOML
[objective]
terms = [{ metric = "max(rms_accel_g)", weight = 1.0, scale = 0.03 }, { metric = "mean(avg_flow_lbm_s)", weight = 1.0, scale = 0.1 }]
[[constraints]]
metric = "max(rms_stroke_in)"
max = 0.6
[optimizer]
algorithm = "nlopt:GN_ISRES"  # stochastic, uses its whole budget
starts = 2
seed = 3
max_evaluations = 2000
[[scenarios]]
name = "smooth"
set = { "input.scale" = 0.8 }
[[scenarios]]
name = "rough-heavy"
set = { "input.scale" = 1.2, "vehicle.mc" = 1400.0 }
[[scenarios]]
name = "nominal"
[[scenarios]]
name = "light"
set = { "vehicle.mc" = 1000.0 }
weight = 2.0
TOML
} > "$work/scenarios.toml"

for study in sweep optimize scenarios; do
  "$railopt" run "$work/$study.toml" --out "$work/$study-reference" --json --quiet --threads 2 \
    > "$work/$study-reference.json" 2>/dev/null
  "$railopt" run "$work/$study.toml" --out "$work/$study-killed" --quiet --threads 2 \
    > /dev/null 2>&1 &
  pid=$!
  # A random moment within the first part of the run (1.0-1.5 s into the
  # 7 s study over scenarios, after the recorder's first commits).
  if [ "$study" = scenarios ]; then sleep "1.$(( RANDOM % 6 ))"; else sleep "0.$(( (RANDOM % 6) + 2 ))"; fi
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  recorded=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from cases').fetchone()[0])" "$work/$study-killed/cases.sqlite")
  echo "$study: killed after $recorded recorded evaluations"
  "$railopt" resume "$work/$study-killed" --json --quiet > "$work/$study-resumed.json" 2>/dev/null
  compare_resumed "$work/$study-reference.json" "$work/$study-resumed.json" "$work/$study-killed/cases.sqlite"
done

# One writer per study folder: while a study runs, a second `resume` on its
# folder is refused (exit 2, naming the pid), `cases` still reads; after a
# SIGKILL the kernel has dropped the lock and `resume` completes the study with
# every design recorded once.
"$railopt" run "$work/sweep.toml" --out "$work/busy" --quiet --threads 2 > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do [ -s "$work/busy/cases.sqlite" ] && break; sleep 0.05; done
set +e
message=$("$railopt" resume "$work/busy" --quiet 2>&1 >/dev/null)
code=$?
set -e
kill -0 "$pid" 2>/dev/null || { echo "the first run ended before the second writer tried"; exit 1; }
[ "$code" = 2 ] || { echo "second writer: exit $code, expected 2: $message"; exit 1; }
case "$message" in *"in use by another railopt (pid $pid)"*) ;; *)
  echo "second writer's message does not name pid $pid: $message"; exit 1 ;;
esac
"$railopt" cases "$work/busy" > /dev/null
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
"$railopt" resume "$work/busy" --json --quiet > "$work/busy-resumed.json" 2>/dev/null
compare_resumed "$work/sweep-reference.json" "$work/busy-resumed.json" "$work/busy/cases.sqlite"
echo "second writer refused with exit 2 naming pid $pid; resume after SIGKILL completed"
