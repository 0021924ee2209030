"""A metric the configuration does not compute is NaN in Python (null in the
CLI's JSON), and the configuration that computes it gives a number."""
import math

import pytest

import railopt
from conftest import cli_json, study, write_gain_study

ABSENT = ["critical_speed_mph", "actuator_bandwidth_hz", "avg_flow_lbm_s", "compressor_power_hp"]
IDEAL = ["control.law=local", "solver.compute_critical_speed=false"]
PNEUMATIC = ["control.law=local", "actuator.dynamics=pneumatic", "solver.compute_critical_speed=true"]


def test_evaluate_gives_nan_where_the_cli_gives_null():
    model = railopt.Model(study("vehicle.toml"), sets=IDEAL)
    result = model.evaluate({})
    assert result.ok
    document = cli_json("run", study("vehicle.toml"), *sum((["--set", s] for s in IDEAL), []))
    for name in ABSENT:
        assert math.isnan(result.metrics[name]), name
        assert document["cases"][0]["metrics"][name] is None, name
    assert result.metrics["rms_front_accel_g"] > 0.0
    batch = model.evaluate_batch([[9000.0]], ["control.cv"], metrics=ABSENT)
    assert all(math.isnan(v) for v in batch[0])


def test_the_configuration_that_computes_them_gives_numbers():
    result = railopt.Model(study("vehicle.toml"), sets=PNEUMATIC).evaluate({})
    assert result.ok, result.reason
    for name in ABSENT:
        assert math.isfinite(result.metrics[name]) and result.metrics[name] > 0.0, name


def test_recorded_cases_read_back_nan(tmp_path):
    path = write_gain_study(tmp_path, "sweep", "[sweep]\nmethod = \"grid\"\n", levels=(2, 2))
    summary = railopt.run_study(path, out=tmp_path / "s")
    assert summary["exit_code"] == 0
    cases = railopt.read_cases(tmp_path / "s", frame=False)
    assert len(cases) == 4
    for case in cases:
        assert case["status"] == "ok"
        assert math.isnan(case["metrics"]["critical_speed_mph"])
        assert case["metrics"]["rms_front_accel_g"] > 0.0
    document = railopt.run_study(path, out=tmp_path / "s2", full=True)
    assert math.isnan(document["cases"][0]["metrics"]["critical_speed_mph"])


def test_a_problem_on_a_metric_not_computed_is_refused(tmp_path):
    path = write_gain_study(tmp_path, "pareto",
                            "[objectives]\nmetrics = [\"rms_front_accel_g\", \"compressor_power_hp\"]\n")
    with pytest.raises(railopt.UserError, match="compressor_power_hp.*actuator.dynamics"):
        railopt.Problem(path)
