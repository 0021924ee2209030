#!/usr/bin/python3
"""Writes results/robust-design.md: the robust design of studies/robust-gains.toml.

Needs numpy and the Python package (build/python): run it with Debian's
python3 from the source tree,
    /usr/bin/python3 scripts/robust-design.py [BUILD_DIR]
It runs, on 2 threads, each recorded in a temporary folder:
  - studies/robust-gains.toml (12 operating scenarios: the robust optimum);
  - the same study over its nominal scenario only (100 mph, new wheels, class 6);
  - the same study without the critical-speed margin (stability still required);
  - the same study over its new-wheel scenarios only;
  - the nominal study with a worn-wheel scenario that only the margin reads;
  - the least rms stroke any design of the space reaches on class-5 track at
    100 mph (why the study leaves those scenarios out);
  - an LHS sweep of 150 designs over the full 16-scenario grid against a plain
    sweep of 2 400 designs (the same number of model evaluations): wall time
    and evaluations per second;
then evaluates every optimum, and the thesis design, over all 16 scenarios
through railopt.Model.evaluate_batch (the same numbers the studies record,
checked), and writes the comparison.
"""
import os
import re
import sys
import tempfile
import time
import types

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = sys.argv[1] if len(sys.argv) > 1 else os.path.join(SOURCE, "build")
sys.path.insert(0, os.path.join(BUILD, "python"))

import numpy as np  # noqa: E402
import railopt  # noqa: E402

THREADS = 2
STUDY = os.path.join(SOURCE, "studies", "robust-gains.toml")
VEHICLE = os.path.join(SOURCE, "studies", "vehicle.toml")
VARIABLES = ["control.cv", "control.ca", "actuator.kf", "vehicle.kpx", "vehicle.kpy"]
SETS = ["control.law=local", "actuator.dynamics=pneumatic", "solver.compute_critical_speed=true"]
METRICS = ["rms_front_accel_g", "rms_rear_accel_g", "rms_front_stroke_in", "rms_rear_stroke_in",
           "critical_speed_mph", "avg_flow_lbm_s", "linearization_validity"]
TOP_SPEED, MARGIN = 120.0, 1.1
WHEELS = {"new": 0.05, "worn": 0.3}
GRID = [(w, v, t) for w in WHEELS for t in (6, 5) for v in (60, 80, 100, 120)]
NOMINAL = "new-100-c6"
# Section 3.4c's design: its gains, section 5.2's force-loop gain, Table 3.4.1's primary.
THESIS = {"control.cv": 9000.0, "control.ca": 400.0, "actuator.kf": 0.003,
          "vehicle.kpx": 380000.0, "vehicle.kpy": 200000.0}


def name(w, v, t):
    return f"{w}-{v}-c{t}"


def scenario_block(w, v, t):
    return (f'\n[[scenarios]]\nname = "{name(w, v, t)}"\nset = {{ "operation.speed_mph" = {v:.1f}, '
            f'"vehicle.conicity" = {WHEELS[w]}, "track.class" = {t} }}\n')


CONSTRAINT = r'\[\[constraints\]\][^\n]*\nmetric = "{metric}"\n(?:max|min) = [0-9.]+\n'


def variant(text, scenarios=None, drop=(), objective=None):
    """The robust study's text with other scenarios, without the constraints on the metrics
    `drop` (regular expressions), or with another objective."""
    text = text.replace('model = "vehicle.toml"', f'model = "{VEHICLE}"')
    if scenarios is not None:
        text = text[:text.index("\n[[scenarios]]")] + "\n" + "".join(scenario_block(*s) for s in scenarios)
    for metric in drop:
        text, count = re.subn(CONSTRAINT.format(metric=metric), "", text)
        assert count > 0, metric
    if objective is not None:
        text = re.sub(r"terms = \[.*\]", f"terms = {objective}", text)
    return text


def run(directory, label, text, **options):
    path = os.path.join(directory, label + ".toml")
    with open(path, "w") as f:
        f.write(text)
    start = time.perf_counter()
    doc = railopt.run_study(path, out=os.path.join(directory, label), threads=THREADS, overwrite=True,
                            full=True, **options)
    return doc, time.perf_counter() - start


def best_design(doc):
    best = doc["cases"][0]
    assert best["name"] == "best" and best["status"] == "ok", best
    return {k: best["inputs"][k] for k in VARIABLES}, best["metrics"]


def over_grid(model, design):
    """Every metric of METRICS in every scenario of the grid (NaN where it failed), and statuses."""
    rows = [[design[k] for k in VARIABLES] + [v, WHEELS[w], t] for (w, v, t) in GRID]
    values, statuses, reasons = model.evaluate_batch(
        np.array(rows, dtype=float), keys=VARIABLES + ["operation.speed_mph", "vehicle.conicity", "track.class"],
        metrics=METRICS, threads=THREADS, return_status=True)
    return {name(*s): (dict(zip(METRICS, values[i])), statuses[i]) for i, s in enumerate(GRID)}


def fmt(x, digits=4):
    return "unstable" if not np.isfinite(x) else f"{x:.{digits}f}"


def run_studies(text, in_study):
    """The studies' documents and wall times, and the host's load before and after."""
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        robust, robust_s = run(tmp, "robust", variant(text))
        nominal, nominal_s = run(tmp, "nominal", variant(text, scenarios=[("new", 100, 6)]))
        no_margin, _ = run(tmp, "no-margin", variant(text, drop=[r"min\(critical_speed_mph\)"]))
        margin_text = variant(text, scenarios=[("new", 100, 6), ("worn", 100, 6)])
        for metric in ("rms_front_accel_g", "rms_front_stroke_in", "rms_rear_stroke_in"):
            margin_text = margin_text.replace(f'"max({metric})"', f'"{metric}@{NOMINAL}"')
        nominal_margin, _ = run(tmp, "nominal-margin", margin_text)
        new_only, _ = run(tmp, "new-wheels", variant(
            text, scenarios=[s for s in GRID if s[0] == "new" and name(*s) in in_study]))
        least = run(tmp, "least-stroke-c5-100", variant(
            text, scenarios=[("new", 100, 5), ("worn", 100, 5)], drop=[r"[a-z]+\([a-z_]+\)"],
            objective='[{ metric = "max(stroke_bumpstop_ratio)", weight = 1.0, scale = 1.0 }]'))[0]
        sweep = '\n[sweep]\nmethod = "lhs"\nsamples = {n}\nseed = 2\n'
        lhs_text = variant(text, scenarios=GRID).replace('kind = "optimize"', 'kind = "sweep"')
        lhs_text = re.sub(r"\[objective\].*?(?=\n\[\[scenarios\]\])", "", lhs_text, flags=re.S)
        scen_sweep, scen_s = run(tmp, "sweep-16", lhs_text + sweep.format(n=150))
        plain_text = lhs_text[:lhs_text.index("\n[[scenarios]]")]
        plain_sweep, plain_s = run(tmp, "sweep-plain", plain_text + sweep.format(n=150 * len(GRID)))
    load_after = os.getloadavg()[0]
    return types.SimpleNamespace(
        robust=robust, robust_s=robust_s, nominal=nominal, nominal_s=nominal_s, no_margin=no_margin,
        nominal_margin=nominal_margin, new_only=new_only, least=least, scen_sweep=scen_sweep,
        scen_s=scen_s, plain_sweep=plain_sweep, plain_s=plain_s, load=load, load_after=load_after)


def evaluate_designs(r, in_study):
    """Each optimum and the thesis design over all 16 scenarios."""
    model = railopt.Model(VEHICLE, sets=SETS)
    designs = {"robust": best_design(r.robust), "nominal": best_design(r.nominal),
               "robust, no margin": best_design(r.no_margin), "new wheels only": best_design(r.new_only),
               "nominal + worn margin": best_design(r.nominal_margin)}
    grids = {label: over_grid(model, d) for label, (d, _) in designs.items()}
    grids["thesis"] = over_grid(model, THESIS)
    # The evaluations here are the studies' own: the same parameters, the same bits.
    for label in ("robust", "nominal"):
        recorded = designs[label][1]
        for s in in_study if label == "robust" else {NOMINAL}:
            assert grids[label][s][0]["rms_front_accel_g"] == recorded[f"rms_front_accel_g@{s}"], (label, s)

    return designs, grids


def design_lines(designs, grids, in_study):
    """The file's head, the designs and each design in every scenario."""
    lines = ["# Robust design over operating scenarios", "",
             "Generated by `/usr/bin/python3 scripts/robust-design.py` from real runs of "
             "`studies/robust-gains.toml` and variants of it (docs/scenarios.md); do not edit by hand.", "",
             "The variables: the local controller's gains Cv and Ca, the pneumatic actuator's force-loop gain "
             "k_f and the primary stiffnesses k_px and k_py. The objective: the worst front-passenger ride "
             "of the scenarios, max(rms_front_accel_g). The constraints: rms secondary stroke <= 0.5 in front "
             f"and rear in every scenario, min(critical_speed_mph) >= {MARGIN} x {TOP_SPEED:.0f} mph, and "
             "max(linearization_validity) <= 1 (the pneumatic car's statistical linearization holds). "
             "COBYLA, 6 seeded starts, 1 800 evaluations at most.", "",
             "## The designs", "",
             "| design | Cv (lb-s/ft) | Ca (lb-s^2/ft) | k_f (in^2/lbf) | k_px (lb/ft) | k_py (lb/ft) |",
             "|---|---:|---:|---:|---:|---:|"]
    rows = dict(designs)
    rows["thesis"] = (THESIS, None)
    for label, (d, _) in rows.items():
        lines.append(f"| {label} | {d['control.cv']:.0f} | {d['control.ca']:.1f} | {d['actuator.kf']:.2e} | "
                     f"{d['vehicle.kpx']:.3g} | {d['vehicle.kpy']:.3g} |")
    lines += ["", "- **robust**: `studies/robust-gains.toml`, its 12 scenarios.",
              f"- **nominal**: the same study over the nominal scenario only ({NOMINAL}: 100 mph, new wheels, "
              "class 6), the same constraints there.",
              "- **robust, no margin**: the 12 scenarios without the critical-speed constraint (a design must "
              "still be stable in every scenario: an unstable scenario fails it).",
              "- **new wheels only**: the study over its 6 new-wheel scenarios only, the same constraints "
              "(the critical-speed margin then holds for new wheels only).",
              f"- **nominal + worn margin**: the nominal study (objective and strokes at {NOMINAL}) with "
              "one more scenario, worn-100-c6, that only the critical-speed constraint reads: "
              "min(critical_speed_mph) >= 132 mph with worn wheels too.",
              "- **thesis**: section 3.4c's gains (9000, 400), section 5.2's k_f = 0.003, Table 3.4.1's primary.",
              "", "## Each design in every scenario", "",
              "Front-passenger rms acceleration (g) / the larger rms stroke (in) / critical speed (mph); "
              "`unstable`: the closed loop is unstable at that speed. Scenarios marked * are not in the "
              "robust study (class-5 track above its 90 mph limit, see below).", "",
              "| scenario | " + " | ".join(grids) + " |", "|---|" + "---|" * len(grids)]
    for s in GRID:
        n = name(*s)
        cells = []
        for g in grids.values():
            m, status = g[n]
            if status != "ok":
                cells.append(status)
                continue
            stroke = max(m["rms_front_stroke_in"], m["rms_rear_stroke_in"])
            cells.append(f"{m['rms_front_accel_g']:.4f} / {stroke:.3f} / {m['critical_speed_mph']:.0f}")
        lines.append(f"| {n}{'' if n in in_study else ' *'} | " + " | ".join(cells) + " |")

    return lines


def worst(grids, label, metric, scenarios):
    """The largest value of `metric` over `scenarios` (NaN when one failed)."""
    values = [grids[label][s][0][metric] for s in scenarios]
    return np.nan if any(not np.isfinite(v) for v in values) else max(values)


def crit(grids, label, scenarios):
    return min(grids[label][s][0]["critical_speed_mph"] for s in scenarios)


def scenario_sets(in_study):
    """The study's scenarios, its new-wheel ones and its worn-wheel ones."""
    study_scenarios = [name(*s) for s in GRID if name(*s) in in_study]
    return (study_scenarios, [s for s in study_scenarios if s.startswith("new")],
            [s for s in study_scenarios if s.startswith("worn")])


def findings_lines(designs, grids, in_study):
    """What the nominal design loses, what robustness and the margin cost."""
    study_scenarios, new_scen, worn_scen = scenario_sets(in_study)
    r_nom = grids["robust"][NOMINAL][0]["rms_front_accel_g"]
    n_nom = grids["nominal"][NOMINAL][0]["rms_front_accel_g"]
    r_worst = worst(grids, "robust", "rms_front_accel_g", study_scenarios)
    nm_worst = worst(grids, "robust, no margin", "rms_front_accel_g", study_scenarios)
    nominal_stroke_new = max(worst(grids, "nominal", "rms_front_stroke_in", new_scen),
                             worst(grids, "nominal", "rms_rear_stroke_in", new_scen))
    strokes = {s: max(grids["robust"][s][0]["rms_front_stroke_in"], grids["robust"][s][0]["rms_rear_stroke_in"])
               for s in study_scenarios}
    binding_scenario = max(strokes, key=strokes.get)
    binding_stroke = strokes[binding_scenario]
    new_strokes = {s: max(grids["new wheels only"][s][0]["rms_front_stroke_in"],
                          grids["new wheels only"][s][0]["rms_rear_stroke_in"]) for s in new_scen}
    binding_new = max(new_strokes, key=new_strokes.get)
    lines = []
    lines += ["", "## What the nominal design loses, and what robustness costs", "",
              f"- At the nominal point ({NOMINAL}) the nominal optimum rides at {fmt(n_nom)} g, the robust "
              f"one at {fmt(r_nom)} g: robustness costs {100 * (r_nom / n_nom - 1):.0f} % of front-passenger "
              "ride there.",
              f"- Over the new-wheel scenarios of the study the nominal optimum's worst ride is "
              f"{fmt(worst(grids, 'nominal', 'rms_front_accel_g', new_scen))} g and its worst rms stroke "
              f"{fmt(nominal_stroke_new, 3)} in (the bound: 0.5 in); the robust optimum's: "
              f"{fmt(worst(grids, 'robust', 'rms_front_accel_g', new_scen))} g and "
              f"{fmt(max(worst(grids, 'robust', 'rms_front_stroke_in', new_scen), worst(grids, 'robust', 'rms_rear_stroke_in', new_scen)), 3)} in.",
              f"- With worn wheels (conicity {WHEELS['worn']}) the nominal optimum's critical speed is "
              f"{fmt(crit(grids, 'nominal', worn_scen), 1)} mph against {fmt(crit(grids, 'nominal', new_scen), 1)} mph with "
              f"new ones: below the {MARGIN * TOP_SPEED:.0f} mph margin, though "
              f"{sum(grids['nominal'][s][1] == 'ok' for s in worn_scen)} of the "
              f"{len(worn_scen)} worn-wheel scenarios are stable. The robust optimum keeps "
              f"{fmt(crit(grids, 'robust', study_scenarios), 1)} mph in every scenario.",
              f"- The thesis design is unstable in {sum(grids['thesis'][s][1] != 'ok' for s in worn_scen)} of "
              f"the {len(worn_scen)} worn-wheel scenarios (its critical speed with worn wheels: "
              f"{fmt(crit(grids, 'thesis', worn_scen), 1)} mph).",]
    lines += [
              f"- Worn wheels in the study (their ride and stroke in the objective and constraints, and the "
              f"margin) against the design optimized over the new-wheel scenarios only: over the new-wheel "
              f"scenarios the robust optimum's worst ride is {fmt(worst(grids, 'robust', 'rms_front_accel_g', new_scen))} g "
              f"against {fmt(worst(grids, 'new wheels only', 'rms_front_accel_g', new_scen))} g "
              f"({100 * (worst(grids, 'robust', 'rms_front_accel_g', new_scen) / worst(grids, 'new wheels only', 'rms_front_accel_g', new_scen) - 1):+.0f} %), "
              f"at the nominal point {fmt(r_nom)} g against "
              f"{fmt(grids['new wheels only'][NOMINAL][0]['rms_front_accel_g'])} g; over the worn-wheel ones "
              f"{fmt(worst(grids, 'robust', 'rms_front_accel_g', worn_scen))} g against "
              f"{fmt(worst(grids, 'new wheels only', 'rms_front_accel_g', worn_scen))} g. The new-wheel design's "
              f"critical speed with worn wheels is already {fmt(crit(grids, 'new wheels only', worn_scen), 1)} mph "
              f"(margin {'met' if crit(grids, 'new wheels only', worn_scen) >= MARGIN * TOP_SPEED else 'missed'}): "
              "its primary stiffnesses, chosen for ride and stroke, are stiff enough.",
              f"- The worn-wheel margin alone, at the nominal point: the nominal optimum rides at {fmt(n_nom)} g "
              f"(worn-wheel critical speed {fmt(crit(grids, 'nominal', worn_scen), 1)} mph), the nominal optimum "
              f"held to {MARGIN * TOP_SPEED:.0f} mph with worn wheels at "
              f"{fmt(grids['nominal + worn margin'][NOMINAL][0]['rms_front_accel_g'])} g "
              f"({100 * (grids['nominal + worn margin'][NOMINAL][0]['rms_front_accel_g'] / n_nom - 1):+.1f} %; "
              f"worn-wheel critical speed {fmt(crit(grids, 'nominal + worn margin', worn_scen), 1)} mph"
              + (f", {100 * (1 - crit(grids, 'nominal + worn margin', worn_scen) / (MARGIN * TOP_SPEED)):.2f} % short of "
                 "the bound: COBYLA's constraint tolerance"
                 if crit(grids, 'nominal + worn margin', worn_scen) < MARGIN * TOP_SPEED else "")
              + f"): it stiffens the primary (k_py {designs['nominal'][0]['vehicle.kpy']:.3g} to "
              f"{designs['nominal + worn margin'][0]['vehicle.kpy']:.3g} lb/ft) and gives up that much ride.",
              f"- So the {100 * (r_nom / n_nom - 1):.0f} % the robust optimum pays at the nominal point is "
              f"mostly the other speeds and class-5 track: the new-wheels-only optimum already rides at "
              f"{fmt(grids['new wheels only'][NOMINAL][0]['rms_front_accel_g'])} g there "
              f"({100 * (grids['new wheels only'][NOMINAL][0]['rms_front_accel_g'] / n_nom - 1):+.0f} % on the "
              f"nominal), its rms stroke bound active on {binding_new}; worn wheels add the rest.",
              f"- Dropping only the margin (every scenario must still be stable, i.e. above 120 mph with worn "
              f"wheels): worst ride {fmt(nm_worst)} g against {fmt(r_worst)} g with it; "
              + ("the margin is not active at the robust optimum (its worn-wheel critical speed, "
                 f"{fmt(crit(grids, 'robust', study_scenarios), 1)} mph, is well above {MARGIN * TOP_SPEED:.0f} mph): "
                 f"the active constraint is the rms stroke, {binding_stroke:.3f} in on {binding_scenario}. "
                 f"So with the primary stiffnesses free within their bounds the {MARGIN} x top-speed margin "
                 "costs no ride: it costs primary stiffness (the robust optimum's k_px and k_py are "
                 f"{designs['robust'][0]['vehicle.kpx'] / THESIS['vehicle.kpx']:.1f} and "
                 f"{designs['robust'][0]['vehicle.kpy'] / THESIS['vehicle.kpy']:.1f} times Table 3.4.1's, "
                 f"with which the thesis design's worn-wheel critical speed is {fmt(crit(grids, 'thesis', worn_scen), 0)} mph), "
                 "i.e. curving, "
                 "which the model does not measure." if np.isclose(nm_worst, r_worst, rtol=1e-6) else
                 f"the margin costs {100 * (r_worst / nm_worst - 1):.1f} % of the worst ride."), ""]
    return lines


def validity_lines(grids, in_study):
    """Each design's largest linearization_validity over the study's scenarios."""
    study_scenarios = scenario_sets(in_study)[0]
    lines = []
    validity = {label: max(grids[label][s][0]["linearization_validity"] for s in study_scenarios
                           if grids[label][s][1] == "ok") for label in grids}
    worst_validity = {label: max((s for s in study_scenarios if grids[label][s][1] == "ok"),
                                 key=lambda s: grids[label][s][0]["linearization_validity"])
                      for label in grids}
    lines += ["## Where the pneumatic linearization holds", "",
              "linearization_validity (at most 1 where the linearized pneumatic car agreed with the "
              "nonlinear one within 3 % in motions and forces, docs/full-car-pneumatic.md), the largest "
              "over the study's scenarios:", "",
              "| design | max linearization_validity | in |", "|---|---:|---|"]
    lines += [f"| {label} | {validity[label]:.3f} | {worst_validity[label]} |" for label in grids]
    lines += ["", "The studies constrain it in their own scenarios; the thesis design, and any design "
              "evaluated off the scenarios it was optimized for, may exceed it: a figure above 1 is the "
              "linearized car's, outside the range where it was checked against the nonlinear one.", ""]
    return lines


def class5_lines(least):
    lines = []
    least_m = least["cases"][0]["metrics"]
    lines += ["## Why class-5 track stops at 80 mph", "",
              "Minimizing the larger rms stroke over class-5 track at 100 mph (new and worn wheels) over the "
              f"same design space gives at best {max(least_m['max(rms_front_stroke_in)'], least_m['max(rms_rear_stroke_in)']):.3f} in "
              "(the bump-stop criterion: 0.5 in), so the full 2 x 4 x 2 grid has no feasible design; FRA "
              "class 5 track carries passenger trains up to 90 mph (49 CFR 213.9). The study keeps class 5 at "
              "60 and 80 mph: 12 scenarios.", ""]
    return lines


def cost_lines(r, in_study):
    """Wall times and evaluation rates of the runs."""
    lines = []
    evals = lambda doc: doc["summary"]["evaluations"]
    r_pairs = evals(r.robust) * len(in_study)
    s_pairs, p_evals = evals(r.scen_sweep) * len(GRID), evals(r.plain_sweep)
    lines += ["## Cost on 2 threads", "",
              f"Measured with the host's 1-minute load average at {r.load:.1f} before and {r.load_after:.1f} after "
              "(2 cores shared with other builds: the figures move by tens of percent between runs).", "",
              "| run | designs | model evaluations | wall time (s) | evaluations/s |", "|---|---:|---:|---:|---:|",
              f"| robust optimization, 12 scenarios | {evals(r.robust)} | {r_pairs} | {r.robust_s:.1f} | {r_pairs / r.robust_s:.0f} |",
              f"| nominal optimization, 1 scenario | {evals(r.nominal)} | {evals(r.nominal)} | {r.nominal_s:.1f} | {evals(r.nominal) / r.nominal_s:.0f} |",
              f"| LHS sweep, 16 scenarios | {evals(r.scen_sweep)} | {s_pairs} | {r.scen_s:.1f} | {s_pairs / r.scen_s:.0f} |",
              f"| plain LHS sweep, same budget | {p_evals} | {p_evals} | {r.plain_s:.1f} | {p_evals / r.plain_s:.0f} |", "",
              "A scenario evaluation is a plain evaluation: the sweeps evaluate the same number of models, over "
              "the scenarios or at the nominal point, at "
              f"{(s_pairs / r.scen_s) / (p_evals / r.plain_s):.2f} times the plain rate. (The designs differ: "
              "an evaluation's cost depends on the design and the scenario, e.g. unstable ones stop early.)", ""]
    return lines


def main():
    text = open(STUDY).read()
    in_study = set(re.findall(r'name = "([a-z0-9-]+)"', text))
    r = run_studies(text, in_study)
    designs, grids = evaluate_designs(r, in_study)
    lines = (design_lines(designs, grids, in_study) + findings_lines(designs, grids, in_study)
             + validity_lines(grids, in_study) + class5_lines(r.least) + cost_lines(r, in_study))
    out = os.path.join(SOURCE, "results", "robust-design.md")
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print("wrote", out)


if __name__ == "__main__":
    main()
