"""run_study and read_cases: recorded as the CLI records."""
import railopt
from conftest import cli, cli_json, nan_as_none, write_gain_study

def small_sweep(tmp_path):
    return write_gain_study(tmp_path, "sweep", '[sweep]\nmethod = "grid"\n', levels=(5, 4))


def comparable(summary):
    """The summary without what differs between two runs (times, the recorder's counters)."""
    return {k: v for k, v in summary.items()
            if k not in ("recorder", "exit_code", "railopt_version", "format_version")
            and not k.endswith("_s")}


def by_inputs(cases):
    return sorted(cases, key=lambda case: sorted(case["inputs"].items()))


def test_run_study_records_what_the_cli_records(tmp_path):
    sweep = small_sweep(tmp_path)
    summary = railopt.run_study(sweep, out=tmp_path / "py", threads=2)
    document = cli_json("run", sweep, "--out", str(tmp_path / "cli"), "--threads", "2", "--quiet")
    assert summary["exit_code"] == 0 and summary["success"]
    assert summary["railopt_version"] == railopt.__version__
    assert comparable(summary) == comparable(document["summary"])
    mine = by_inputs(railopt.read_cases(tmp_path / "py", frame=False))
    theirs = by_inputs(cli_json("cases", str(tmp_path / "cli"))["cases"])
    assert len(mine) == len(theirs) == 20
    for a, b in zip(mine, theirs):
        assert (a["inputs"], a["status"], nan_as_none(a["metrics"])) == (
            b["inputs"], b["status"], b["metrics"])
    assert (tmp_path / "py" / "cases.sqlite").exists() and (tmp_path / "py" / "sweep.json").exists()


def test_read_cases_takes_the_where_condition_of_the_cli(tmp_path):
    railopt.run_study(small_sweep(tmp_path), out=tmp_path / "s", threads=2)
    everything = railopt.read_cases(tmp_path / "s", frame=False)
    threshold = sorted(c["metrics"]["rms_front_accel_g"] for c in everything)[10]
    where = f"rms_front_accel_g < {threshold!r}"
    chosen = railopt.read_cases(tmp_path / "s", where=where, frame=False)
    assert len(chosen) == 10
    assert all(c["metrics"]["rms_front_accel_g"] < threshold for c in chosen)
    _, out = cli("cases", str(tmp_path / "s"), "--where", where, "--csv")
    assert len(out.strip().splitlines()) == len(chosen) + 1


def test_connect_cases_queries_the_view_of_binary_values(tmp_path):
    railopt.run_study(small_sweep(tmp_path), out=tmp_path / "s", threads=2)
    everything = railopt.read_cases(tmp_path / "s", frame=False)
    threshold = sorted(c["metrics"]["rms_front_accel_g"] for c in everything)[10]
    db = railopt.connect_cases(tmp_path / "s")
    rows = db.execute("SELECT id, rms_front_accel_g, critical_speed_mph FROM case_values"
                      " WHERE rms_front_accel_g < ? ORDER BY id", (threshold,)).fetchall()
    chosen = {c["id"]: c for c in everything if c["metrics"]["rms_front_accel_g"] < threshold}
    assert [r[0] for r in rows] == sorted(chosen) and len(rows) == 10
    for id_, accel, critical in rows:
        assert accel == chosen[id_]["metrics"]["rms_front_accel_g"]  # the same double
        assert critical is None  # absent: the study does not compute it
    assert db.execute("SELECT typeof(metrics) FROM cases LIMIT 1").fetchone() == ("blob",)


def test_resume_study_completes_a_finished_study_unchanged(tmp_path):
    railopt.run_study(small_sweep(tmp_path), out=tmp_path / "s", threads=2)
    before = railopt.read_cases(tmp_path / "s", frame=False)
    summary = railopt.resume_study(tmp_path / "s")
    assert summary["exit_code"] == 0
    assert nan_as_none(railopt.read_cases(tmp_path / "s", frame=False)) == nan_as_none(before)


def test_a_bad_study_raises_user_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(open(small_sweep(tmp_path)).read().replace("control.ca", "control.nope"))
    try:
        railopt.run_study(bad)
    except railopt.UserError as error:
        assert "bad.toml" in str(error) and "control.nope" in str(error)
    else:
        raise AssertionError("a bad study file must raise railopt.UserError")
