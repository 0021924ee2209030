#!/usr/bin/env bash
# SIGKILL a Pareto study 20 times, resuming after each kill (and killing the
# resumed run again): the final front and the set of recorded cases must equal
# an uninterrupted run's, with every design recorded once. Each run is killed a
# seeded random 0-400 ms after its first new commit (the writer commits every
# 0.5 s), so every cycle makes progress and the kills land anywhere: in an
# evaluation, in the recording, in a commit, between generations.
#   kill_cycles_test.sh RAILOPT_BINARY SOURCE_DIR
set -euo pipefail
railopt=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
kills=${RAILOPT_KILL_CYCLES:-20}

# The single-mass pneumatic Pareto study of studies/pareto-pneumatic-flow.toml,
# with a budget of 60 000 evaluations (about 20 s on a quiet host) so that 20 kills fit in it.
# The test is of exact resume, not of the physics: DYSYS' fixed-step RK4 (about
# 8x cheaper than the study's error-controlled integrator) without the study's
# step check, which that step would fail.
sed -e "s|^model = .*|model = \"$source_dir/studies/airmass.toml\"|" \
    -e "s|^max_evaluations = .*|max_evaluations = 60000|" \
    -e "s|\"sim.integrator\" = \"adaptive\"|\"sim.integrator\" = \"dysys-rk4\"|" \
    -e "/^\[step_check\]/,/^$/d" \
    "$source_dir/studies/pareto-pneumatic-flow.toml" > "$work/pareto.toml"
grep -q "max_evaluations = 60000" "$work/pareto.toml"
grep -q '"sim.integrator" = "dysys-rk4"' "$work/pareto.toml"
! grep -q "step_check" "$work/pareto.toml"

count() {  # count DB: recorded evaluations (0 before the database exists)
  [ -s "$1" ] || { echo 0; return; }
  python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from cases').fetchone()[0])" "$1" 2>/dev/null || echo 0
}

"$railopt" run "$work/pareto.toml" --out "$work/reference" --json --quiet --threads 2 \
  > "$work/reference.json" 2>/dev/null
mapfile -t delays < <(python3 -c "
import random; r = random.Random(19)
print('\n'.join('%.3f' % (r.random() * 0.4) for _ in range($kills)))")

db="$work/killed/cases.sqlite"
killed=0
for i in $(seq 0 $((kills - 1))); do
  before=$(count "$db")
  if [ "$i" -eq 0 ]; then
    "$railopt" run "$work/pareto.toml" --out "$work/killed" --quiet --threads 2 >/dev/null 2>&1 &
  else
    "$railopt" resume "$work/killed" --quiet --threads 2 >/dev/null 2>&1 &
  fi
  pid=$!
  while kill -0 "$pid" 2>/dev/null && [ "$(count "$db")" -le "$before" ]; do sleep 0.01; done
  sleep "${delays[$i]}"
  if kill -KILL "$pid" 2>/dev/null; then killed=$((killed + 1)); fi
  wait "$pid" 2>/dev/null || true
  echo "cycle $((i + 1)): started with $before recorded, killed $(printf %.0f "${delays[$i]}e3") ms after a commit with $(count "$db")"
done
"$railopt" resume "$work/killed" --json --quiet --threads 2 > "$work/resumed.json" 2>/dev/null

python3 - "$work/reference.json" "$work/resumed.json" "$work/reference/cases.sqlite" "$db" \
  "$killed" "$kills" <<'PY'
import json, sqlite3, sys
ref, res = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
killed, wanted = int(sys.argv[5]), int(sys.argv[6])
assert killed == wanted, f"only {killed} of {wanted} kills landed before the study ended"
front = lambda doc: [(c["inputs"], c["metrics"]) for c in doc["cases"]]
assert front(ref) == front(res), "the final fronts differ"
assert ref["summary"]["hypervolume"] == res["summary"]["hypervolume"]
def cases(path):
    db = sqlite3.connect(path)
    rows = db.execute("select point, status, metrics from cases order by id").fetchall()
    total, distinct = db.execute("select count(*), count(distinct point) from cases").fetchone()
    assert total == distinct, f"{path}: {total - distinct} duplicated evaluations"
    return rows
a, b = cases(sys.argv[3]), cases(sys.argv[4])
assert sorted(a) == sorted(b), f"case sets differ: {len(a)} against {len(b)}"
print(f"ok: {killed} kills and resumes; the front of {len(res['cases'])} designs, its "
      f"hypervolume and the {len(b)} recorded cases equal the uninterrupted run's, "
      "each case recorded once")
PY
