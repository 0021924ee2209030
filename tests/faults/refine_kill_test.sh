#!/usr/bin/env bash
# SIGKILL a refining Pareto study ([verify] refine) once its first round is
# recorded and before it ends; `railopt resume` must finish the refinement with
# the same cases, the same verified designs and the same rounds as an
# uninterrupted run. The search model is the single-mass pneumatic model
# linearized (actuator.mode = pneumatic-linear), the verify model the same
# model nonlinear, paired with the ideal actuator.
#   refine_kill_test.sh RAILOPT_BINARY SOURCE_DIR
set -euo pipefail
railopt=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# shellcheck source=tests/faults/common.sh
source "$(dirname "$0")/common.sh"

cat > "$work/linear.toml" <<TOML
[study]
model = "airmass"
include = ["$source_dir/studies/airmass.toml"]
[actuator]
mode = "pneumatic-linear"
TOML
{ airmass_study pareto "$work/linear.toml"
  cat <<TOML
[objectives]
metrics = ["rms_accel_g", "avg_flow_lbm_s"]
reference_point = [0.06, 0.3]
[[constraints]]
metric = "rms_stroke_in"
max = 0.6
[optimizer]
method = "nsga2"
population = 20
max_evaluations = 4000
seed = 2
[verify]
model = "$source_dir/studies/airmass.toml"
designs = "every-2nd"
paired_seeds = true
paired_set = { "actuator.mode" = "ideal" }
refine = true
refine_rounds = 4
refine_evaluations = 4000
TOML
} > "$work/refine.toml"

state() {  # state DB KEY: a recorded state entry ("" before it exists)
  [ -s "$1" ] || return 0
  sqlite3 "file:$1?mode=ro" "select value from railopt_state where key = '$2'" 2>/dev/null || true
}

"$railopt" run "$work/refine.toml" --out "$work/reference" --json --quiet --threads 2 \
  > "$work/reference.json" 2>/dev/null
"$railopt" run "$work/refine.toml" --out "$work/killed" --quiet --threads 2 > /dev/null 2>&1 &
pid=$!
db="$work/killed/cases.sqlite"
rounds=0
for _ in $(seq 1 600); do
  rounds=$(state "$db" verification | python3 -c "
import json, sys
text = sys.stdin.read()
print(len(json.loads(text).get('refinement', {}).get('rounds', [])) if text.strip() else 0)")
  [ "$rounds" -ge 1 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
kill -0 "$pid" 2>/dev/null || { echo "the study ended before it could be killed mid-refinement"; exit 1; }
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
[ "$(state "$db" status)" = "running" ] || { echo "killed study not recorded as running"; exit 1; }
echo "killed with $rounds refinement round(s) recorded"
"$railopt" resume "$work/killed" --json --quiet --threads 2 > "$work/resumed.json" 2>/dev/null
compare_resumed "$work/reference.json" "$work/resumed.json" "$db"
python3 - "$work/reference.json" "$work/resumed.json" <<'PY'
import json, sys
ref, res = (json.load(open(p))["verification"] for p in sys.argv[1:3])
assert ref["verified"] == res["verified"], "verified designs differ"
a, b = ref["refinement"], res["refinement"]
assert a["termination"] == b["termination"], (a["termination"], b["termination"])
assert len(a["rounds"]) == len(b["rounds"]), (len(a["rounds"]), len(b["rounds"]))
for x, y in zip(a["rounds"], b["rounds"]):
    for key in ("verified_hypervolume", "search_hypervolume", "surfaces", "designs", "passed"):
        assert x[key] == y[key], (x["round"], key, x[key], y[key])
print(f"ok: refinement resumed: {len(b['rounds'])} rounds ({b['termination']}), "
      f"{len(res['verified'])} verified designs identical, {res['replayed']} replayed")
PY
