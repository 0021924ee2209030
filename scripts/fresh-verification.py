#!/usr/bin/env python3
"""An independent check of the joint study's verified fronts: writes
results/fresh-verification.md.

Every design on the verified front of results/full-car-pneumatic/KIND/
pareto-full-car-pneumatic.json (written by scripts/full-car-pneumatic.py at
bumpstop.clearance = 2.0 in) is run again on the time-domain car with new
seeds (from 9001, none of the study's) and 20 minutes of track, with the ideal
actuator on the same seeds, and judged by the study's own rules
(docs/optimization.md, "[verify]"): the run completes (no end of travel, no
emptied chamber); bump-stop contacts at most 0.1 a minute; the paired ride
estimate (time pneumatic / time ideal x the ideal actuator's linearized ride)
at most 5 % worse than the linearized claim. python3 scripts/fresh-verification.py
[--minutes M] (default 20).
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "railopt")
RIDE = "iso2631_wd_rms_front_m_s2"
SEED = 9001
KEPT_S = 55.0  # vehicle-time.toml: 60 s runs, 5 s warm-up


def study_sets():
    with open(os.path.join(ROOT, "studies", "pareto-full-car-pneumatic.toml"), "rb") as f:
        study = tomllib.load(f)["study"]
    sets = ["%s=%s" % (k, v if not isinstance(v, bool) else str(v).lower())
            for k, v in study["set"].items()]
    return sets + ["bumpstop.clearance=2.0"]


def run_time(sets):
    args = [EXE, "run", os.path.join(ROOT, "studies", "vehicle-time.toml"), "--json",
            "--threads", "1"]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.run(args, capture_output=True, text=True, check=False)
    if proc.returncode not in (0, 1):
        sys.exit("railopt failed: %s\n%s" % (" ".join(args), proc.stderr))
    return json.loads(proc.stdout)["cases"][0]


def check(kind, entry, base, realizations):
    sets = base + ["actuator.kind=%s" % kind, "track.seed=%d" % SEED,
                   "track.realizations=%d" % realizations]
    sets += ["%s=%r" % (k, v) for k, v in entry["inputs"].items()]
    pn = run_time(sets)
    if pn.get("status", "ok") != "ok":
        return {"passed": False, "reason": pn.get("reason", pn.get("status"))}
    ideal = run_time(sets + ["actuator.dynamics=ideal"])
    claim = entry["search_metrics"][RIDE]
    ideal_claim = entry["paired"]["search_metrics"][RIDE]
    ride = pn["metrics"][RIDE] / ideal["metrics"][RIDE] * ideal_claim
    rate = pn["metrics"]["bumpstop_contacts"] / (KEPT_S / 60.0)
    out = {"ride": ride, "claim": claim, "rate": rate, "passed": True, "reason": ""}
    if rate > 0.1:
        out.update(passed=False, reason="contacts %.3f per min" % rate)
    elif ride > 1.05 * claim:
        out.update(passed=False, reason="ride %+.1f %% over the claim" % (100 * (ride / claim - 1)))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--minutes", type=float, default=20.0)
    minutes = parser.parse_args().minutes
    realizations = max(2, math.ceil(60.0 * minutes / KEPT_S))
    base = study_sets()
    lines = ["# An independent check of the verified fronts", "",
             "Written by `python3 scripts/fresh-verification.py` (method in its docstring). "
             "Every design on each verified front of results/full-car-pneumatic.md (2.0 in "
             "clearance) run again on the time-domain car: %d realizations of 60 s (%.1f min of "
             "track kept) from seed %d, none of the study's; the ideal actuator on the same "
             "seeds." % (realizations, realizations * KEPT_S / 60.0, SEED), "",
             "| actuator | front designs | pass | fail | worst ride over claim | most contacts "
             "per min | wall s |", "|---|---:|---:|---:|---:|---:|---:|"]
    failures = []
    for kind in ["airspring", "cylinder"]:
        path = os.path.join(ROOT, "results", "full-car-pneumatic", kind,
                            "pareto-full-car-pneumatic.json")
        entries = [e for e in json.load(open(path))["verification"]["verified"]
                   if e.get("on_verified_front")]
        start = time.time()
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            results = list(pool.map(lambda e: check(kind, e, base, realizations), entries))
        wall = time.time() - start
        passed = [r for r in results if r["passed"]]
        rides = [r["ride"] / r["claim"] - 1 for r in results if "ride" in r]
        rates = [r["rate"] for r in results if "rate" in r]
        lines.append("| %s | %d | %d | %d | %s | %s | %.0f |" % (
            kind, len(results), len(passed), len(results) - len(passed),
            "%+.1f %%" % (100 * max(rides)) if rides else "-",
            "%.3f" % max(rates) if rates else "-", wall))
        failures += ["%s %s: %s" % (kind, e.get("role", ""), r["reason"])
                     for e, r in zip(entries, results) if not r["passed"]]
    lines += [""] + (["Failures:", ""] + ["- " + f for f in failures] if failures else
                     ["Every design passed."]) + [""]
    out = os.path.join(ROOT, "results", "fresh-verification.md")
    open(out, "w").write("\n".join(lines))
    print("wrote", out)


if __name__ == "__main__":
    main()
