"""railopt.Model: the Python results are the CLI's, bit for bit."""
import math

import numpy as np
import pytest

import railopt
from conftest import cli, cli_json, study

DESIGN = {"control.cv": 9000.0, "control.ca": 400.0}


def same_number(a, b):
    return (a is None and math.isnan(b)) or a == b


def same_metrics(a, b):
    """Equal, an absent metric (NaN) equal to an absent one."""
    return list(a) == list(b) and all(
        a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])) for k in a)


def test_evaluate_equals_the_cli_run_of_the_same_design(vehicle):
    result = vehicle.evaluate(DESIGN)
    document = cli_json("run", study("vehicle.toml"), "--set", "control.law=local",
                        "--set", "control.cv=9000", "--set", "control.ca=400")
    case = document["cases"][0]
    assert result.status == case["status"] == "ok"
    assert list(result.metrics) == list(case["metrics"])
    for name, value in case["metrics"].items():
        assert same_number(value, result.metrics[name]), name
    assert result.inputs == case["inputs"]


def test_values_take_units_and_choices_as_set_does(vehicle):
    in_mph = vehicle.evaluate({**DESIGN, "operation.speed_mph": 80.0})
    with_unit = vehicle.evaluate({**DESIGN, "operation.speed_mph": "128.74752 km/h"})
    assert with_unit.metrics["rms_front_accel_g"] == pytest.approx(
        in_mph.metrics["rms_front_accel_g"], rel=1e-9)
    passive = vehicle.evaluate({"control.law": "passive"})
    assert passive.ok and passive.metrics["rms_front_accel_g"] != in_mph.metrics["rms_front_accel_g"]


def test_a_bad_key_raises_user_error_naming_it(vehicle):
    with pytest.raises(railopt.UserError, match="control.cvv"):
        vehicle.evaluate({"control.cvv": 1.0})
    with pytest.raises(railopt.UserError, match="control.cv"):
        vehicle.evaluate({"control.cv": "fast"})
    with pytest.raises(railopt.UserError, match="no-such.toml"):
        railopt.Model(study("no-such.toml"))
    assert issubclass(railopt.UserError, ValueError)


def test_a_failed_evaluation_is_a_status_not_an_exception(vehicle):
    # Far above the car's critical speed the passive car's hunting mode is unstable.
    result = vehicle.evaluate({"control.law": "passive", "operation.speed_mph": 400.0})
    assert result.status == "unstable" and not result.ok and result.reason


def test_one_designs_values_do_not_reach_the_next(vehicle):
    # The study is resolved once per Model; each design starts from it.
    alone = vehicle.evaluate({})
    vehicle.evaluate({"control.cv": 1000.0, "operation.speed_mph": 60.0})
    after = vehicle.evaluate({})
    assert after.inputs == alone.inputs
    assert same_metrics(after.metrics, alone.metrics)


def test_tables_are_numpy_structured_arrays(vehicle):
    result = vehicle.evaluate(DESIGN, tables=True)
    assert result.tables, "the vehicle model records its spectra when asked"
    for table in result.tables.values():
        assert isinstance(table, np.ndarray) and table.dtype.names
        assert len(table) > 10


def test_keys_are_the_cli_listing(vehicle):
    keys = vehicle.keys()
    listed = cli_json("keys", study("vehicle.toml"), "--set", "control.law=local")
    assert keys == listed["keys"]
    cv = next(k for k in keys if k["key"] == "control.cv")
    assert cv["unit"] == "lb-s/ft" and cv["value"] == 9000.0 and "vehicle.toml" in cv["source"]


def test_models_and_versions_are_the_clis():
    assert [m["name"] for m in railopt.models()] == [m["name"] for m in cli_json("models")["models"]]
    version_line = cli("--version")[1].strip()
    assert version_line == f"railopt {railopt.__version__} ({railopt.git_revision})"
    assert railopt.format_version == cli_json("models")["format_version"]
    assert railopt.Model("vehicle").name == "vehicle"
