#!/usr/bin/env bash
# Kill a running study with SIGKILL at a random moment; `railopt resume` must
# finish it with no evaluation lost or duplicated and the same result as an
# uninterrupted run with the same seed. Runs for a sweep and an optimization of
# the pneumatic single-mass model (each evaluation ~0.5 ms, so the kill lands
# mid-study).
#   resume_kill_test.sh RAILOPT_BINARY SOURCE_DIR
set -euo pipefail
railopt=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The pneumatic single-mass model over kf and valve size, shared by both studies.
header() {  # header KIND
  cat <<TOML
[study]
kind = "$1"
model = "$source_dir/studies/airmass.toml"
set = { "sim.integrator" = "dysys-rk4", "sim.dt" = 0.001 }
[[variables]]
key = "actuator.kf"
lower = 0.00005
upper = 0.003
scale = "log"
[[variables]]
key = "valve.max_area"
lower = 0.05
upper = 0.3
TOML
}

{ header sweep; cat <<TOML
[sweep]
method = "lhs"
samples = 3000
seed = 5
TOML
} > "$work/sweep.toml"

{ header optimize; cat <<TOML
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

compare() {  # compare REFERENCE.json RESUMED.json DB
  python3 - "$@" <<'PY'
import json, sqlite3, sys
ref, res = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
a, b = ref["cases"], res["cases"]
assert len(a) == len(b), (len(a), len(b))
for x, y in zip(a, b):
    assert x["inputs"] == y["inputs"], (x["name"], x["inputs"], y["inputs"])
    assert x["metrics"] == y["metrics"], x["name"]
db = sqlite3.connect(sys.argv[3])
total, distinct = db.execute("select count(*), count(distinct point) from cases").fetchone()
assert total == distinct, "duplicated evaluations"
print(f"ok: {len(a)} cases identical, {total} evaluations recorded once each, "
      f"{res['summary'].get('replayed_evaluations')} replayed on resume")
PY
}

for study in sweep optimize; do
  "$railopt" run "$work/$study.toml" --out "$work/$study-reference" --json --quiet --threads 2 \
    > "$work/$study-reference.json" 2>/dev/null
  "$railopt" run "$work/$study.toml" --out "$work/$study-killed" --quiet --threads 2 \
    > /dev/null 2>&1 &
  pid=$!
  # A random moment within the first part of the run.
  sleep "0.$(( (RANDOM % 6) + 2 ))"
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  recorded=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from cases').fetchone()[0])" "$work/$study-killed/cases.sqlite")
  echo "$study: killed after $recorded recorded evaluations"
  "$railopt" resume "$work/$study-killed" --json --quiet > "$work/$study-resumed.json" 2>/dev/null
  compare "$work/$study-reference.json" "$work/$study-resumed.json" "$work/$study-killed/cases.sqlite"
done
