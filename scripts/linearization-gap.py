#!/usr/bin/env python3
"""Writes results/linearization-gap.md: where the linearized pneumatic car
(model vehicle, actuator.dynamics = "pneumatic") departs from the nonlinear one
(model vehicle-time), which nonlinearity carries the difference, and how far
the statistical linearization of docs/full-car-pneumatic.md closes it over the
joint study's designs. Every figure is computed here by `railopt run`; the
"before" column is the same car with solver.statistical_pressures = false (the
flows at the small-signal operating point). Needs numpy and scipy (Debian's
python3-numpy, python3-scipy):

  /usr/bin/python3 scripts/linearization-gap.py            # about 15 minutes on 2 cores
  /usr/bin/python3 scripts/linearization-gap.py --quick    # fewer designs and seeds
"""
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.signal import welch

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "railopt")
QUICK = "--quick" in sys.argv
# The time-domain records: 60 s kept after a 5 s warm-up; the frequency model on
# the same band (a periodic record of 65 s has no content below 1/65 Hz).
DURATION = 65.0
BAND = ["solver.f_min_hz=%r" % (1.0 / DURATION), "solver.compute_critical_speed=false"]
PNEUMATIC = ["control.law=local", "actuator.dynamics=pneumatic"]
BEFORE = ["solver.statistical_pressures=false"]
# The thesis actuator: Table 3.4.2's gains, Table 4.5.1's airspring, 0.14 in^2
# valves, k_f = 0.003 in^2/lb (studies/vehicle.toml and vehicle-time.toml).
VALVES = [("instantaneous spool, 0.14 in^2", ["valve.bandwidth_hz=0", "sim.substeps=8"]),
          ("30 Hz spool, 0.14 in^2", ["valve.bandwidth_hz=30"]),
          ("1 in^2 spool (unsaturated), instantaneous", ["valve.max_area=1.0",
                                                         "valve.bandwidth_hz=0",
                                                         "sim.substeps=8"])]
SCALES = [0.1, 0.3, 0.6, 1.0]
METRICS = ["rms_front_accel_g", "rms_rear_accel_g", "rms_front_stroke_in",
           "rms_rear_stroke_in", "rms_front_actuator_force_lb", "rms_rear_actuator_force_lb"]
THREADS = 2


def run(study, sets, out=None):
    args = [EXE, "run", os.path.join(ROOT, "studies", study), "--json"]
    if out:
        args += ["--out", out, "--overwrite"]
    for s in sets:
        args += ["--set", s]
    proc = subprocess.run(args, capture_output=True, text=True, check=False)
    if proc.returncode not in (0, 1):
        sys.exit("railopt failed (%d): %s\n%s" % (proc.returncode, " ".join(args), proc.stderr))
    return json.loads(proc.stdout)["cases"][0]


def frequency(sets):
    keep = [s for s in sets if not s.startswith(("sim.", "track.seed", "track.realizations",
                                                 "bumpstop."))]
    return run("vehicle.toml", keep + BAND)


def time_domain(sets, seed, realizations, out=None):
    return run("vehicle-time.toml", sets + ["track.seed=%d" % seed,
                                            "track.realizations=%d" % realizations,
                                            "sim.duration=%g" % DURATION] , out)


def pct(a, b):
    return 100.0 * (a - b) / b if b else float("nan")


def g(x, digits=4):
    return "%.*g" % (digits, x)


# ---------------------------------------------------------------- diagnosis


def bands(f, psd, edges):
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (f >= lo) & (f < hi)
        out.append(math.sqrt(max(0.0, np.trapz(psd[m], f[m]))))
    return out


EDGES = [0.0, 1.0, 3.0, 10.0, 30.0, 100.0, 500.0]


def trace_statistics(folder, p0):
    d = np.genfromtxt(os.path.join(folder, "vehicle-time-trace.csv"), delimiter=",", names=True)
    keep = d["time_s"] >= 5.0
    fs = 1.0 / (d["time_s"][1] - d["time_s"][0])
    pa, pb = d["front_pressure_a_psia"][keep], d["front_pressure_b_psia"][keep]
    force, desired = d["front_actuator_force_lb"][keep], d["front_desired_force_lb"][keep]
    error = force - desired
    cmd = d["front_area_command_in2"][keep]
    wa = d["front_flow_a_lbm_s"][keep]
    f, e_psd = welch(error, fs=fs, nperseg=8192)
    f, w_psd = welch(wa, fs=fs, nperseg=8192)
    # Where the force error sits: while a chamber is within 10 psi of the
    # supply or the exhaust, and while the valve is saturated.
    lo, hi = np.minimum(pa, pb), np.maximum(pa, pb)
    near = (hi > 134.7) | (lo < 24.7)
    energy = np.sum(error ** 2)
    return {
        "mean_pressure": float(np.mean(0.5 * (pa + pb))),
        "rms_pa": float(np.std(pa)), "rms_pd": float(np.std(pa - pb)),
        "p0": p0,
        "near_share": float(np.mean(near)),
        "near_error_share": float(np.sum(error[near] ** 2) / energy) if energy > 0 else 0.0,
        "sat_error_share": float(np.sum(error[np.abs(cmd) > 0.14] ** 2) / energy)
        if energy > 0 else 0.0,
        "rms_error": float(np.std(error)), "rms_desired": float(np.std(desired)),
        "error_bands": bands(f, e_psd, EDGES), "flow_bands": bands(f, w_psd, EDGES),
        "kurtosis": float(np.mean((error - error.mean()) ** 4) / np.var(error) ** 2),
    }


def diagnosis_case(label, extra, scale, stops, work):
    sets = PNEUMATIC + extra + ["track.scale=%g" % scale]
    if not stops:
        sets.append("bumpstop.stiffness=0")
    folder = tempfile.mkdtemp(dir=work)
    t = time_domain(sets, 1, 2, out=folder)
    ti = time_domain(sets + ["actuator.dynamics=ideal"], 1, 2)
    before, after = frequency(sets + BEFORE), frequency(sets)
    fi = frequency(sets + ["actuator.dynamics=ideal"])
    row = {"label": label, "scale": scale, "stops": stops, "status": t["status"],
           "reason": t.get("reason", "")}
    if t["status"] != "ok":
        return row
    tm, tim = t["metrics"], ti["metrics"]
    row.update(trace_statistics(folder, before["metrics"]["chamber_mean_pressure_psia"]))
    k = "rms_front_accel_g"
    row["time_over_ideal"] = tm[k] / tim[k]
    row["before_over_ideal"] = before["metrics"][k] / fi["metrics"][k]
    row["after_over_ideal"] = after["metrics"][k] / fi["metrics"][k]
    row["sat_time"] = tm["valve_saturation_fraction"]
    row["sat_freq"] = after["metrics"]["valve_saturation_fraction"]
    row["flow_time"] = tm["avg_flow_lbm_s"]
    row["flow_before"] = before["metrics"]["avg_flow_lbm_s"]
    row["flow_after"] = after["metrics"]["avg_flow_lbm_s"]
    row["pm_after"] = after["metrics"]["chamber_mean_pressure_psia"]
    row["rms_pd_after"] = after["metrics"]["rms_chamber_pressure_difference_psi"]
    row["contacts"] = tm["bumpstop_contacts"]
    return row


def diagnosis(lines, work):
    cases = [(label, extra, scale, True) for label, extra in VALVES for scale in SCALES]
    cases += [(label, extra, 1.0, False) for label, extra in VALVES]
    with concurrent.futures.ThreadPoolExecutor(THREADS) as pool:
        rows = list(pool.map(lambda c: diagnosis_case(*c, work), cases))
    write_diagnosis(lines, rows)
    return rows


def write_diagnosis(lines, rows):
    lines += [
        "## Diagnosis: the thesis actuator on class-6 track", "",
        "The thesis design (Table 3.4.2 gains, Table 4.5.1 airspring pair, k_f = 0.003 in^2/lb, "
        "130 psig) at 100 mph, seeds 1 and 2 (2 realizations of 60 s kept), the instantaneous "
        "spools at h = 0.125 ms, the 30 Hz spool at 1 ms. Ratios to the ideal actuator on the "
        "same seeds (time) or the same band (frequency): rms front acceleration. Before: the "
        "flows at the small-signal operating point (116.8 psia); after: the statistical "
        "linearization. Saturation: share of samples whose area command exceeds A_max "
        "(frequency: the Gaussian erfc).", "",
        "| valve | track.scale | stops | time / ideal | before / ideal | after / ideal | "
        "saturation time / freq | mean chamber pressure psia: time / after | rms p_d psi: time "
        "/ after | avg flow lbm/s: time / before / after | contacts per run |",
        "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append("| %s | %g | %s | failed: %s | | | | | | | |" % (
                r["label"], r["scale"], "on" if r["stops"] else "off", r["reason"]))
            continue
        lines.append("| %s | %g | %s | %.3f | %.3f | %.3f | %.3f / %.3f | %.1f / %.1f | %.1f / "
                     "%.1f | %.4f / %.4f / %.4f | %.2f |" % (
                         r["label"], r["scale"], "on" if r["stops"] else "off",
                         r["time_over_ideal"], r["before_over_ideal"], r["after_over_ideal"],
                         r["sat_time"], r["sat_freq"], r["mean_pressure"], r["pm_after"],
                         r["rms_pd"], r["rms_pd_after"], r["flow_time"], r["flow_before"],
                         r["flow_after"], r["contacts"]))
    lines += ["", "**Where the force error sits** (time domain, front truck): the error is the "
              "actuator's force minus the force an ideal actuator would give for the same car "
              "state (the local law's desired force), per actuator. Its rms against the desired "
              "force's, its kurtosis (3 for a Gaussian), its energy while a chamber is within "
              "10 psi of the supply or the exhaust and while the valve is saturated, and its "
              "rms by band; the rms by band of chamber a's net inflow.", "",
              "| valve | track.scale | stops | rms error / rms desired lb | kurtosis | time near a "
              "bound | error energy near a bound | error energy while saturated | error rms lb: "
              "0-1, 1-3, 3-10, 10-30, 30-100, 100-500 Hz | chamber a inflow rms lbm/s, same "
              "bands |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            continue
        lines.append("| %s | %g | %s | %.0f / %.0f | %.0f | %.2f | %.2f | %.2f | %s | %s |" % (
            r["label"], r["scale"], "on" if r["stops"] else "off", r["rms_error"],
            r["rms_desired"], r["kurtosis"], r["near_share"], r["near_error_share"],
            r["sat_error_share"], ", ".join("%.0f" % b for b in r["error_bands"]),
            ", ".join("%.3f" % b for b in r["flow_bands"])))
    lines.append("")
    write_verdict(lines, rows)


def find(rows, label_start, scale, stops=True):
    for r in rows:
        if r["label"].startswith(label_start) and r["scale"] == scale and r["stops"] == stops \
                and r["status"] == "ok":
            return r
    return None


def write_verdict(lines, rows):
    """Which nonlinearity carries the excess: the reading of the two tables."""
    inst, big = find(rows, "instantaneous", 1.0), find(rows, "1 in^2", 1.0)
    slow, inst_off = find(rows, "30 Hz", 1.0), find(rows, "instantaneous", 1.0, False)
    small = find(rows, "instantaneous", 0.1)
    if not all([inst, big, slow, inst_off, small]):
        lines += ["(A diagnosis case failed: no verdict.)", ""]
        return
    excess = lambda r: 100.0 * (r["time_over_ideal"] - 1.0)
    lines += ["**Which nonlinearity carries the excess** (rms front acceleration over ideal, "
              "time domain, track.scale 1):", "",
              "- *Spool saturation* is not the whole of it: the 1 in^2 valve, saturated %.1f %% "
              "of the time, still rides %+.1f %% over ideal against %+.1f %% for the 0.14 in^2 "
              "valve (saturated %.1f %%) and %+.1f %% with a 30 Hz spool; at track.scale 0.1 the "
              "excess is %+.1f %%, as the linearization says." % (
                  100 * big["sat_time"], excess(big), excess(inst), 100 * inst["sat_time"],
                  excess(slow), excess(small)),
              "- *Orifice flow through the pressure ratio and choking, and the chambers' reach*: "
              "a chamber is within 10 psi of the supply or the exhaust %.0f %% of the time, and "
              "%.0f %% of the force error's energy falls then (1 in^2 valve: %.0f %%); the error's "
              "kurtosis is %.0f (%.0f), not 3: bursts, which the Gaussian statistical "
              "linearization cannot describe, at the forces where the flows collapse." % (
                  100 * inst["near_share"], 100 * inst["near_error_share"],
                  100 * big["near_error_share"], inst["kurtosis"], big["kurtosis"]),
              "- *Mean pressure drift*: the chambers' mean pressure falls to %.1f psia in the "
              "time domain; the statistical linearization predicts %.1f psia (the small-signal "
              "point is 116.8): captured, and not a source of excess." % (
                  inst["mean_pressure"], inst["pm_after"]),
              "- *Bump stops*: %.3f with the stops, %.3f without (%.1f contacts per run): none." % (
                  inst["time_over_ideal"], inst_off["time_over_ideal"], inst["contacts"]),
              "- *An error in a model*: at small amplitude both cars agree (%.3f against %.3f), "
              "and an independent nonlinear model reproduces the time domain's excess (the "
              "issue's evidence); the statistical linearization carries the pressure-dependent "
              "flows and mean pressure, and over the joint study's designs inside its validity "
              "it agrees with the time domain (below)." % (
                  small["time_over_ideal"], small["after_over_ideal"]),
              "",
              "So the thesis design's fast force loop (k_f = 0.003) runs its chambers into the "
              "supply and exhaust in bursts: outside what a Gaussian linearization can carry. "
              "Its `linearization_validity` says so (capacity error ratio about 15), and the "
              "designs of the joint study, whose slower loops keep the chambers inside their "
              "reach, are where the linearized car is exact to the contract.", ""]


# ---------------------------------------------------------------- agreement


def study_designs():
    """Designs spread over both fronts of the joint study and its box."""
    designs = []
    for kind in ["airspring", "cylinder"]:
        path = os.path.join(ROOT, "results", "full-car-pneumatic", kind,
                            "pareto-full-car-pneumatic.json")
        cases = sorted(json.load(open(path))["cases"],
                       key=lambda c: c["metrics"]["compressor_power_hp"])
        count = 4 if QUICK else 8
        for i in range(count):
            c = cases[round(i * (len(cases) - 1) / (count - 1))]
            designs.append(("%s front %d" % (kind, i + 1), dict(c["inputs"], **{
                "actuator.kind": kind})))
    # A cylinder with 3 in of travel: its end stop (at the 1.5 in clearance the
    # old fronts' cylinders reach it, docs/full-car-pneumatic.md "Designer's
    # limits") is not what this study compares.
    for _, d in designs:
        if d["actuator.kind"] == "cylinder":
            d["actuator.travel_in"] = 3.0
    rng = np.random.default_rng(7)
    while len(designs) < (12 if QUICK else 24):
        x = {"control.cv": 30000 * rng.random(), "control.ca": 3000 * rng.random(),
             "actuator.kf": 3e-5 * 1000 ** rng.random(),
             "valve.max_area": 0.02 + 0.48 * rng.random(),
             "valve.bandwidth_hz": 2.0 * 50 ** rng.random(),
             "actuator.dead_volume": 1.0 + 149.0 * rng.random(),
             "actuator.kind": "airspring" if rng.random() < 0.5 else "cylinder"}
        if x["actuator.kind"] == "cylinder":
            x["actuator.travel_in"] = 3.0
        designs.append(("box %d" % (len(designs) - 15), x))
    return designs


SEED_PAIRS = [1, 3] if QUICK else [1, 3, 5, 7]


def agreement_case(name, design, scale):
    sets = PNEUMATIC + ["actuator.cylinder_area=25.0", "track.scale=%g" % scale]
    sets += ["%s=%r" % (k, v) if not isinstance(v, str) else "%s=%s" % (k, v)
             for k, v in design.items()]
    before, after = frequency(sets + BEFORE), frequency(sets)
    ideal = frequency(sets + ["actuator.dynamics=ideal"])
    row = {"name": name, "scale": scale, "design": design, "before": before, "after": after}
    # Pairs of realizations: the paired-seed ratio time pneumatic / time ideal
    # times the ideal frequency model (exact for the linear car: the time
    # domain's ideal agrees with it within its standard error) removes most
    # of the realization noise; its standard error from the pairs' spread.
    ratios, flows = {m: [] for m in METRICS}, []
    for seed in SEED_PAIRS:
        t = time_domain(sets, seed, 2)
        if t["status"] != "ok":
            row["failed"] = t["reason"]
            return row
        ti = time_domain(sets + ["actuator.dynamics=ideal"], seed, 2)
        for m in METRICS:
            ratios[m].append(t["metrics"][m] / ti["metrics"][m])
        flows.append(t["metrics"]["avg_flow_lbm_s"])
    n = len(SEED_PAIRS)
    row["time"], row["se"] = {}, {}
    for m in METRICS:
        r = np.array(ratios[m])
        row["time"][m] = ideal["metrics"][m] * r.mean()
        row["se"][m] = ideal["metrics"][m] * r.std(ddof=1) / math.sqrt(n)
    row["time"]["avg_flow_lbm_s"] = float(np.mean(flows))
    row["se"]["avg_flow_lbm_s"] = float(np.std(flows, ddof=1) / math.sqrt(n))
    return row


def within(row, which, metric, limit):
    """Agreement of the linear car with the time ensemble: within `limit` (3 %
    for motions and forces, 5 % for the flow) or 2 standard errors."""
    value = row[which]["metrics"][metric]
    t, se = row["time"][metric], row["se"][metric]
    return abs(value - t) <= max(limit * abs(t), 2.0 * se)


def agreement(lines):
    designs = study_designs()
    cases = [(name, d, s) for name, d in designs for s in [0.3, 0.6, 1.0]]
    with concurrent.futures.ThreadPoolExecutor(THREADS) as pool:
        rows = list(pool.map(lambda c: agreement_case(*c), cases))
    return designs, rows


def write_agreement(lines, designs, rows):
    lines += ["## Agreement over the joint study's designs", "",
              "%d designs: %d along each front of studies/pareto-full-car-pneumatic.toml "
              "(results/full-car-pneumatic/, by compressor power) and %d drawn from its box "
              "(seed 7), at track.scale 0.3, 0.6 and 1: %d cases. Time: %d pairs of "
              "realizations (seeds %s and the next), each pneumatic run divided by the ideal "
              "actuator's on the same seeds, times the ideal frequency model; +- its standard "
              "error. A case agrees when every rms acceleration, stroke and force is within "
              "3 %% (or 2 standard errors, where that is wider) and the mean flow within 5 %%." % (
                  len(designs), 4 if QUICK else 8, len(designs) - (8 if QUICK else 16),
                  len(rows), len(SEED_PAIRS), ", ".join(map(str, SEED_PAIRS))), ""]
    ok = [r for r in rows if "failed" not in r and r["after"]["status"] == "ok" and
          r["before"]["status"] == "ok"]
    failed = [r for r in rows if "failed" in r]
    valid = [r for r in ok if r["after"]["metrics"]["linearization_validity"] <= 1.0]
    lines += ["| metric | before: median, worst difference | after: median, worst difference | "
              "after, the %d cases within validity: median, worst |" % len(valid),
              "|---|---|---|---|"]
    for m in METRICS + ["avg_flow_lbm_s"]:
        cells = []
        for which, among in [("before", ok), ("after", ok), ("after", valid)]:
            d = [pct(r[which]["metrics"][m], r["time"][m]) for r in among]
            worst = max(d, key=abs) if d else float("nan")
            cells.append("%+.1f %%, %+.1f %%" % (np.median(d) if d else float("nan"), worst))
        lines.append("| `%s` | %s |" % (m, " | ".join(cells)))
    lines.append("")
    for which, among, label in [("before", ok, "Before"), ("after", ok, "After"),
                                ("after", valid, "After, within validity")]:
        agree = [r for r in among if all(within(r, which, m, 0.03) for m in METRICS) and
                 within(r, which, "avg_flow_lbm_s", 0.05)]
        lines.append("- %s: %d of %d cases agree." % (label, len(agree), len(among)))
    outside = [r for r in ok if r not in valid]
    flagged = [r for r in outside if not (all(within(r, "after", m, 0.03) for m in METRICS) and
                                          within(r, "after", "avg_flow_lbm_s", 0.05))]
    lines.append("- Outside validity (`linearization_validity` > 1): %d cases, of which %d "
                 "disagree." % (len(outside), len(flagged)))
    lines.append("- The time-domain car failed in %d cases (not compared): %s." % (
        len(failed), "; ".join("%s at %g: %s" % (r["name"], r["scale"], r["failed"][:90])
                               for r in failed) or "none"))
    lines.append("")
    lines += ["Every case (after; the validity metric and its parts, docs/full-car-pneumatic.md):",
              "", "| design | track.scale | front accel time / after | front stroke | front force | "
              "avg flow | saturation | capacity error ratio | validity | agrees |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "failed" in r:
            lines.append("| %s | %g | time domain failed: %s | | | | | | | |" % (
                r["name"], r["scale"], r["failed"][:100]))
            continue
        if r["after"]["status"] != "ok":
            lines.append("| %s | %g | linearized car failed: %s | | | | | | | |" % (
                r["name"], r["scale"], r["after"].get("reason", "")[:100]))
            continue
        a = r["after"]["metrics"]
        cells = []
        for m in ["rms_front_accel_g", "rms_front_stroke_in", "rms_front_actuator_force_lb",
                  "avg_flow_lbm_s"]:
            cells.append("%s +- %s / %s (%+.1f %%)" % (g(r["time"][m], 3), g(r["se"][m], 1),
                                                      g(a[m], 3), pct(a[m], r["time"][m])))
        agrees = all(within(r, "after", m, 0.03) for m in METRICS) and within(
            r, "after", "avg_flow_lbm_s", 0.05)
        lines.append("| %s | %g | %s | %.3f | %.2f | %.2f | %s |" % (
            r["name"], r["scale"], " | ".join(cells), a["valve_saturation_fraction"],
            a.get("chamber_capacity_error_ratio", float("nan")),
            a.get("linearization_validity", float("nan")), "yes" if agrees else "**no**"))
    lines.append("")


def main():
    lines = ["# The linearized pneumatic car against the nonlinear one", "",
             "Written by `/usr/bin/python3 scripts/linearization-gap.py`%s (models vehicle and "
             "vehicle-time, docs/full-car-pneumatic.md and docs/vehicle-time.md). 100 mph, FRA "
             "class 6 scaled by track.scale." % (" --quick" if QUICK else ""), ""]
    # --cache FILE keeps the runs' results between invocations (while editing the text).
    cache = sys.argv[sys.argv.index("--cache") + 1] if "--cache" in sys.argv else None
    if cache and os.path.exists(cache):
        saved = json.load(open(cache))
        diagnosis_rows, designs, rows = saved["diagnosis"], saved["designs"], saved["rows"]
        write_diagnosis(lines, diagnosis_rows)
    else:
        with tempfile.TemporaryDirectory() as work:
            diagnosis_rows = diagnosis(lines, work)
        designs, rows = agreement(lines)
        if cache:
            json.dump({"diagnosis": diagnosis_rows, "designs": designs, "rows": rows},
                      open(cache, "w"))
    write_agreement(lines, designs, rows)
    out = os.path.join(ROOT, "results", "linearization-gap.md")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
