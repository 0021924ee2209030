#!/usr/bin/env python3
"""Writes results/full-car-pneumatic.md: the thesis' pneumatic design on the
15-DOF car against the single-mass conclusions, ride against valve speed,
flow against the frequency grid's reach, and the joint Pareto study (airspring
and cylinder) with its knee designs, verified on the time-domain car. Every figure is computed here by
`railopt run`; nothing is copied from a previous run.

  python3 scripts/full-car-pneumatic.py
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
    tenth = car("actuator.kf=0.003", "valve.max_area=0.14", "track.scale=0.1")["metrics"]
    lines += [
        "| rms stroke, in | .47 (Table 5.7.1) | %.3f front, %.3f rear | |"
        % (m["rms_front_stroke_in"], m["rms_rear_stroke_in"]),
        "| rms actuator force per truck, lbf | 900 (Table 5.7.1) | %.0f front, %.0f rear | "
        "twice the per-actuator metric (eq 3.4.17's two per truck) |"
        % (2 * m["rms_front_actuator_force_lb"], 2 * m["rms_rear_actuator_force_lb"]),
        "| 1/10 class 6 PSD: flow per truck, lbm/s | .039 (Table 5.7.1) | %.4f | track.scale = 0.1 |"
        % tenth["avg_flow_lbm_s"],
        "| 1/10 class 6 PSD: compressor power per car, hp | 9-13 (Table 5.7.1) | %.1f-%.1f | |"
        % (tenth["power_isothermal_hp_per_car"], tenth["power_adiabatic_hp_per_car"]),
        "| 1/10 class 6 PSD: valve saturated | | %.2f %% | |"
        % (100 * tenth["valve_saturation_fraction"]),
    ]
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
              "0.14 in^2 valves; ride as rms front acceleration over the ideal actuator's. "
              "\"beyond validity\": the valve saturates more than 20 % of the time, where the "
              "Gaussian equivalent gain no longer describes a valve that limit-cycles.", "",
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
            valid = "ok" if m["valve_saturation_fraction"] <= 0.2 else "ok, beyond validity"
            lines.append("| %g | %s | %s | %.4f | %.3f | %.3f | %.1f %% | %.4f | %.1f |" % (
                kf, bw or "inf", valid, m["rms_front_accel_g"] / base["rms_front_accel_g"],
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
    for kf, bw in ((3e-3, 0), (3e-2, 0), (3e-3, 100), (3e-3, 50)):
        for fmax in (25, 50, 100, 200, 400, 800, 1600):
            c = car("actuator.kf=%g" % kf, "valve.bandwidth_hz=%g" % bw, "solver.f_max_hz=%g" % fmax)
            m = c.get("metrics", {})
            lines.append("| %g | %s | %g | %s | %s |" % (
                kf, bw or "inf", fmax, fmt(m.get("avg_flow_lbm_s", c["status"])),
                fmt(m.get("rms_valve_area_in2", ""))))
    lines.append("")


VARIABLES = ["control.cv", "control.ca", "actuator.kf", "valve.max_area", "valve.bandwidth_hz",
             "actuator.dead_volume"]


def knee(front, verification=None):
    """The front's knee: the design the study verified as its knee (optim::KneeIndex:
    the least sum of the objectives normalized to [0, 1] over the front), else the
    same rule here."""
    for c in front:
        if c.get("knee"):
            return c
    for v in (verification or {}).get("verified", []):
        if v["role"] == "knee":
            for c in front:
                if all(c["inputs"][k] == v["inputs"][k] for k in VARIABLES):
                    return c
    objectives = ["compressor_power_hp", "iso2631_wd_rms_front_m_s2"]
    lo = {o: min(c["metrics"][o] for c in front) for o in objectives}
    hi = {o: max(c["metrics"][o] for c in front) for o in objectives}
    return min(front, key=lambda c: sum((c["metrics"][o] - lo[o]) / ((hi[o] - lo[o]) or 1)
                                        for o in objectives))


def ideal_at(c):
    """The ideal actuator's ride with the design's own gains."""
    i = c["inputs"]
    return ideal("control.cv=%r" % i["control.cv"], "control.ca=%r" % i["control.ca"])["metrics"]


def pareto(lines, kind, walls):
    out = os.path.join(ROOT, "results", "full-car-pneumatic", kind)
    args = [EXE, "run", os.path.join(ROOT, "studies/pareto-full-car-pneumatic.toml"), "--out", out,
            "--overwrite", "--quiet", "--set", "actuator.kind=%s" % kind]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("pareto study failed: %s\n%s" % (" ".join(args), done.stderr))
    subprocess.run([EXE, "report", out], capture_output=True, text=True, check=True)
    doc = json.load(open(os.path.join(out, "pareto-full-car-pneumatic.json")))
    s = doc["summary"]
    walls.append(s["wall_time_s"])
    front = sorted((c for c in doc["cases"] if c["name"].startswith("front")),
                   key=lambda c: c["metrics"]["compressor_power_hp"])
    for c in front:
        c["ideal_wd"] = ideal_at(c)["iso2631_wd_rms_front_m_s2"]
    lines += ["## Joint design study, %s (studies/pareto-full-car-pneumatic.toml)" % kind, "",
              "%d evaluations (%d failed: unstable or not converged), %.1f s wall on 2 threads; "
              "front of %d designs, hypervolume %.4g. Report: results/full-car-pneumatic/%s/"
              "report.html (regenerated by the main job, not committed)." % (
                  s["evaluations"], s["failed_evaluations"], s["wall_time_s"], len(front),
                  s["hypervolume"], kind), "",
              "Every twelfth front design, by power; `/ ideal` is the ride over the ideal "
              "actuator's with the same gains.", "",
              "| Wd rms front, m/s^2 | / ideal | compressor, hp/car | C_v, lb-s/ft | C_a, lb-s^2/ft "
              "| k_f | valve area, in^2 | valve bandwidth, Hz | dead volume, in^3 | flow, lbm/s "
              "| saturated |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    k = knee(front, doc.get("verification"))
    k["knee"] = True  # the knee of every later section
    step = max(1, len(front) // 12)
    rows = front[::step] + ([k] if k not in front[::step] else [])
    for c in sorted(rows, key=lambda c: c["metrics"]["compressor_power_hp"]):
        i, m = c["inputs"], c["metrics"]
        lines.append("| %.4f%s | %.3f | %.2f | %.0f | %.0f | %.2g | %.3f | %.1f | %.1f | %.4f | %.1f %% |" % (
            m["iso2631_wd_rms_front_m_s2"], " (knee)" if c is k else "",
            m["iso2631_wd_rms_front_m_s2"] / c["ideal_wd"], m["compressor_power_hp"],
            i["control.cv"], i["control.ca"], i["actuator.kf"], i["valve.max_area"],
            i["valve.bandwidth_hz"], i["actuator.dead_volume"], m["avg_flow_lbm_s"],
            100 * m["valve_saturation_fraction"]))
    lines.append("")
    verified(lines, kind, doc.get("verification"))
    return front


VERIFIED_METRICS = ["iso2631_wd_rms_front_m_s2", "rms_front_accel_g", "rms_rear_accel_g",
                    "rms_front_stroke_in", "rms_rear_stroke_in", "rms_front_actuator_force_lb",
                    "avg_flow_lbm_s", "compressor_power_hp", "valve_saturation_fraction"]
TIME_ONLY = ["peak_front_stroke_in", "peak_rear_stroke_in", "bumpstop_contacts",
             "peak_actuator_force_lb", "peak_flow_lbm_s"]


def verified(lines, kind, verification):
    """The knee design run again on the time-domain car ([verify] in the study file)."""
    lines += ["### %s knee on the time-domain car" % kind.capitalize(), ""]
    if not verification or not verification.get("verified"):
        lines += ["Not verified: %s" % ((verification or {}).get("note") or "no verification"), ""]
        return
    v = verification["verified"][0]
    lines += ["The study's `[verify]` section ran its knee on `%s` (model %s: nonlinear "
              "orifices, chambers and spool saturation, bump stops, 4 track realizations of 55 s; "
              "docs/vehicle-time.md) after the search." % (verification["model"],
                                                       verification["verify_model"]), ""]
    if v["verify_status"] != "ok":
        lines += ["The time-domain car **failed** on it: %s: %s." % (v["verify_status"],
                                                                    v.get("verify_reason", "")),
                  ""]
        return
    sm, vm = v["search_metrics"], v["verify_metrics"]
    lines += ["| metric | frequency domain (search) | time domain | +- s.e. | difference |",
              "|---|---|---|---|---|"]
    for m in VERIFIED_METRICS:
        se = vm.get(m + ".std_error")
        diff = v["relative_difference"].get(m)
        lines.append("| `%s` | %s | %s | %s | %s |" % (
            m, fmt(sm[m]), fmt(vm[m]), fmt(se, 2) if se is not None else "-",
            "%+.1f %%" % (100 * diff) if diff is not None and abs(sm[m]) > 1e-6 else "-"))
    lines += ["", "Seen only in the time domain: " + ", ".join(
        "`%s` %s" % (m, fmt(vm[m])) for m in TIME_ONLY) + ".", ""]


def knee_sweep(lines, kind, front):
    """At a front's knee gains: ride over ideal and power against valve speed and dead volume."""
    k = knee(front)
    i = k["inputs"]
    base = ["actuator.kind=%s" % kind, "solver.f_max_hz=400"] + [
        "%s=%r" % (key, i[key]) for key in ("control.cv", "control.ca", "actuator.kf",
                                            "valve.max_area")]
    lines += ["### %s knee: valve speed and dead volume" % kind.capitalize(), "",
              "The knee's gains, k_f and valve area held; Wd ride over the ideal actuator's "
              "with the same gains (%.4f m/s^2) and compressor power per car." % k["ideal_wd"], "",
              "| dead volume, in^3 | " + " | ".join("%g Hz" % bw for bw in BANDWIDTHS) + " |",
              "|---" * (len(BANDWIDTHS) + 1) + "|"]
    grid_ok = []
    for dead in (1.0, 10.0, 50.0, 150.0):
        cells = []
        for bw in BANDWIDTHS:
            c = car(*base, "actuator.dead_volume=%g" % dead, "valve.bandwidth_hz=%g" % bw)
            if c["status"] != "ok":
                cells.append(c["status"])
                continue
            m = c["metrics"]
            r = m["iso2631_wd_rms_front_m_s2"] / k["ideal_wd"]
            cells.append("%.3f, %.1f hp%s" % (r, m["compressor_power_hp"],
                                              "" if m["valve_saturation_fraction"] <= 0.2 else " (sat)"))
            if r <= 1.1 and m["valve_saturation_fraction"] <= 0.2:
                grid_ok.append((bw, dead, m["compressor_power_hp"]))
        lines.append("| %g | %s |" % (dead, " | ".join(cells)))
    lines.append("")
    return grid_ok


BANDWIDTHS = (2.0, 5.0, 10.0, 20.0, 50.0, 100.0)


def answer(lines, fronts):
    """The joint question in numbers: within 10 % of the ideal actuator's ride."""
    lines += ["## Within 10 % of the ideal actuator", "",
              "Front designs whose Wd ride is within 10 % of the ideal actuator's with the same "
              "gains; the ranges of their valve speed, dead volume and power:", "",
              "| actuator | designs | valve bandwidth, Hz | dead volume, in^3 | k_f | "
              "compressor, hp/car | best ride, m/s^2 | cheapest such design |",
              "|---|---|---|---|---|---|---|---|"]
    for kind, front in fronts.items():
        ok = [c for c in front if c["metrics"]["iso2631_wd_rms_front_m_s2"] <= 1.1 * c["ideal_wd"]]
        if not ok:
            lines.append("| %s | 0 | | | | | | |" % kind)
            continue
        span = lambda key, src="inputs": "%.3g-%.3g" % (min(c[src][key] for c in ok),
                                                         max(c[src][key] for c in ok))
        cheap = min(ok, key=lambda c: c["metrics"]["compressor_power_hp"])
        lines.append("| %s | %d of %d | %s | %s | %s | %s | %.4f | %.1f hp, Wd %.3f m/s^2, %.0f Hz, "
                     "%.1f in^3 |" % (
            kind, len(ok), len(front), span("valve.bandwidth_hz"), span("actuator.dead_volume"),
            span("actuator.kf"), span("compressor_power_hp", "metrics"),
            min(c["metrics"]["iso2631_wd_rms_front_m_s2"] for c in ok),
            cheap["metrics"]["compressor_power_hp"], cheap["metrics"]["iso2631_wd_rms_front_m_s2"],
            cheap["inputs"]["valve.bandwidth_hz"], cheap["inputs"]["actuator.dead_volume"]))
    lines.append("")


def speed(lines, walls):
    """Pneumatic over ideal evaluation time, as ratios inside one benchmark run."""
    bench = os.path.join(ROOT, "build", "bench", "vehicle", "vehicle_pneumatic_bench")
    lines += ["## Speed", "",
              "One evaluation with `actuator.dynamics = \"pneumatic\"` against the same evaluation "
              "with the ideal actuator (same gains, grid and machine minutes: the two alternate "
              "inside one benchmark, `bench/vehicle/pneumatic_car_bench.cc`; target 1.5x). The "
              "20 000-evaluation studies above ran in %s s on 2 threads (target 60 s)." % (
                  " and ".join("%.1f" % w for w in walls)), ""]
    if not os.access(bench, os.X_OK):
        lines += ["(benchmark not built: configure with benchmarks on)", ""]
        return
    out = subprocess.run([bench, "--benchmark_filter=PneumaticOverIdeal",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True)
    lines += ["| designs | ideal, us | pneumatic, us | ratio |", "|---|---|---|---|"]
    label = {"ThesisDesign": "thesis design (0.14 in^2 valve saturates 2.5 %: N = 0.974)",
             "Unsaturated": "thesis design with a 1 in^2 valve (N = 1)",
             "StudyBox": "65 designs of the study's box (most saturate)"}
    for b in json.loads(out.stdout)["benchmarks"]:
        name = b["name"].replace("BM_PneumaticOverIdeal", "")
        lines.append("| %s | %.0f | %.0f | %.2f |" % (label.get(name, name), b["ideal_us"],
                                                       b["pneumatic_us"], b["ratio"]))
    lines.append("")


def main():
    argparse.ArgumentParser(description=__doc__).parse_args()
    lines = ["# The full car with pneumatic actuators", "",
             "Generated by `python3 scripts/full-car-pneumatic.py` (method: "
             "docs/full-car-pneumatic.md).", ""]
    base = thesis_design(lines)
    valve_speed(lines, base)
    grid(lines)
    walls = []
    fronts = {kind: pareto(lines, kind, walls) for kind in ("airspring", "cylinder")}
    answer(lines, fronts)
    sweeps = {kind: knee_sweep(lines, kind, fronts[kind]) for kind in fronts}
    lines += ["### In numbers", ""]
    for kind, ok in sweeps.items():
        if not ok:
            lines.append("- %s knee: no valve speed and dead volume on the grid keeps the ride "
                         "within 10 %% of ideal." % kind)
            continue
        lines.append("- %s knee: within 10 %% of ideal for valve bandwidths %g-%g Hz and dead "
                     "volumes %g-%g in^3 on the grid above, at %.1f-%.1f hp per car." % (
                         kind, min(o[0] for o in ok), max(o[0] for o in ok),
                         min(o[1] for o in ok), max(o[1] for o in ok),
                         min(o[2] for o in ok), max(o[2] for o in ok)))
    lines.append("")
    speed(lines, walls)
    path = os.path.join(ROOT, "results", "full-car-pneumatic.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    print("wrote", path)


if __name__ == "__main__":
    main()
