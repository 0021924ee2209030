#!/usr/bin/env python3
"""railopt's vehicle model driven by scipy.optimize instead of railopt's own optimizer.

The problem is the one studies/optimize-gains.toml states (section 3.4c): the
local controller's gains (Cv, Ca) with ideal actuators at 100 mph on class 6
track, minimizing the front passenger's rms lateral acceleration under the
bump-stop criterion, rms secondary stroke at most 0.5 in front and rear.

SciPy's SLSQP searches the unit box of the two gains from a few seeded starts;
railopt evaluates each design (railopt.Model.evaluate). With --compare the
script also runs the optimize-gains study itself (railopt.run_study) and exits
1 unless both optima agree within 1 % (objective and each gain's share of its
range).

    PYTHONPATH=build/python python3 examples/python/optuna_or_scipy.py --compare
"""
import argparse
import os
import sys

import numpy as np
from scipy.optimize import minimize

import railopt

HERE = os.path.dirname(os.path.abspath(__file__))
STUDIES = os.path.join(HERE, "..", "..", "studies")
# As studies/optimize-gains.toml sets them.
SETS = ["control.law=local", "actuator.dynamics=ideal", "solver.compute_critical_speed=false"]
KEYS = ["control.cv", "control.ca"]
UPPER = np.array([30000.0, 3000.0])  # lb-s/ft, lb-s^2/ft; the lower bounds are 0
OBJECTIVE_SCALE = 0.05               # g, the study's objective scale
STROKE_LIMIT_IN = 0.5


class GainProblem:
    """The study's objective and constraints over the unit box, each design evaluated once."""

    def __init__(self, model):
        self.model = model
        self.cache = {}

    def metrics(self, x):
        key = tuple(np.clip(x, 0.0, 1.0))
        if key not in self.cache:
            result = self.model.evaluate(dict(zip(KEYS, np.array(key) * UPPER)))
            # A design that fails (an unstable closed loop) is infinitely bad.
            self.cache[key] = result.metrics if result.ok else None
        return self.cache[key]

    def objective(self, x):
        m = self.metrics(x)
        return m["rms_front_accel_g"] / OBJECTIVE_SCALE if m else 1e3

    def stroke_margins(self, x):
        m = self.metrics(x)
        if not m:
            return np.array([-1.0, -1.0])
        return STROKE_LIMIT_IN - np.array([m["rms_rear_stroke_in"], m["rms_front_stroke_in"]])


def scipy_optimum(starts=6, seed=1):
    problem = GainProblem(railopt.Model(os.path.join(STUDIES, "vehicle.toml"), sets=SETS))
    rng = np.random.default_rng(seed)
    best = None
    for start in rng.uniform(0.0, 1.0, size=(starts, 2)):
        found = minimize(problem.objective, start, method="SLSQP", bounds=[(0.0, 1.0)] * 2,
                         constraints=[{"type": "ineq", "fun": problem.stroke_margins}],
                         options={"ftol": 1e-10, "maxiter": 200, "eps": 1e-6})
        feasible = np.all(problem.stroke_margins(found.x) >= -1e-6)
        if feasible and (best is None or found.fun < best.fun):
            best = found
    if best is None:
        raise SystemExit("scipy found no feasible design")
    return best.x * UPPER, best.fun * OBJECTIVE_SCALE, len(problem.cache)


def railopt_optimum(out):
    railopt.run_study(os.path.join(STUDIES, "optimize-gains.toml"), out=out, overwrite=True)
    cases = railopt.read_cases(out, where="status = 'ok'", frame=False)
    feasible = [c for c in cases if all(g <= 1e-6 for g in c["constraints"])]
    best = min(feasible, key=lambda c: c["objective"])
    gains = np.array([best["inputs"][key] for key in KEYS])
    return gains, best["metrics"]["rms_front_accel_g"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--compare", action="store_true",
                        help="also run studies/optimize-gains.toml and require 1 %% agreement")
    parser.add_argument("--out", default="runs/optimize-gains-for-scipy",
                        help="the study folder --compare records into")
    args = parser.parse_args()
    gains, accel, evaluations = scipy_optimum()
    print(f"scipy SLSQP:  Cv {gains[0]:8.1f} lb-s/ft  Ca {gains[1]:7.1f} lb-s^2/ft  "
          f"rms front accel {accel:.5f} g  ({evaluations} evaluations)")
    if not args.compare:
        return 0
    study_gains, study_accel = railopt_optimum(args.out)
    print(f"optimize-gains: Cv {study_gains[0]:8.1f} lb-s/ft  Ca {study_gains[1]:7.1f} lb-s^2/ft  "
          f"rms front accel {study_accel:.5f} g")
    accel_pct = 100.0 * abs(accel - study_accel) / study_accel
    gains_pct = 100.0 * np.abs(gains - study_gains) / UPPER
    print(f"difference: objective {accel_pct:.3f} %, gains {gains_pct[0]:.3f} % and "
          f"{gains_pct[1]:.3f} % of their ranges")
    return 0 if accel_pct <= 1.0 and np.all(gains_pct <= 1.0) else 1


if __name__ == "__main__":
    sys.exit(main())
