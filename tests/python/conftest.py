"""Shared fixtures: the CLI built beside the package, the source tree, a model."""
import json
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


@pytest.fixture(scope="session")
def vehicle():
    import railopt
    return railopt.Model(study("vehicle.toml"), sets=["control.law=local"])
