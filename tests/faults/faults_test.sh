#!/usr/bin/env bash
# Faults injected into design studies, and survived:
#  1. disk full: a study whose files may not grow past a limit (RLIMIT_FSIZE,
#     the kernel's own per-process file-size limit: what a full disk or a quota
#     does to a write) exits 4 with its result printed; with the limit lifted,
#     `resume` completes it with no case lost or duplicated;
#  2. a corrupt, truncated, emptied or missing database: `resume` refuses with
#     exit 2 naming the file, and leaves the folder as it was;
#  3. the study file, its model study file or a data file changed between run
#     and resume: `resume` refuses with exit 2 naming the file that changed;
#  4. an evaluation that hangs (1000x the usual time): the study's
#     evaluation_timeout_s records it as a failed case "timeout" and the study
#     goes on; --max-time stops a study even inside such an evaluation.
#   faults_test.sh RAILOPT_BINARY SOURCE_DIR
set -euo pipefail
railopt=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect_refusal LABEL TEXT COMMAND...: exit 2 and a message containing TEXT.
expect_refusal() {
  local label=$1 text=$2 message code
  shift 2
  set +e
  message=$("$@" 2>&1 >/dev/null)
  code=$?
  set -e
  [ "$code" = 2 ] || fail "$label: exit $code, expected 2: $message"
  case "$message" in *"$text"*) ;; *) fail "$label: message lacks '$text': $message" ;; esac
  echo "ok: $label refused (exit 2): ${message#railopt: error: }"
}

# shellcheck source=tests/faults/common.sh
source "$(dirname "$0")/common.sh"

cp "$source_dir/studies/airmass.toml" "$work/model.toml"
{ airmass_study sweep model.toml; cat <<TOML
[sweep]
method = "lhs"
samples = 4000
seed = 5
TOML
} > "$work/sweep.toml"
"$railopt" run "$work/sweep.toml" --out "$work/reference" --json --quiet > "$work/reference.json"

# 1. Disk full. The limit (bash's ulimit -f: 512-byte blocks here, 1.5 MiB)
# lets the study create its database and record about half of its 4000 cases
# (3 MiB when complete). stdout goes through a pipe to a file outside the
# limit (a terminal in real use).
set +e
(ulimit -f 3072; exec "$railopt" run "$work/sweep.toml" --out "$work/full" --json --quiet) \
  2> "$work/full.err" | cat > "$work/full.json"
code=${PIPESTATUS[0]}
set -e
[ "$code" = 4 ] || fail "disk full: exit $code, expected 4: $(cat "$work/full.err")"
grep -q "case recorder stopped" "$work/full.err" || fail "disk full: no recorder error: $(cat "$work/full.err")"
python3 - "$work/reference.json" "$work/full.json" <<'PY'
import json, sys
ref, got = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert got["cases"] == ref["cases"], "the printed result differs from the uninterrupted run's"
assert got["summary"].get("recorder_error"), "the JSON result does not say the record is incomplete"
print(f"ok: disk full: exit 4, the whole result printed ({len(got['cases'])} cases)")
PY
recorded=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from cases').fetchone()[0])" "$work/full/cases.sqlite")
[ "$recorded" -lt 4000 ] || fail "disk full: the limit did not stop the recorder ($recorded cases)"
[ ! -e "$work/full/sweep.json.tmp" ] || fail "disk full: a partial output file was left behind"
"$railopt" resume "$work/full" --json --quiet > "$work/full-resumed.json" 2>/dev/null
echo "disk full: $recorded cases recorded before the limit; resumed:"
compare_resumed "$work/reference.json" "$work/full-resumed.json" "$work/full/cases.sqlite"

# 2. A damaged database: resume refuses; the folder is left as it was.
damaged() {  # damaged NAME: a copy of the reference folder
  rm -rf "$work/$1" && cp -r "$work/reference" "$work/$1" && echo "$work/$1"
}
dir=$(damaged truncated)
size=$(stat -c %s "$dir/cases.sqlite")
truncate -s $((size / 2)) "$dir/cases.sqlite"
before=$(sha256sum "$dir/cases.sqlite")
expect_refusal "truncated database" "cases.sqlite" "$railopt" resume "$dir" --quiet
[ "$before" = "$(sha256sum "$dir/cases.sqlite")" ] || fail "resume modified a truncated database"
dir=$(damaged garbled)
python3 - "$dir/cases.sqlite" <<'PY'
import sys
with open(sys.argv[1], "r+b") as f:  # every page after the first, overwritten
    f.seek(65536); n = len(f.read()); f.seek(65536); f.write(bytes((i * 131) % 251 for i in range(n)))
PY
expect_refusal "garbled database" "cases.sqlite" "$railopt" resume "$dir" --quiet
dir=$(damaged emptied)
: > "$dir/cases.sqlite"
expect_refusal "empty database" "cases.sqlite" "$railopt" resume "$dir" --quiet
[ ! -s "$dir/cases.sqlite" ] || fail "resume wrote into an empty database file"
dir=$(damaged missing)
rm "$dir/cases.sqlite"
expect_refusal "missing database" "cases.sqlite" "$railopt" resume "$dir" --quiet
[ ! -e "$dir/cases.sqlite" ] || fail "resume created a database where there was none"

# 3. Inputs changed between run and resume.
"$railopt" run "$work/sweep.toml" --out "$work/changed" --quiet --max-time 0.3 > /dev/null 2>&1 || true
cp "$work/sweep.toml" "$work/sweep.orig"
echo "# a comment" >> "$work/sweep.toml"
expect_refusal "changed study file" "study file changed" "$railopt" resume "$work/changed" --quiet
cp "$work/sweep.orig" "$work/sweep.toml"
echo "# edited" >> "$work/model.toml"
expect_refusal "changed model study file" "model study file changed" \
  "$railopt" resume "$work/changed" --quiet
cp "$source_dir/studies/airmass.toml" "$work/model.toml"
"$railopt" resume "$work/changed" --quiet > /dev/null 2>&1 || fail "resume of the restored inputs"
echo "ok: with the inputs restored, resume completes"
# A data file: the vehicle model on a measured track spectrum (track.file).
python3 - "$work/track.csv" <<'PY'
import sys
with open(sys.argv[1], "w") as f:
    f.write("wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,crosslevel_in2_per_rad_per_ft\n")
    for i in range(101):
        w = 1e-3 * 10 ** (3.0 * i / 100)
        f.write(f"{w:.6g},{2e-4 / (w * w + 1e-4):.6g},{1e-4 / (w * w + 1e-4):.6g}\n")
PY
cat > "$work/vehicle-sweep.toml" <<TOML
[study]
kind = "sweep"
model = "$source_dir/studies/vehicle.toml"
set = { "track.kind" = "measured", "track.file" = "track.csv" }
[[variables]]
key = "control.cv"
lower = 1000.0
upper = 20000.0
[sweep]
method = "lhs"
samples = 4
seed = 2
TOML
"$railopt" run "$work/vehicle-sweep.toml" --out "$work/vehicle" --quiet > /dev/null 2>&1 \
  || fail "the measured-track sweep did not run"
sed -i 's/^0.001,/0.001000001,/' "$work/track.csv"  # the first wavenumber, nudged
grep -q "^0.001000001," "$work/track.csv" || fail "track.csv was not changed"
expect_refusal "changed data file" "track.file file changed" "$railopt" resume "$work/vehicle" --quiet

# 4. Hanging evaluations. sim.duration spans 1-20 000 s: its upper level costs
# 20 000x the lower (2x10^7 steps, 2-6 s on this host); the 0.1 s limit sits
# 300x above the short evaluations and 20x below the long ones.
cat > "$work/hang.toml" <<TOML
[study]
kind = "sweep"
model = "model.toml"
set = { "sim.integrator" = "dysys-rk4", "sim.dt" = 0.001 }
evaluation_timeout_s = 0.1
[[variables]]
key = "sim.duration"
lower = 1.0
upper = 20000.0
levels = 2
[[variables]]
key = "actuator.kf"
lower = 0.0005
upper = 0.003
levels = 3
[sweep]
method = "grid"
TOML
"$railopt" run "$work/hang.toml" --out "$work/hang" --json --quiet > "$work/hang.json"
python3 - "$work/hang.json" <<'PY'
import json, sys
cases = json.load(open(sys.argv[1]))["cases"]
long = [c for c in cases if c["inputs"]["sim.duration"] > 500]
short = [c for c in cases if c["inputs"]["sim.duration"] < 500]
assert len(long) == 3 and len(short) == 3, cases
assert all(c["status"] == "timeout" and c["reason"] == "timeout" for c in long), long
assert all(c["status"] == "ok" for c in short), short
print("ok: 3 hanging evaluations recorded as failed 'timeout'; the 3 others evaluated")
PY
# --max-time inside long evaluations (no per-evaluation limit): 6 evaluations
# of 40 000-50 000 s take 3-15 s each; the study stops at its 0.5 s budget, the
# evaluations it interrupted not recorded (resume computes them).
sed -e '/evaluation_timeout_s/d' -e 's/^lower = 1.0$/lower = 40000.0/' \
    -e 's/^upper = 20000.0$/upper = 50000.0/' "$work/hang.toml" > "$work/budget.toml"
start=$(date +%s.%N)
set +e
"$railopt" run "$work/budget.toml" --out "$work/budget" --json --quiet --max-time 0.5 \
  > "$work/budget.json" 2>/dev/null
set -e
elapsed=$(python3 -c "print($(date +%s.%N) - $start)")
python3 - "$work/budget.json" "$elapsed" "$work/budget/cases.sqlite" <<'PY'
import json, sqlite3, sys
doc, elapsed = json.load(open(sys.argv[1])), float(sys.argv[2])
assert all(c["reason"] == "study stopped" for c in doc["cases"]), doc["cases"]
assert elapsed < 2.0, f"--max-time 0.5 took {elapsed:.1f} s"
recorded = sqlite3.connect(sys.argv[3]).execute("select count(*) from cases").fetchone()[0]
assert recorded == 0, f"{recorded} interrupted evaluations were recorded"
print(f"ok: --max-time 0.5 stopped the study inside its evaluations after {elapsed:.2f} s, "
      "recording none of them")
PY
"$railopt" resume "$work/budget" --json --quiet > "$work/budget-resumed.json" 2>/dev/null
python3 -c "
import json, sys; d = json.load(open(sys.argv[1]))
assert all(c['status'] == 'ok' for c in d['cases']) and len(d['cases']) == 6, d['cases']
print('ok: resume computed the 6 interrupted evaluations')" "$work/budget-resumed.json"
