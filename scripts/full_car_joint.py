"""The joint study of scripts/full-car-pneumatic.py: studies/pareto-full-car-pneumatic.toml
(and its -air companion) run for the airspring and the cylinder at the study's 1.5 in
clearance and at 2.0 in, with the main job's short budget or the study's own, and its
verified fronts written up as markdown lines (results/full-car-pneumatic.md)."""
import collections
import json
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "railopt")
STUDY = "pareto-full-car-pneumatic"
KINDS = ("airspring", "cylinder")
# The clearance at which both actuators have a front that meets every designer's limit
# (results/verified-fronts.md); the study's own is the thesis's 1.5 in.
WIDE_CLEARANCE_IN = 2.0
# The main job's budget: the study's search, verification and refinement, shortened so that
# the script stays within about 15 minutes on two shared cores. `--full` runs the study's own.
SHORT_BUDGET = {("optimizer", "population"): 48, ("optimizer", "max_evaluations"): 4000,
                ("verify", "refine_rounds"): 1,
                ("verify", "refine_evaluations"): 2000}
MAX_FAILURE_ROWS = 25
WD = "iso2631_wd_rms_front_m_s2"
HP = "compressor_power_hp"


def study_with_budget(name, budget):
    """The study file NAME with `budget` ({(section, key): value}, or None: the study's own) as
    `--set SECTION.KEY=VALUE` overrides of its own tables (docs/cli.md, "--set")."""
    path = os.path.join(ROOT, "studies", name + ".toml")
    sets = ["%s.%s=%s" % (section, key, json.dumps(value))
            for (section, key), value in (budget or {}).items()]
    return path, sets


def run_study(study, out, *sets):
    """`railopt run STUDY --out OUT` of a study_with_budget(): its JSON document, with the run's
    wall time."""
    study_file, budget_sets = study
    args = [EXE, "run", study_file, "--out", out, "--overwrite", "--quiet", "--threads", "2"]
    for s in budget_sets + list(sets):
        args += ["--set", s]
    start = time.monotonic()
    done = subprocess.run(args, capture_output=True, text=True)
    name = os.path.splitext(os.path.basename(study_file))[0]
    doc_path = os.path.join(out, name + ".json")
    if done.returncode not in (0, 1) or not os.path.exists(doc_path):
        sys.exit("study failed (%d): %s\n%s" % (done.returncode, " ".join(args), done.stderr))
    subprocess.run([EXE, "report", out], capture_output=True, text=True, check=False)
    doc = json.load(open(doc_path))
    doc["script_wall_s"] = time.monotonic() - start
    return doc


def railopt_value(blob, index):
    """Value `index` of a case database's blob of little-endian doubles, None for an absent
    metric (NaN): the SQL function the view case_values reads with (docs/recorder.md)."""
    if blob is None or index < 0 or 8 * index + 8 > len(blob):
        return None
    value = struct.unpack_from("<d", blob, 8 * index)[0]
    return None if value != value else value


def evaluated_cases(out, columns):
    """Every successful search evaluation of the study in OUT, as dicts of `columns`."""
    db = sqlite3.connect(os.path.join(out, "cases.sqlite"))
    db.create_function("railopt_value", 2, railopt_value, deterministic=True)
    quoted = ", ".join('"%s"' % c for c in columns)
    rows = db.execute("SELECT %s FROM case_values WHERE status = 'ok'" % quoted).fetchall()
    db.close()
    return [dict(zip(columns, r)) for r in rows]


LIMIT_NAMES = {"bumpstop_contact_rate_per_min": "contacts", "travel_limit_crossing_rate_per_min":
               "travel", "peak_stroke_clearance_ratio": "peak", "min_chamber_pressure_margin_psi":
               "pressure", "linearization_validity": "validity", "actuator_gain_margin_db":
               "gain margin", "actuator_phase_margin_deg": "phase margin"}


def broken(case, constraints, skip=()):
    """The constraint metrics of `constraints` that `case` breaks (a missing value breaks)."""
    out = []
    for c in constraints:
        v = case.get(c["metric"])
        if c["metric"] in skip:
            continue
        if v is None or ("max" in c and v > c["max"]) or ("min" in c and v < c["min"]):
            out.append(c["metric"])
    return out


def meets(case, constraints, skip=()):
    return not broken(case, constraints, skip)


# Free air is the supply's mass flow as a volume at 14.7 psia and 530 degR: the time-domain car
# reports the flow, so its free air is the claim scaled by the flow's time/claim ratio.
FLOW_PROPORTIONAL = ("free_air_cfm_per_car", "free_air_supply_fraction")


def figure(v, metric):
    """A verified design's time-domain figure of `metric`, else its search claim."""
    t, claim = v.get("time_metrics") or {}, v["search_metrics"]
    if metric in t:
        return t[metric]
    if metric in FLOW_PROPORTIONAL and "avg_flow_lbm_s" in t:
        return claim[metric] * t["avg_flow_lbm_s"] / claim["avg_flow_lbm_s"]
    return claim.get(metric)


def over_ideal(v, metric=WD):
    """Pneumatic over ideal on the same track seeds (the paired verify run)."""
    return v["verify_metrics"][metric] / v["paired"]["verify_metrics"][metric]


def verified_front(verification):
    seen, front = set(), []
    for v in verification.get("verified", []):
        key = tuple(v["point"])
        if v.get("on_verified_front") and key not in seen:
            seen.add(key)
            front.append(v)
    return sorted(front, key=lambda v: figure(v, HP))


def knee_of(front):
    """The least sum of the objectives normalized to [0, 1] over the front (optim::KneeIndex)."""
    lo = {o: min(figure(v, o) for v in front) for o in (WD, HP)}
    hi = {o: max(figure(v, o) for v in front) for o in (WD, HP)}
    return min(front, key=lambda v: sum((figure(v, o) - lo[o]) / ((hi[o] - lo[o]) or 1)
                                        for o in (WD, HP)))


def budget_text(budget, study):
    if budget is None:
        return "the study's own budget (`--full`)"
    return "the main job's short budget (the study's own in brackets): " + ", ".join(
        "`%s.%s` = %s (%s)" % (s, k, v, study[s][k]) for (s, k), v in budget.items())


CLEARANCE_LIMITS = ("bumpstop_contact_rate_per_min", "peak_stroke_clearance_ratio")


def at_study_clearance(lines, kind, study_file, tmp, constraints, walls):
    """The study as written (1.5 in): its front is empty; the least contact rate and peak
    stroke it found, over every evaluation and over those meeting the other limits."""
    out = os.path.join(tmp, kind + "-1.5in")
    doc = run_study(study_file, out, "actuator.kind=%s" % kind)
    walls.append(("%s, 1.5 in" % kind, doc["script_wall_s"]))
    s, ver = doc["summary"], doc.get("verification") or {}
    cols = [c["metric"] for c in constraints] + ["rms_front_stroke_in", "rms_rear_stroke_in"]
    cases = evaluated_cases(out, cols)
    rate, peak = CLEARANCE_LIMITS
    best = min(cases, key=lambda c: c[rate])
    others = [c for c in cases if meets(c, constraints, skip=CLEARANCE_LIMITS)]
    lines.append("| %s | %d | %s | %.3g (rms strokes %.3f, %.3f in) | %.3g | %s | %s | %.0f |" % (
        kind, s["evaluations"],
        "none feasible" if s["termination"] == "no-feasible-point" else s["front_size"],
        best[rate], best["rms_front_stroke_in"], best["rms_rear_stroke_in"],
        min(c[peak] for c in cases),
        "%d designs, least rate %.3g" % (len(others), min(c[rate] for c in others))
        if others else "none", (ver.get("refinement") or {}).get("termination") or "-",
        doc["script_wall_s"]))
    return best[rate]


def verified_table(lines, kind, doc):
    ver = doc["verification"]
    front = verified_front(ver)
    entries = ver.get("verified", [])
    failed = [v for v in entries if not v["passed"]]
    ref = ver.get("refinement") or {}
    s = doc["summary"]
    lines += ["### %s, %.1f in clearance" % (kind.capitalize(), WIDE_CLEARANCE_IN), "",
              "%d search evaluations over %d refinement round(s) (termination: %s), %d "
              "verify-model evaluations; %d of %d verified designs pass; verified front of %d "
              "designs, verified hypervolume %.4g (the last search front's linear claim: %.4g); "
              "%.0f s wall. Files: results/full-car-pneumatic/%s/ (report.html regenerated, "
              "not committed)." % (
                  s["evaluations"], ref.get("rounds_run", 0), ref.get("termination", "-"),
                  ref.get("verify_evaluations", ver.get("evaluated", 0)),
                  sum(v["passed"] for v in entries), len(entries), len(front),
                  ver.get("verified_hypervolume") or 0, s["hypervolume"], doc["script_wall_s"],
                  kind), ""]
    if not front:
        lines += ["No verified design passes.", ""]
        return front
    k = knee_of(front)
    step = max(1, len(front) // 12)
    lines += ["The verified front by power (every %s design, and the knee): time-domain figures "
              "on %.2f min of track per design; `claim` is the search's (linearized, in a "
              "refinement round corrected) figure; `/ ideal` the ride over the ideal actuator's "
              "on the same track seeds." % (ordinal(step), front[0]["verified_duration_min"]), "",
              "| Wd front, m/s^2 (claim) | / ideal | compressor, hp/car (claim) | flow, lbm/s "
              "per truck | free air, cfm/car | peak stroke, in | contacts/min | C_v | C_a | k_f "
              "| valve, in^2 | valve, Hz | dead vol., in^3 | travel, in | round |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows = front[::step] + ([k] if k not in front[::step] else [])
    for v in sorted(rows, key=lambda v: figure(v, HP)):
        i, t = v["inputs"], v["time_metrics"]
        peak = max(t.get("peak_front_stroke_in", 0), t.get("peak_rear_stroke_in", 0))
        lines.append("| %.4f (%.4f)%s | %.3f | %.2f (%.2f) | %.4f | %.1f | %.2f | %.2g | %.0f "
                     "| %.0f | %.2g | %.3f | %.1f | %.1f | %.2f | %d |" % (
                         figure(v, WD), v["search_metrics"][WD], " knee" if v is k else "",
                         over_ideal(v), figure(v, HP), v["search_metrics"][HP],
                         figure(v, "avg_flow_lbm_s"), figure(v, "free_air_cfm_per_car"), peak,
                         v["contact_rate_per_min"] or 0, i["control.cv"], i["control.ca"],
                         i["actuator.kf"], i["valve.max_area"], i["valve.bandwidth_hz"],
                         i["actuator.dead_volume"], i["actuator.travel_in"], v["round"]))
    lines.append("")
    if failed:
        rules = collections.Counter(r for v in failed for r in v.get("failures", []))
        lines += ["Designs that fail in the time domain: %d (%s)%s:" % (
            len(failed), ", ".join("%s %d" % kv for kv in sorted(rules.items())),
            "" if len(failed) <= MAX_FAILURE_ROWS else "; the first %d" % MAX_FAILURE_ROWS),
                  "", "| round | role | claim: Wd, hp | failure |", "|---|---|---|---|"]
        for v in failed[:MAX_FAILURE_ROWS]:
            lines.append("| %d | %s | %.4f, %.2f | %s |" % (
                v["round"], v["role"], v["search_metrics"][WD], v["search_metrics"][HP],
                (v.get("failure_reason") or "").replace("|", "/")))
        lines.append("")
    else:
        lines += ["No verified design fails.", ""]
    return front


def ordinal(n):
    return "%d%s" % (n, "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(
        n % 10, "th"))


def span(values, fmt_="%.3g"):
    return (fmt_ + "-" + fmt_) % (min(values), max(values))


def at_bounds(front, variables):
    """Variables held at a bound of the box (within 2 % of it) by at least half the front."""
    out = []
    for var in variables:
        for side in ("lower", "upper"):
            near = [v for v in front if abs(v["inputs"][var["key"]] - var[side])
                    <= 0.02 * abs(var[side])]
            if 2 * len(near) >= len(front):
                out.append("`%s` at its %s bound %g (%d of %d designs)" % (
                    var["key"], side, var[side], len(near), len(front)))
    return out


def conclusions(lines, fronts, air, variables):
    """The thesis's conclusions restated on the verified fronts."""
    lines += ["## The thesis's conclusions on the verified fronts (%.1f in clearance)"
              % WIDE_CLEARANCE_IN, "",
              "Over each verified front, time-domain figures (free air: the search's figure "
              "scaled by the time-domain flow; dead volume: the design's, plus the line's):", "",
              "| actuator | designs | ride over ideal | within 10 % of ideal: designs, the "
              "cheapest | Wd front, m/s^2 | flow, lbm/s per truck | compressor, hp/car "
              "| free air, cfm/car | dead volume + 10 in^3 line, in^3 |",
              "|---|---|---|---|---|---|---|---|---|"]
    for kind, front in fronts.items():
        if not front:
            lines.append("| %s | 0 | | | | | | | |" % kind)
            continue
        gaps = [100 * (over_ideal(v) - 1) for v in front]
        near = [v for v in front if over_ideal(v) <= 1.1]
        cheap = min(near, key=lambda v: figure(v, HP)) if near else None
        lines.append("| %s | %d | %+.1f to %+.1f %% | %s | %s | %s | %s | %s | %s |" % (
            kind, len(front), min(gaps), max(gaps),
            "%d: %.1f hp, Wd %.3f, %.0f cfm" % (len(near), figure(cheap, HP), figure(cheap, WD),
                                                figure(cheap, "free_air_cfm_per_car"))
            if cheap else "none", span([figure(v, WD) for v in front], "%.3f"),
            span([figure(v, "avg_flow_lbm_s") for v in front], "%.4f"),
            span([figure(v, HP) for v in front], "%.1f"),
            span([figure(v, "free_air_cfm_per_car") for v in front], "%.0f"),
            span([v["inputs"]["actuator.dead_volume"] + 10.0 for v in front], "%.1f")))
    lines.append("")
    for kind, front in fronts.items():
        at = at_bounds(front, variables)
        if at:
            lines.append("- %s: the verified front sits at the box's bound in %s." % (
                kind, "; ".join(at)))
    lines.append("")
    cyl, air_ = fronts.get("cylinder") or [], fronts.get("airspring") or []
    if cyl and air_:
        lines += ["**Cylinder against airspring at equal verified ride** (both with section "
                  "5.5's 10 in^3 line volume per chamber): the least time-domain power on each "
                  "verified front among designs that ride at least as well as Wd r.", "",
                  "| Wd r, m/s^2 | airspring, hp/car | cylinder, hp/car | cylinder / airspring |",
                  "|---|---|---|---|"]
        rides = sorted(figure(v, WD) for v in air_)
        for r in sorted({rides[0], rides[len(rides) // 2], rides[-1]}):
            least = lambda f: min((figure(v, HP) for v in f if figure(v, WD) <= r), default=None)
            a, c = least(air_), least(cyl)
            lines.append("| %.3f | %.2f | %s | %s |" % (
                r, a, "%.2f" % c if c is not None else "none",
                "%.2f" % (c / a) if c is not None else "-"))
        if max(figure(v, WD) for v in cyl) < rides[0]:
            lines += ["", "Every verified cylinder design rides better than the best verified "
                      "airspring design, so at every airspring ride the cheapest cylinder "
                      "design answers."]
        lines += ["", "The cylinder's best verified ride is Wd %.3f m/s^2 at %.1f hp; the "
                  "airspring's best is %.3f m/s^2 at %.1f hp." % (
                      figure(min(cyl, key=lambda v: figure(v, WD)), WD),
                      figure(min(cyl, key=lambda v: figure(v, WD)), HP),
                      figure(min(air_, key=lambda v: figure(v, WD)), WD),
                      figure(min(air_, key=lambda v: figure(v, WD)), HP)), ""]
    lines += ["**What the available air buys** (`supply.available_cfm_per_car` = 25, section "
              "5.5's 13-25 cfm; studies/pareto-full-car-pneumatic-air.toml adds "
              "`free_air_supply_fraction` <= 1 to the joint study, run here at %.1f in):" %
              WIDE_CLEARANCE_IN, ""]
    for kind, a in air.items():
        front = fronts.get(kind) or []
        frac = min((figure(v, "free_air_supply_fraction") for v in front), default=None)
        lines.append("- %s: the air study's front holds %d designs (%s); the least free air "
                     "of a design meeting every other limit is %s cfm per car; the verified "
                     "front's least `free_air_supply_fraction` is %s." % (
                         kind, a["front"], a["termination"],
                         "%.0f" % a["least_cfm"] if a["least_cfm"] is not None else "-",
                         "%.2f" % frac if frac is not None else "-"))
    if not any(a["front"] for a in air.values()):
        lines.append("- At 25 cfm per car neither actuator has a design that meets the "
                     "designer's limits: the air a train has buys none of these designs; the "
                     "least air they need is the figure above.")
    lines.append("")


def air_study(kind, budget, study, tmp, walls):
    out = os.path.join(tmp, kind + "-air")
    doc = run_study(study_with_budget(STUDY + "-air", budget), out, "actuator.kind=%s" % kind,
                    "bumpstop.clearance=%g" % WIDE_CLEARANCE_IN)
    walls.append(("%s air, %.1f in" % (kind, WIDE_CLEARANCE_IN), doc["script_wall_s"]))
    cols = [c["metric"] for c in study["constraints"]] + ["free_air_cfm_per_car"]
    fit = [c for c in evaluated_cases(out, cols) if meets(c, study["constraints"])]
    ver = doc.get("verification") or {}
    return {"front": len(verified_front(ver)) if ver.get("verified") else 0,
            "termination": (ver.get("refinement") or {}).get("termination") or ver.get("note")
            or doc["summary"]["termination"],
            "least_cfm": min((c["free_air_cfm_per_car"] for c in fit), default=None)}


def joint(lines, budget):
    """The joint study at 1.5 in (empty front) and at 2.0 in (verified fronts), and the air."""
    study = tomllib.load(open(os.path.join(ROOT, "studies", STUDY + ".toml"), "rb"))
    tmp = tempfile.mkdtemp(prefix="full-car-pneumatic-")
    study_file = study_with_budget(STUDY, budget)
    walls = []
    lines += ["## Joint design study (studies/%s.toml)" % STUDY, "",
              "The study's search, designer's limits (contact rate <= 0.1/min, travel-limit "
              "crossings <= 1/h, peak stroke within the clearance, pressure margin > 0, "
              "linearization validity, loop margins 6 dB and 45 deg; docs/full-car-pneumatic.md), "
              "sensor chain (100 Hz filter, 500 Hz sampling, 1 ms delay, contact patch) and "
              "verification of every front design on `vehicle-time` with paired seeds and "
              "refinement (docs/optimization.md, \"[verify]\"), run here with %s. The full study "
              "is `railopt run studies/%s.toml --set actuator.kind=KIND` (about 12-20 min per "
              "actuator on two cores); `python3 scripts/full-car-pneumatic.py --full` runs it "
              "here." % (budget_text(budget, study), STUDY), ""]
    caveat_at = len(lines)
    lines += ["### At the study's 1.5 in clearance: no feasible front", "",
              "| actuator | evaluations | front | least contact rate found, 1/min | least peak "
              "stroke / clearance | designs meeting the limits not tied to the clearance "
              "| refinement | wall, s |",
              "|---|---|---|---|---|---|---|---|"]
    least = {kind: at_study_clearance(lines, kind, study_file, tmp, study["constraints"], walls)
             for kind in KINDS}
    lines += ["", "No design the search found keeps Rice's bump-stop contact rate at 1.5 in "
              "under the limit of 0.1 a minute on class 6 track at 100 mph (least found: %s), "
              "nor Davenport's expected largest stroke of 10 minutes inside the clearance: the "
              "front is empty, nothing is verified and the refinement stops at once: the limits "
              "tied to the clearance are the ones no design meets. (\"Limits not tied to the "
              "clearance\": travel-limit crossings, pressure margin, linearization validity and "
              "loop margins.) The verified fronts below are at %.1f in "
              "(`--set bumpstop.clearance=%g`)." % (
                  ", ".join("%s %.3g/min" % kv for kv in least.items()), WIDE_CLEARANCE_IN,
                  WIDE_CLEARANCE_IN), ""]
    fronts, docs = {}, {}
    for kind in KINDS:
        out = os.path.join(ROOT, "results", "full-car-pneumatic", kind)
        docs[kind] = run_study(study_file, out, "actuator.kind=%s" % kind,
                               "bumpstop.clearance=%g" % WIDE_CLEARANCE_IN)
        walls.append(("%s, %.1f in" % (kind, WIDE_CLEARANCE_IN), docs[kind]["script_wall_s"]))
        fronts[kind] = verified_table(lines, kind, docs[kind])
    track_min = min(v["verified_duration_min"] for d in docs.values()
                    for v in d["verification"].get("verified", [])) if any(fronts.values()) else 0
    lines[caveat_at:caveat_at] = [
        "Each verified design ran on %.2f min of track (`verify.duration_min` rounded up to "
        "whole track records), where %s. The study's own budget at %.1f in is measured in "
        "results/verified-fronts.md." % (
            track_min, "a design fails on contacts only on evidence that its rate exceeds the "
            "limit of 0.1 a minute (a Poisson test of the count, and Rice's rate on the run's "
            "own stroke moments less 1.645 standard errors: docs/optimization.md, \"Pass or "
            "fail\"); results/fresh-verification.md checks the fronts again on 20 new minutes",
            WIDE_CLEARANCE_IN) + ("" if budget is None else " The short budget's fronts are "
                                  "coarser (fewer designs) and less settled."), ""]
    air = {kind: air_study(kind, budget, study, tmp, walls) for kind in KINDS}
    conclusions(lines, fronts, air, study["variables"])
    shutil.rmtree(tmp, ignore_errors=True)
    return fronts, study, walls
