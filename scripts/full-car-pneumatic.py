#!/usr/bin/env python3
"""Writes results/full-car-pneumatic.md: the thesis' pneumatic design on the
15-DOF car against the single-mass conclusions, ride against valve speed,
flow against the frequency grid's reach, and the joint Pareto study (airspring
and cylinder) with its knee designs. Every figure is computed here by
`railopt run`; nothing is copied from a previous run.

  python3 scripts/full-car-pneumatic.py [--budget N]   (N: Pareto evaluations)
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "railopt")
CAR = ["--set", "control.law=local", "--set", "solver.compute_critical_speed=false"]
PNEUMATIC = CAR + ["--set", "actuator.dynamics=pneumatic"]


def run(study, *sets):
    """The first case of `railopt run STUDY --json` with the given --set pairs."""
    args = [EXE, "run", os.path.join(ROOT, study), "--json"]
    for s in sets:
        args += s if isinstance(s, list) else ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True, check=False)
    if out.returncode not in (0, 1):
        sys.exit("railopt failed (%d): %s\n%s" % (out.returncode, " ".join(args), out.stderr))
    return json.loads(out.stdout)["cases"][0]


def car(*sets):
    return run("studies/vehicle.toml", PNEUMATIC, *sets)


def ideal(*sets):
    return run("studies/vehicle.toml", CAR, "actuator.dynamics=ideal", *sets)


def fmt(x, digits=4):
    return "%.*g" % (digits, x) if isinstance(x, float) else str(x)


def thesis_design(lines):
    base = ideal()["metrics"]
    lines += ["## The thesis design on the full car", "",
              "Local control with Table 3.4.2's gains (9000 lb-s/ft, 400 lb-s^2/ft per truck), "
              "100 mph, class 6 track; one airspring pair per truck (Table 4.5.1, 130 psig), "
              "instantaneous spool valves. The thesis' figures are for its single mass "
              "(AIRMASS, six sines; sections 4.5c and 5.5); the car's are the 15-DOF "
              "frequency-domain model with the actuator linearized (equivalent gain of "
              "the valve saturation).", "",
              "| figure | thesis (single mass) | full car | note |", "|---|---|---|---|"]
    rows = []
    for kf, area, label in [(3e-4, 1.0, "k_f 3e-4, 1 in^2 valve (Table 4.5.4)"),
                            (3e-3, 1.0, "k_f 3e-3, 1 in^2 valve (Table 4.5.4)"),
                            (3e-3, 0.14, "k_f 3e-3, 0.14 in^2 valve (section 5.2)")]:
        m = car("actuator.kf=%g" % kf, "valve.max_area=%g" % area)["metrics"]
        rows.append((kf, area, label, m))
    thesis_gap = {3e-4: "9.3 %", 3e-3: "0.4 %"}
    for kf, area, label, m in rows:
        gap = (m["rms_front_accel_g"] / base["rms_front_accel_g"] - 1) * 100
        lines.append("| rms front accel over ideal, %s | %s | %+.2f %% (%.4f vs %.4f g) | "
                     "thesis: rms accel of the single mass |" %
                     (label, thesis_gap[kf], gap, m["rms_front_accel_g"], base["rms_front_accel_g"]))
    m = rows[2][3]
    lines += [
        "| mean supply flow per truck, lbm/s | 0.115 | %.4f | per truck, mean of the two |"
        % m["avg_flow_lbm_s"],
        "| free air per truck, ft^3/min | 92 (Table 5.7.1 scale 1) | %.1f | at 14.7 psia, 530 degR |"
        % m["free_air_cfm"],
        "| compressor power per car, hp | 27-38 | %.1f-%.1f | isothermal-adiabatic, 2 trucks |"
        % (m["power_isothermal_hp_per_car"], m["power_adiabatic_hp_per_car"]),
        "| rms valve area, in^2 | peak 0.14 (sizing) | %.4f (saturated %.1f %% of the time) | |"
        % (m["rms_valve_area_in2"], 100 * m["valve_saturation_fraction"]),
        "| actuator bandwidth, Hz | (first-order equivalent of the step) | %.1f | -3 dB, stroke held |"
        % m["actuator_bandwidth_hz"],
        "| stroke damping at 1 Hz, lb-s/ft | ~300 at k_f 3e-4 (4.5b) | %.1f at k_f 3e-3; %.1f at 3e-4 |"
        " force loop + closed chambers |" % (m["actuator_stroke_damping_lb_s_ft"],
                                             rows[0][3]["actuator_stroke_damping_lb_s_ft"]),
        ""]
    return base


def valve_speed(lines, base):
    lines += ["## Ride, loop damping and stability against valve speed", "",
              "valve.bandwidth_hz is the spool's own first-order corner (0 = instantaneous). "
              "0.14 in^2 valves; ride as rms front acceleration over the ideal actuator's.", "",
              "| k_f, in^2/lb | valve bandwidth, Hz | status | front accel / ideal | loop damping ratio "
              "| valve gain N | saturated | flow, lbm/s per truck | compressor, hp/car |",
              "|---|---|---|---|---|---|---|---|---|"]
    for kf in (3e-4, 3e-3):
        for bw in (0, 300, 100, 50, 20, 10, 5, 2, 1):
            c = car("actuator.kf=%g" % kf, "valve.bandwidth_hz=%g" % bw)
            if c["status"] != "ok":
                lines.append("| %g | %s | %s: %s | | | | | | |" %
                             (kf, bw or "inf", c["status"], c.get("reason", "")[:70]))
                continue
            m = c["metrics"]
            lines.append("| %g | %s | ok | %.4f | %.3f | %.3f | %.1f %% | %.4f | %.1f |" % (
                kf, bw or "inf", m["rms_front_accel_g"] / base["rms_front_accel_g"],
                m["actuator_loop_damping_ratio"], m["valve_equivalent_gain"],
                100 * m["valve_saturation_fraction"], m["avg_flow_lbm_s"],
                m["compressor_power_hp"]))
    lines.append("")


def grid(lines):
    lines += ["## Flow against the frequency grid's reach", "",
              "solver.f_max_hz varied (40 points a decade above 0.1 Hz). The acceleration "
              "feedback hands the cross-level input's high-frequency roll acceleration to the "
              "force loop; the valve's bandwidth, or the loop's, bounds what reaches the flow.", "",
              "| k_f | valve bandwidth, Hz | f_max, Hz | flow, lbm/s per truck | rms valve area, in^2 |",
              "|---|---|---|---|---|"]
    for kf, bw in ((3e-3, 0), (3e-2, 0), (3e-3, 50)):
        for fmax in (25, 50, 100, 200, 400, 800, 1600):
            c = car("actuator.kf=%g" % kf, "valve.bandwidth_hz=%g" % bw, "solver.f_max_hz=%g" % fmax)
            m = c.get("metrics", {})
            lines.append("| %g | %s | %g | %s | %s |" % (
                kf, bw or "inf", fmax, fmt(m.get("avg_flow_lbm_s", c["status"])),
                fmt(m.get("rms_valve_area_in2", ""))))
    lines.append("")


def pareto(lines, budget, kind):
    out = os.path.join(ROOT, "results", "full-car-pneumatic", kind)
    args = [EXE, "run", os.path.join(ROOT, "studies/pareto-full-car-pneumatic.toml"), "--out", out,
            "--overwrite", "--quiet", "--set", "actuator.kind=%s" % kind]
    if budget:
        args += ["--max-evaluations", str(budget)]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("pareto study failed: %s\n%s" % (" ".join(args), done.stderr))
    subprocess.run([EXE, "report", out], capture_output=True, text=True, check=True)
    doc = json.load(open(os.path.join(out, "pareto-full-car-pneumatic.json")))
    s = doc["summary"]
    front = sorted((c for c in doc["cases"] if c["name"].startswith("front")),
                   key=lambda c: c["metrics"]["compressor_power_hp"])
    lines += ["## Joint design study, %s (studies/pareto-full-car-pneumatic.toml)" % kind, "",
              "%d evaluations (%d failed: unstable or not converged), %.1f s wall on 2 threads; "
              "front of %d designs, hypervolume %.4g. Report: results/full-car-pneumatic/%s/"
              "report.html (regenerated by the main job, not committed)." % (
                  s["evaluations"], s["failed_evaluations"], s["wall_time_s"], len(front),
                  s["hypervolume"], kind), "",
              "| Wd rms front, m/s^2 | compressor, hp/car | C_v, lb-s/ft | C_a, lb-s^2/ft | k_f | "
              "valve area, in^2 | valve bandwidth, Hz | dead volume, in^3 | flow, lbm/s | saturated |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    step = max(1, len(front) // 12)
    for c in front[::step]:
        i, m = c["inputs"], c["metrics"]
        lines.append("| %.4f | %.2f | %.0f | %.0f | %.2g | %.3f | %.1f | %.1f | %.4f | %.1f %% |" % (
            m["iso2631_wd_rms_front_m_s2"], m["compressor_power_hp"], i["control.cv"],
            i["control.ca"], i["actuator.kf"], i["valve.max_area"], i["valve.bandwidth_hz"],
            i["actuator.dead_volume"], m["avg_flow_lbm_s"], 100 * m["valve_saturation_fraction"]))
    lines.append("")
    return front


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--budget", type=int, default=0, help="Pareto evaluations (0: the study's)")
    a = ap.parse_args()
    lines = ["# The full car with pneumatic actuators", "",
             "Generated by `python3 scripts/full-car-pneumatic.py` (method: "
             "docs/full-car-pneumatic.md).", ""]
    base = thesis_design(lines)
    valve_speed(lines, base)
    grid(lines)
    fronts = {kind: pareto(lines, a.budget, kind) for kind in ("airspring", "cylinder")}
    path = os.path.join(ROOT, "results", "full-car-pneumatic.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    json.dump({k: [c["inputs"] | c["metrics"] for c in v] for k, v in fronts.items()},
              open(os.path.join(ROOT, "results", "full-car-pneumatic", "fronts.json"), "w"),
              indent=1, sort_keys=True)
    print("wrote", path)


if __name__ == "__main__":
    main()
