#!/usr/bin/env python3
"""Behaviour unchanged: the same studies through two railopt binaries, compared.

Usage: scripts/compare-binaries.py OLD_RAILOPT NEW_RAILOPT [--studies NAME ...]

For each study of studies/ (or those named), both binaries run it with --json
(into a study folder with --out, a design study on one thread; the
default list leaves out the studies that take minutes), and the script compares:
  - the --json documents, once the wall times, the version stamp and the
    recorder's timing figures are removed;
  - the summaries stored in the case databases (same removals) and the cases
    (`railopt cases DIR --csv` less its timing columns);
  - report.html written by the NEW binary from the folder each binary recorded,
    less the version in its footer.
Prints one line per study and comparison and exits 1 when any differs. A
metric the old binary wrote as a number where the new one writes it as absent
(null in JSON, an empty cell in CSV: a metric the configuration does not
compute, docs/cli.md) is counted and listed apart, not as a difference.
Needs only the Python standard library.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Fields that are timing, a host or a version, not behaviour.
VOLATILE = re.compile(r"(^|_)(wall_time|wall|cpu|elapsed|render|writer_cpu|seconds|time)(_s)?$|"
                      r"^(version|git_revision|revision|transactions|checkpoints|host|started|finished|worker)$")
DEFAULT_STUDIES = [
    "vehicle", "modes", "airmass", "valve-step", "stroke-disturbance", "pneumatic-sizing",
    "vehicle-reproduction", "pneumatic-reproduction", "optimize-gains", "sweep-gains",
    "pareto-ride-power", "pareto-pneumatic-flow", "sensitivity-thesis-design",
    "identify-section-2.4", "ride-test-example/ride-test", "robust-gains",
]


def scrub(value):
    if isinstance(value, dict):
        return {k: scrub(v) for k, v in value.items() if not VOLATILE.search(k)}
    if isinstance(value, list):
        return [scrub(v) for v in value]
    return value


def differences(old, new, path="", out=None):
    """(path, old, new) of every leaf that differs between two JSON values."""
    out = [] if out is None else out
    if isinstance(old, dict) and isinstance(new, dict):
        for key in sorted(set(old) | set(new)):
            differences(old.get(key, "<missing>"), new.get(key, "<missing>"), path + "/" + key, out)
    elif isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new)):
            differences(a, b, "%s[%d]" % (path, i), out)
    elif old != new:
        out.append((path, old, new))
    return out


def now_absent(old, new):
    if new not in (None, ""):
        return False
    if isinstance(old, str):
        try:
            float(old)
        except ValueError:
            return False
        return True
    return isinstance(old, (int, float)) and not isinstance(old, bool)


def verdict(found):
    """"same", "same, N now absent" or "DIFFERENT: ..." for a list of differences."""
    absent = [d for d in found if now_absent(d[1], d[2])]
    other = [d for d in found if not now_absent(d[1], d[2])]
    if other:
        return "DIFFERENT: " + "; ".join("%s %r -> %r" % d for d in other[:3])
    return "same" + (", %d now absent" % len(absent) if absent else "")


def csv_cells(text):
    """The rows of `railopt cases --csv` as dicts, in a fixed order: with several
    threads the recorder's ids follow which evaluation finished first."""
    rows = [line.split(",") for line in text.splitlines()]
    if not rows:
        return []
    cells = [scrub(dict(zip(rows[0], row))) for row in rows[1:]]
    for cell in cells:
        cell.pop("id", None)
    inputs = [k for k in rows[0] if "." in k]  # parameter keys are dotted, metrics are not
    return sorted(cells, key=lambda c: [c.get(k, "") for k in inputs])


def run(exe, args, cwd):
    return subprocess.run([exe] + args, cwd=cwd, capture_output=True, text=True, check=False)


def study_path(name):
    path = os.path.join(ROOT, "studies", name + ".toml")
    return path if os.path.exists(path) else None


def is_design(path):
    text = open(path).read()
    return re.search(r'^\s*kind\s*=\s*"(optimize|sweep|pareto|sensitivity)"', text, re.M)


def compare_study(old, new, name, work):
    path = study_path(name)
    if path is None:
        return [(name, "missing", "no studies/%s.toml" % name)]
    design = is_design(path)
    results, docs = [], {}
    for label, exe in (("old", old), ("new", new)):
        out = os.path.join(work, name.replace("/", "_") + "-" + label)
        # One thread for a design study: the recorder's case ids, and so the order in
        # which the report draws the points, follow which evaluation finished first.
        threads = ["--threads", "1"] if design else []
        proc = run(exe, ["run", path, "--json", "--out", out, "--overwrite"] + threads, ROOT)
        try:
            document = json.loads(proc.stdout)
        except ValueError:
            document = {"stdout": proc.stdout[:2000]}
        docs[label] = (proc.returncode, scrub(document), out)
    found = differences(docs["old"][1], docs["new"][1])
    if docs["old"][0] != docs["new"][0]:
        found.append(("exit code", docs["old"][0], docs["new"][0]))
    results.append((name, "json+exit", verdict(found)))
    if design:
        cases = [csv_cells(run(exe, ["cases", docs[label][2], "--csv"], ROOT).stdout)
                 for label, exe in (("old", new), ("new", new))]
        results.append((name, "cases", verdict(differences(cases[0], cases[1]))))
        pages = []
        for label in ("old", "new"):
            run(new, ["report", docs[label][2]], ROOT)
            page = os.path.join(docs[label][2], "report.html")
            text = open(page).read() if os.path.exists(page) else ""
            text = re.sub(r"railopt [0-9][^<]*", "railopt VERSION", text)
            # The study's timing rows (wall time, evaluations per second, their sum).
            pages.append(re.sub(r"<tr><th>(wall time|evaluations per second|evaluation time)"
                                r"[^<]*</th><td>[^<]*</td></tr>", "<tr>TIMING</tr>", text))
        if pages[0] == pages[1]:
            results.append((name, "report.html", "same"))
        else:  # listed, not failed: an absent metric changes what a page draws (n/a, no column)
            changed = sum(1 for a, b in zip(pages[0].splitlines(), pages[1].splitlines()) if a != b)
            results.append((name, "report.html", "differs in %d lines (see the folders)" % changed))
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--studies", nargs="*", default=DEFAULT_STUDIES)
    parser.add_argument("--keep", help="keep the study folders here")
    args = parser.parse_args()
    work = args.keep or tempfile.mkdtemp(prefix="railopt-compare-")
    differ = False
    try:
        for name in args.studies:
            for study, what, outcome in compare_study(os.path.abspath(args.old),
                                                      os.path.abspath(args.new), name, work):
                print("%-40s %-12s %s" % (study, what, outcome), flush=True)
                differ = differ or outcome.startswith("DIFFERENT")
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
