"""railopt: design engine for active lateral suspensions of rail vehicles.

The same engine as the ``railopt`` command line, without the command line::

    import railopt
    m = railopt.Model("studies/vehicle.toml")     # a model study file, or a model's name
    r = m.evaluate({"control.cv": 9000.0, "control.ca": 400.0})
    r.metrics["rms_front_accel_g"], r.status
    s = railopt.run_study("studies/pareto-ride-power.toml", out="runs/p1")
    cases = railopt.read_cases("runs/p1")

Values are what ``--set`` takes: a number in the key's unit, a string for a
choice, or a ``"NUMBER UNIT"`` string. Bad input raises :class:`UserError`
(a ``ValueError``) naming the file, key or line; a design that fails to
evaluate is a status, never an exception. The manual is docs/python.md.
"""

import os as _os
import sqlite3 as _sqlite3
import struct as _struct
import urllib.parse as _urllib_parse

import numpy as _np

from . import _railopt
from ._railopt import UserError, format_version, git_revision

__version__ = _railopt.__version__
__all__ = ["Model", "Problem", "Result", "UserError", "run_study", "resume_study", "read_cases",
           "connect_cases", "models"]


class Result:
    """One evaluated design.

    ``metrics``: dict of metric name (unit in the name) to float, empty when
    the design failed; ``status``: ``"ok"`` or why it failed (``"unstable"``,
    ``"timeout"``, ...); ``reason``: the failure in words; ``inputs``: every
    parameter's value in its key's unit; ``tables``: dict of table name to a
    numpy structured array, one field per column (``r.tables["spectra"]["frequency_hz"]``),
    filled when evaluate() was asked for tables.
    """

    __slots__ = ("name", "model", "inputs", "metrics", "status", "reason", "wall_time_s", "tables")

    def __init__(self, entry):
        self.name = entry["name"]
        self.model = entry["model"]
        self.inputs = entry["inputs"]
        self.metrics = entry["metrics"]  # a non-finite metric is NaN
        self.status = entry["status"]
        self.reason = entry.get("reason", "")
        self.wall_time_s = entry["wall_time_s"]
        self.tables = {name: _structured(columns, data)
                       for name, (columns, data) in entry["tables"].items()}

    @property
    def ok(self):
        return self.status == "ok"

    def __repr__(self):
        return f"<railopt.Result {self.name} status={self.status} metrics={len(self.metrics)}>"


def _structured(columns, data):
    dtype = [(str(column), _np.float64) for column in columns]
    table = _np.empty(data.shape[0], dtype=dtype)
    for index, column in enumerate(columns):
        table[column] = data[:, index]
    return table


class Model:
    """A model study opened for evaluation.

    ``Model("studies/vehicle.toml")`` reads a model study file (its includes and
    data files as the CLI does); ``Model("vehicle")`` the study of that name
    (./studies, or the installed share/railopt/studies: docs/cli.md, "Studies
    by name"), else the registered model with its defaults. ``sets`` is a list of ``"KEY=VALUE"`` applied on top, as
    ``--set``. Thread safety: one Model may be used from several Python threads.
    """

    def __init__(self, study, sets=()):
        self._engine = _railopt._Model(str(study), list(sets))

    @property
    def name(self):
        return self._engine.name

    @property
    def description(self):
        return self._engine.description

    def metric_names(self):
        """The metrics evaluate() reports, in order (unit in each name)."""
        return self._engine.metric_names()

    def keys(self):
        """The schema: a list of dicts with key, value, unit, range, source, description."""
        return self._engine.keys_document()["keys"]

    def evaluate(self, design=None, tables=False):
        """Evaluates one design ({key: value}) exactly as ``railopt run STUDY --set`` does."""
        return Result(self._engine.evaluate(dict(design or {}), bool(tables)))

    def evaluate_batch(self, designs, keys, threads=0, metrics=None, return_status=False):
        """Evaluates the rows of ``designs`` (one column per key, values in the keys' units).

        Returns a float array of one row per design and one column per metric
        (``metrics``, default: metric_names()); a failed design's row is NaN.
        With ``return_status=True`` returns ``(values, statuses, reasons)``.
        OpenMP threads (``threads``, 0: all cores) run without the GIL.
        """
        values, statuses, reasons, _ = self._engine.evaluate_batch(
            _np.asarray(designs, dtype=_np.float64), list(keys), int(threads), list(metrics or []))
        return (values, statuses, reasons) if return_status else values

    def __repr__(self):
        return f"<railopt.Model {self.name}>"


class Problem:
    """A design study (optimize or pareto) as an optimization problem, shaped as
    pagmo's user-defined problem, so ``pygmo.problem(railopt.Problem(...))`` works.

    ``Problem("studies/pareto-full-car-pneumatic.toml", sets=["actuator.kind=cylinder"])``
    reads the study as ``railopt run`` does (``sets`` as ``--set``): its
    variables, bounds and scales, objectives and constraints; not its optimizer
    settings. ``coordinates="unit"`` (default) is railopt's unit box, a log-scaled
    variable mapped logarithmically; ``"physical"`` takes the variables' values
    in their keys' units. A fitness vector is the objectives (minimized), then
    the constraints, each satisfied when <= 0; every entry of a design that
    fails to evaluate is 1e6 (``evaluate()`` says why). ``batch_fitness`` runs
    on ``threads`` OpenMP threads (0: all cores) without the GIL.
    Adapters for scipy and Optuna: docs/python.md.
    """

    def __init__(self, study, sets=(), coordinates="unit", threads=0, _engine=None):
        self._engine = _engine or _railopt._Problem(str(study), list(sets), str(coordinates),
                                                    int(threads))
        self.dimension = len(self._engine.get_bounds()[0])

    def fitness(self, x):
        """The fitness vector of one point: objectives, then constraints (<= 0 satisfied)."""
        return self._engine.fitness(_np.asarray(x, dtype=_np.float64))

    def batch_fitness(self, points):
        """The fitness of many points on OpenMP threads, in input order.

        ``points`` of shape (n, dimension) gives (n, nobj + nic); a flat array of
        n * dimension values (pygmo's ``batch_fitness``) gives a flat array.
        """
        points = _np.asarray(points, dtype=_np.float64)
        if points.ndim == 1:
            return self._engine.batch_fitness(points.reshape(-1, self.dimension)).ravel()
        return self._engine.batch_fitness(points)

    def has_batch_fitness(self):
        return True

    def get_bounds(self):
        """(lower, upper) arrays, in the problem's coordinates."""
        return self._engine.get_bounds()

    def get_nobj(self):
        return self._engine.get_nobj()

    def get_nic(self):
        return self._engine.get_nic()

    def get_nec(self):
        return self._engine.get_nec()

    def get_name(self):
        return self._engine.get_name()

    @property
    def variables(self):
        """The study's variables: dicts of key, lower, upper (the key's unit), scale."""
        return self._engine.variables()

    @property
    def objectives(self):
        """The objectives' names: the metrics a pareto study minimizes, or "objective"."""
        return self._engine.objective_names()

    @property
    def terms(self):
        """An optimize study's weighted objective: dicts of metric, weight, scale."""
        return self._engine.terms()

    @property
    def constraints(self):
        """Dicts of metric, sense ("max" or "min") and bound, in fitness order.

        The fitness entry is (metric - bound) / |bound| for "max" and
        (bound - metric) / |bound| for "min" (divided by 1 for a bound of 0).
        """
        return self._engine.constraints()

    @property
    def constraint_tolerance(self):
        return self._engine.constraint_tolerance

    @property
    def coordinates(self):
        return self._engine.coordinates

    def evaluate(self, x):
        """One point in full: dict of status, reason, fitness, values (by key), metrics."""
        return self._engine.evaluate(_np.asarray(x, dtype=_np.float64))

    def to_values(self, x):
        """A point as the variables' values in their keys' units."""
        return self._engine.to_values(_np.asarray(x, dtype=_np.float64))

    def from_values(self, values):
        """Values in the keys' units as a point of this problem."""
        return self._engine.from_values(_np.asarray(values, dtype=_np.float64))

    def __deepcopy__(self, memo):
        # pygmo deep-copies a problem; a copy owns its own clone of the model.
        return Problem(None, _engine=_railopt._Problem(self._engine))

    def __repr__(self):
        return f"<railopt.Problem {self.get_name()}>"


def _request(study, out, sets, threads, overwrite, max_time, quiet, traces):
    request = _railopt._RunRequest()
    request.study_path = str(study)
    request.out_dir = "" if out is None else str(out)
    request.sets = list(sets)
    request.threads = int(threads)
    request.overwrite = bool(overwrite)
    request.max_time_s = float(max_time)
    request.quiet = bool(quiet)
    request.traces = bool(traces)
    return request


def _summary(document, exit_code, full):
    if full:
        document["exit_code"] = exit_code
        return document
    summary = dict(document["summary"])
    summary["railopt_version"] = document["railopt_version"]
    summary["format_version"] = document["format_version"]
    summary["exit_code"] = exit_code
    return summary


def run_study(study, out=None, sets=(), threads=0, overwrite=False, max_time=0.0, quiet=True,
              traces=False, full=False):
    """Runs a study file as ``railopt run`` does, recording into ``out`` as the CLI records.

    Returns the summary dict of the ``--json`` document, with ``exit_code``
    (the CLI's exit code: 0 success, 1 a failed case or goal, 4 record
    incomplete, 130 interrupted). ``full=True`` returns the whole document.
    """
    request = _request(study, out, sets, threads, overwrite, max_time, quiet, traces)
    document, exit_code = _railopt._run_study(request, False, "")
    return _summary(document, exit_code, full)


def resume_study(out, threads=0, quiet=True, full=False):
    """Continues the study recorded in ``out``, as ``railopt resume`` does."""
    request = _request("", out, (), threads, False, 0.0, quiet, False)
    document, exit_code = _railopt._run_study(request, True, str(out))
    return _summary(document, exit_code, full)


def read_cases(out, where="", frame=None):
    """The cases recorded in a study folder, as ``railopt cases DIR --json``.

    A list of dicts (id, status, reason, inputs, metrics, objective(s),
    constraints, wall_time_s, thread), or, when pandas is importable (or
    ``frame=True``), a DataFrame of one row per case with every input and
    metric as a column, as ``railopt cases --csv`` writes it.
    """
    cases = _railopt._read_cases(str(out), where)["cases"]
    if frame is False:
        return cases
    try:
        import pandas
    except ImportError:
        if frame:
            raise
        return cases
    rows = [dict({"id": c["id"], "status": c["status"]}, **c["inputs"], **c["metrics"],
                 reason=c["reason"]) for c in cases]
    return pandas.DataFrame(rows)


def _railopt_value(blob, index):
    """Value ``index`` of a case database's blob of little-endian doubles; None for an absent
    metric (NaN), a NULL blob or an index past its end (docs/recorder.md)."""
    if blob is None or index < 0 or 8 * index + 8 > len(blob):
        return None
    value = _struct.unpack_from("<d", blob, 8 * index)[0]
    return None if value != value else value


def connect_cases(out):
    """The case database of the study folder ``out`` as a read-only ``sqlite3`` connection,
    with the SQL function ``railopt_value`` that its view ``case_values`` reads values with:
    ``connect_cases("runs/p1").execute("SELECT id, avg_power_kw FROM case_values WHERE
    rms_front_accel_g < 0.03")`` (docs/recorder.md)."""
    path = _os.path.abspath(_os.path.join(_os.fspath(out), "cases.sqlite"))
    if not _os.path.exists(path):
        raise UserError("%s: no case database (cases.sqlite) in this folder" % _os.fspath(out))
    db = _sqlite3.connect("file:%s?mode=ro" % _urllib_parse.quote(path), uri=True)
    db.create_function("railopt_value", 2, _railopt_value, deterministic=True)
    return db


def models():
    """The registered models: a list of dicts with name and description."""
    return _railopt._models()["models"]
