"""Shared fixtures: the CLI built beside the package, the source tree, a model."""
import json
import math
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("RAILOPT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("RAILOPT_CLI", os.path.join(SOURCE_DIR, "build", "railopt"))


def study(name):
    return os.path.join(SOURCE_DIR, "studies", name)


def cli(*args, check=True):
    """Runs the railopt CLI; returns (exit code, stdout)."""
    done = subprocess.run([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"railopt {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done.returncode, done.stdout


def cli_json(*args):
    return json.loads(cli(*args, "--json")[1])


def nan_as_none(value):
    """`value` with each NaN (an absent metric in Python) as None (as JSON has it), nested."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: nan_as_none(v) for k, v in value.items()}
    if isinstance(value, list):
        return [nan_as_none(v) for v in value]
    return value


# The local controller's two gains as a design study's variables, over
# studies/vehicle.toml with the critical-speed search off (a fast evaluation).
GAIN_STUDY = """[study]
kind = "{kind}"
model = "{model}"
set = {{ "control.law" = "local", "solver.compute_critical_speed" = false }}

[[variables]]
key = "control.cv"
lower = 0.0
upper = 30000.0
{cv_levels}
[[variables]]
key = "control.ca"
lower = 0.0
upper = 3000.0
{ca_levels}
"""


def write_gain_study(directory, kind, rest, levels=None):
    """A design study of the two gains in DIRECTORY/KIND.toml; `rest` adds its tables."""
    text = GAIN_STUDY.format(kind=kind, model=study("vehicle.toml"),
                             cv_levels=f"levels = {levels[0]}" if levels else "",
                             ca_levels=f"levels = {levels[1]}" if levels else "")
    path = directory / f"{kind}.toml"
    path.write_text(text + rest)
    return str(path)


@pytest.fixture(scope="session")
def vehicle():
    import railopt
    return railopt.Model(study("vehicle.toml"), sets=["control.law=local"])
