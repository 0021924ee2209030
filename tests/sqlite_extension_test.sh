#!/usr/bin/env bash
# The loadable SQLite extension (runner/record/sqlite_extension.cc): another
# SQLite program (Python's sqlite3, not railopt) loads it, reads the
# case_values view of a recorded study, and gets what `railopt cases --csv`
# prints for the same condition; without it the view is refused.
#   sqlite_extension_test.sh RAILOPT EXTENSION SOURCE_DIR
set -euo pipefail
railopt=$1 extension=$2 source=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$railopt" run "$source/studies/pareto-ride-power.toml" --set optimizer.max_evaluations=80 \
  --threads 1 --quiet --out "$tmp/run" > /dev/null
"$railopt" cases "$tmp/run" --where "rms_front_accel_g < 0.05" --csv > "$tmp/railopt.csv"
/usr/bin/python3 - "$tmp/run/cases.sqlite" "${extension%.so}" "$tmp/railopt.csv" <<'PY'
import csv, sqlite3, sys
database, extension, expected = sys.argv[1:]
db = sqlite3.connect(database)
try:
    db.execute("SELECT rms_front_accel_g FROM case_values").fetchall()
    sys.exit("the view read without the extension: the test would not see it")
except sqlite3.OperationalError as e:
    assert "railopt_value" in str(e), e
db.enable_load_extension(True)
db.load_extension(extension)
rows = db.execute("SELECT id, rms_front_accel_g, avg_power_kw FROM case_values"
                  " WHERE rms_front_accel_g < 0.05 ORDER BY id").fetchall()
with open(expected) as f:
    reference = [(int(r["id"]), float(r["rms_front_accel_g"]), float(r["avg_power_kw"]))
                 for r in csv.DictReader(f)]
assert rows, "no case matched: choose another condition"
assert len(rows) == len(reference), (len(rows), len(reference))
for got, want in zip(rows, reference):
    assert got[0] == want[0], (got, want)
    for a, b in zip(got[1:], want[1:]):  # the CSV prints 17 significant digits
        assert abs(a - b) <= 1e-15 * abs(b), (got, want)
# An absent metric is NULL, as in railopt's own view.
absent = db.execute("SELECT count(*) FROM case_values WHERE critical_speed_mph IS NULL").fetchone()
assert absent[0] == db.execute("SELECT count(*) FROM cases").fetchone()[0], absent
print(f"ok: {len(rows)} cases read through the extension")
PY
