"""Sobol indices of the thesis car: railopt's sensitivity study against OpenTURNS.

OpenTURNS (Debian's python3-openturns) draws its own Saltelli design of the same
inputs, evaluates it through railopt.Model.evaluate_batch, and estimates the
indices with its own code (SaltelliSensitivityAlgorithm for the first-order
indices, JansenSensitivityAlgorithm for the total ones, bootstrap intervals per
metric). The two are independent random estimates of the same indices: they
agree when their 95 % intervals overlap, index by index.
"""
import numpy as np
import pytest

import railopt
from conftest import study

ot = pytest.importorskip("openturns")

N = 2048  # base samples on each side: N (k + 2) = 10 240 evaluations, ~3 s on 2 threads
KEYS = ["vehicle.conicity", "vehicle.ksy", "vehicle.csy"]
METRICS = ["rms_front_accel_g", "rms_rear_stroke_in"]
SETS = {"control.law": "passive", "solver.compute_critical_speed": False}

STUDY = """[study]
kind = "sensitivity"
model = "{model}"
set = {{ "control.law" = "passive", "solver.compute_critical_speed" = false }}

[[inputs]]
key = "vehicle.conicity"
distribution = "uniform"
lower = 0.03
upper = 0.07

[[inputs]]
key = "vehicle.ksy"
distribution = "normal"
mean = 15000.0
std = 1500.0

[[inputs]]
key = "vehicle.csy"
distribution = "lognormal"
mean = 1200.0
std = 200.0

[sensitivity]
method = "sobol"
samples = {samples}
seed = 5
bootstrap = 500
metrics = {metrics}
"""


def openturns_indices(metric_column, X, Y):
    """First-order (Saltelli) and total (Jansen) indices with their bootstrap intervals."""
    y = ot.Sample(Y[:, [metric_column]])
    first = ot.SaltelliSensitivityAlgorithm(X, y, N)
    total = ot.JansenSensitivityAlgorithm(X, y, N)
    for algorithm in (first, total):
        algorithm.setBootstrapSize(500)
        algorithm.setConfidenceLevel(0.95)
    s, st = first.getFirstOrderIndices(), total.getTotalOrderIndices()
    s_ci, st_ci = first.getFirstOrderIndicesInterval(), total.getTotalOrderIndicesInterval()
    return [{"first": s[i], "first_ci": [s_ci.getLowerBound()[i], s_ci.getUpperBound()[i]],
             "total": st[i], "total_ci": [st_ci.getLowerBound()[i], st_ci.getUpperBound()[i]]}
            for i in range(len(KEYS))]


def overlap(a, a_ci, b, b_ci):
    """Whether two estimates lie within the sum of their intervals' half widths."""
    return abs(a - b) <= (a_ci[1] - a_ci[0]) / 2 + (b_ci[1] - b_ci[0]) / 2


def test_sobol_indices_agree_with_openturns_within_their_intervals(tmp_path):
    path = tmp_path / "sensitivity.toml"
    path.write_text(STUDY.format(model=study("vehicle.toml"), samples=N,
                                 metrics=str(METRICS).replace("'", '"')))
    summary = railopt.run_study(str(path), threads=2)
    assert summary["exit_code"] == 0 and summary["failed_evaluations"] == 0

    model = railopt.Model(study("vehicle.toml"),
                          sets=[f"{k}={str(v).lower()}" for k, v in SETS.items()])
    lognormal = ot.LogNormalMuSigma(1200.0, 200.0, 0.0).getDistribution()
    inputs = ot.ComposedDistribution([ot.Uniform(0.03, 0.07), ot.Normal(15000.0, 1500.0), lognormal])
    ot.RandomGenerator.SetSeed(7)
    X = ot.SobolIndicesExperiment(inputs, N).generate()
    Y = model.evaluate_batch(np.array(X), keys=KEYS, metrics=METRICS, threads=2)
    assert np.all(np.isfinite(Y))

    for column, metric in enumerate(METRICS):
        theirs = openturns_indices(column, X, Y)
        ours = summary["indices"][metric]
        for key, their in zip(KEYS, theirs):
            our = ours[key]
            for index in ("first", "total"):
                # The figures docs/sensitivity.md quotes (pytest -s shows them).
                print(f"{metric} {key} {index}: railopt {our[index]:.4f} {np.round(our[index + '_ci'], 4)}"
                      f" OpenTURNS {their[index]:.4f} {np.round(their[index + '_ci'], 4)}")
                assert overlap(our[index], our[index + "_ci"], their[index], their[index + "_ci"]), (
                    metric, key, index, our, their)
        # The same input dominates for both.
        assert max(KEYS, key=lambda k: ours[k]["total"]) == \
            KEYS[int(np.argmax([t["total"] for t in theirs]))]
