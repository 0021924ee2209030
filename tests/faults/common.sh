# Shared by the fault tests (sourced): the pneumatic single-mass design study
# they run, and the check that a resumed study equals an uninterrupted one.

# airmass_study KIND MODEL: the [study] header and the two variables (kf and
# valve size) of a study of the single-mass model in MODEL.
airmass_study() {
  cat <<TOML
[study]
kind = "$1"
model = "$2"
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

# compare_resumed REFERENCE.json RESUMED.json DB: the same cases (inputs and
# metrics, in order) and every evaluation recorded once in DB.
compare_resumed() {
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
