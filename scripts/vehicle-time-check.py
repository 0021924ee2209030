#!/usr/bin/env python3
"""Writes results/vehicle-time.md: the time-domain car (model vehicle-time)
against the frequency-domain car (model vehicle) on the same inputs, where
the two depart (valve saturation, bump stops), convergence in the time step,
the integrator's evidence and the failure states. Every figure is computed
here by `railopt run`; nothing is copied from a previous run.

  python3 scripts/vehicle-time-check.py
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "railopt")
TIME = "studies/vehicle-time.toml"
# The frequency model on the record's band: a periodic realization of 65 s has
# no content below 1/65 Hz.
BAND = ["solver.f_min_hz=%r" % (1.0 / 65.0), "sim.duration=65", "sim.warmup=5",
        "solver.compute_critical_speed=false"]


def run(*sets, study=TIME):
    args = [EXE, "run", os.path.join(ROOT, study), "--json"]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True, check=False)
    if out.returncode not in (0, 1):
        sys.exit("railopt failed (%d): %s\n%s" % (out.returncode, " ".join(args), out.stderr))
    return json.loads(out.stdout)["cases"][0]


def frequency(*sets):
    """The same keys on the frequency-domain car (studies/vehicle.toml)."""
    keep = [s for s in sets if not s.startswith(("sim.", "track.seed", "track.realizations",
                                                 "bumpstop.", "failure"))]
    return run(*keep, study="studies/vehicle.toml")


def pct(a, b):
    return "%+.1f %%" % (100.0 * (a - b) / b) if b else "-"


def g(x, digits=4):
    return "%.*g" % (digits, x)


LINEAR_METRICS = ["rms_front_accel_g", "rms_rear_accel_g", "rms_cg_accel_g", "rms_front_stroke_in",
                  "rms_rear_stroke_in", "rms_front_actuator_force_lb",
                  "iso2631_wd_rms_front_m_s2"]


def linear_agreement(lines):
    lines += ["## Linear actuators: the ensemble against the frequency model", "",
              "100 mph, class 6, 8 realizations of 60 s (after a 5 s warm-up) at a 1 ms step; "
              "the frequency model on the record's band (1/65 Hz to 200 Hz). Time: ensemble rms "
              "+- its standard error; the tests (tests/vehicle/vehicle_time_test.cc) require "
              "|time - frequency| within 1.96 standard errors and within 3 %.", "",
              "| case | metric | time | +- s.e. | frequency | time - frequency |",
              "|---|---|---|---|---|---|"]
    for law, dyn in [("passive", "ideal"), ("local", "ideal"), ("local", "lag1")]:
        sets = ["control.law=" + law, "actuator.dynamics=" + dyn, "track.realizations=8",
                "track.seed=11"] + BAND
        t, f = run(*sets)["metrics"], frequency(*sets)["metrics"]
        for m in LINEAR_METRICS:
            if law == "passive" and "force" in m:
                continue
            lines.append("| %s %s | `%s` | %s | %s | %s | %s |" % (
                law, dyn, m, g(t[m]), g(t[m + ".std_error"], 2), g(f[m]), pct(t[m], f[m])))
    lines.append("")


PNEUMATIC = ["control.law=local", "actuator.dynamics=pneumatic", "solver.compute_critical_speed=false"]


def saturation_and_stops(lines):
    lines += ["## The pneumatic car: where the nonlinear car departs from its linearization", "",
              "The thesis design (Table 3.4.2 gains, Table 4.5.1 airspring pair, 0.14 in^2 spool "
              "valves, k_f = 0.003 in^2/lb, 130 psig) with a 30 Hz spool, against the "
              "frequency-domain car with the valve saturation and the chamber pressures "
              "statistically linearized (docs/full-car-pneumatic.md), as the track roughness "
              "grows (track.scale multiplies both PSDs). 4 realizations of 55 s kept. "
              "Saturation: share of samples whose area command exceeds A_max (frequency: the "
              "Gaussian erfc of the predicted command). Validity: the linearized car's "
              "`linearization_validity` (at most 1 where it holds).", "",
              "Where the excess comes from: not the spool saturation alone (with an "
              "instantaneous spool the saturation-only linearization predicted almost none, "
              "yet the excess was there) but the orifice flows' dependence on the chamber "
              "pressures, which makes the force-rate capacity fall with force level and bunches "
              "the saturation into bursts at large forces; bump stops add under 0.1 % to the "
              "mean square. The diagnosis, with the evidence, is results/linearization-gap.md. "
              "The thesis design's fast force loop puts it outside the linearization's validity "
              "(validity well above 1), so its rows here measure how far outside, not an error "
              "of the method.", "",
              "| track.scale | rms front accel g (time / freq) | rms front stroke in | "
              "rms force lb | avg flow lbm/s | saturation | bump-stop contacts per run | "
              "peak stroke in | validity |", "|---|---|---|---|---|---|---|---|---|"]
    for scale in [0.1, 0.3, 1.0, 2.0, 4.0]:
        sets = PNEUMATIC + ["track.scale=%g" % scale, "valve.bandwidth_hz=30"]
        t, f = run(*sets), frequency(*sets)
        if t["status"] != "ok":
            lines.append("| %g | failed: %s | | | | | | | |" % (scale, t["reason"]))
            continue
        tm, fm = t["metrics"], f["metrics"]
        cells = []
        for m in ["rms_front_accel_g", "rms_front_stroke_in", "rms_front_actuator_force_lb",
                  "avg_flow_lbm_s", "valve_saturation_fraction"]:
            cells.append("%s / %s (%s)" % (g(tm[m], 3), g(fm[m], 3), pct(tm[m], fm[m])))
        lines.append("| %g | %s | %s | %s | %s |" % (scale, " | ".join(cells),
                                                     g(tm["bumpstop_contacts"], 3),
                                                     g(max(tm["peak_front_stroke_in"],
                                                           tm["peak_rear_stroke_in"]), 3),
                                                     g(fm["linearization_validity"], 3)))
    lines.append("")


CONVERGENCE_METRICS = ["rms_front_accel_g", "rms_front_stroke_in", "rms_front_actuator_force_lb",
                       "avg_flow_lbm_s", "rms_front_valve_area_in2"]


def convergence(lines):
    lines += ["## Convergence in the time step", "",
              "The same two realizations (seeds 1, 2; 20 s kept) with the integrator's step h "
              "refined (sim.dt = 2 ms, or 1 ms with sim.substeps 1, 2, 4, 8); the track "
              "realization is the same at every h (it is sampled at h/2). Each figure's "
              "relative difference to the finest step.", ""]
    for label, extra in [("30 Hz spool", ["valve.bandwidth_hz=30"]),
                         ("instantaneous spool", ["valve.bandwidth_hz=0"]),
                         ("ideal actuator", ["actuator.dynamics=ideal"])]:
        base = PNEUMATIC + ["track.realizations=2", "sim.duration=25"] + extra
        steps = [("2 ms", ["sim.dt=0.002"]), ("1 ms", []), ("0.5 ms", ["sim.substeps=2"]),
                 ("0.25 ms", ["sim.substeps=4"]), ("0.125 ms", ["sim.substeps=8"])]
        results = [(h, run(*(base + s))) for h, s in steps]
        finest = results[-1][1]["metrics"]
        lines += ["**%s**" % label, "", "| h | " + " | ".join("`%s`" % m for m in
                                                              CONVERGENCE_METRICS) + " |",
                  "|---|" + "---|" * len(CONVERGENCE_METRICS)]
        for h, r in results:
            if r["status"] != "ok":
                lines.append("| %s | failed: %s |" % (h, r["reason"]))
                continue
            m = r["metrics"]
            lines.append("| %s | %s |" % (h, " | ".join(
                "%s (%s)" % (g(m[k]), pct(m[k], finest[k])) if finest[k] else g(m[k])
                for k in CONVERGENCE_METRICS)))
        lines.append("")


def integrator_evidence(lines):
    lines += ["## Why the exponential integrator", "",
              "The fastest eigenvalue of the car's linear part (the wheelset creep modes, "
              "|lambda| ~ 1/v) against speed, and the passive car integrated by the classic "
              "RK4 and by the exponential RK4 (sim.integrator) at two steps; 2 realizations, "
              "20 s kept.", "",
              "| speed mph | max abs eigenvalue 1/s | step ms | abs(lambda) h | classic RK4 rms "
              "front accel g | exponential RK4 | ", "|---|---|---|---|---|---|"]
    for mph in [20, 50, 100, 150]:
        for dt in [0.001, 0.002]:
            sets = ["control.law=passive", "actuator.dynamics=ideal", "operation.speed_mph=%d" % mph,
                    "sim.dt=%g" % dt, "track.realizations=2", "sim.duration=25"]
            e = run(*(sets + ["sim.integrator=exponential-rk4"]))
            c = run(*(sets + ["sim.integrator=rk4"]))
            radius = e["metrics"]["linear_part_spectral_radius_1_s"]
            classic = g(c["metrics"]["rms_front_accel_g"]) if c["status"] == "ok" else \
                "failed (%s)" % c["reason"].split(":")[0]
            lines.append("| %d | %s | %g | %.2f | %s | %s |" % (
                mph, g(radius), dt * 1e3, radius * dt, classic, g(e["metrics"]["rms_front_accel_g"])))
    lines.append("")


def failures(lines):
    lines += ["## Failures on one truck", "",
              "The thesis design (instantaneous spool) with the rear actuator in each failure state "
              "of section 5.6 (failure, failure.truck = rear); 4 realizations of 55 s.", "",
              "| rear failure | status | rms front accel g | rms rear accel g | rms rear stroke in | "
              "peak rear stroke in | bump-stop contacts per run | avg flow lbm/s per truck |",
              "|---|---|---|---|---|---|---|---|"]
    for state in ["none", "closed", "supply", "atmosphere", "split", "zero-command"]:
        r = run(*(PNEUMATIC + ["failure=" + state, "failure.truck=rear"]))
        if r["status"] != "ok":
            lines.append("| %s | %s: %s | | | | | | |" % (state, r["status"], r["reason"]))
            continue
        m = r["metrics"]
        lines.append("| %s | ok | %s | %s | %s | %s | %s | %s |" % (
            state, g(m["rms_front_accel_g"]), g(m["rms_rear_accel_g"]), g(m["rms_rear_stroke_in"]),
            g(m["peak_rear_stroke_in"]), g(m["bumpstop_contacts"], 3), g(m["avg_flow_lbm_s"])))
    lines.append("")


def main():
    lines = ["# The time-domain car against the frequency-domain car", "",
             "Written by `python3 scripts/vehicle-time-check.py` (model `vehicle-time`, "
             "docs/vehicle-time.md; study file studies/vehicle-time.toml). 100 mph, FRA class 6.",
             ""]
    for section in [linear_agreement, saturation_and_stops, convergence, integrator_evidence,
                    failures]:
        section(lines)
    path = os.path.join(ROOT, "results", "vehicle-time.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("wrote " + path)


if __name__ == "__main__":
    main()
