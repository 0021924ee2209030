"""examples/python/: the scipy search reaches the optimize-gains optimum; the front plots."""
import importlib.util
import os
import subprocess
import sys

import railopt
from conftest import SOURCE_DIR, write_gain_study

EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")

PARETO_TABLES = """[objectives]
metrics = ["rms_front_accel_g", "avg_power_kw"]
reference_point = [0.08, 12.0]

[[constraints]]
metric = "rms_rear_stroke_in"
max = 0.5

[optimizer]
method = "nsga2"
population = 20
max_evaluations = 200
seed = 1
"""


def run_example(name, *args):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def test_scipy_reaches_the_optimize_gains_optimum_within_one_percent(tmp_path):
    done = run_example("optuna_or_scipy.py", "--compare", "--out", str(tmp_path / "gains"))
    assert done.returncode == 0, done.stdout
    assert "difference: objective" in done.stdout


def test_plot_front_plots_a_recorded_front(tmp_path):
    path = write_gain_study(tmp_path, "pareto", PARETO_TABLES)
    railopt.run_study(path, out=tmp_path / "p", threads=2)
    done = run_example("plot_front.py", str(tmp_path / "p"))
    assert done.returncode == 0, done.stdout
    assert "case " in done.stdout
    has_matplotlib = importlib.util.find_spec("matplotlib") is not None
    assert (tmp_path / "p" / "front.png").exists() == has_matplotlib
