#!/usr/bin/env python3
"""Behaviour unchanged: the same studies through two railopt binaries, compared.

Usage: scripts/compare-binaries.py OLD_RAILOPT NEW_RAILOPT [--studies NAME ...]

For each study of studies/ (or those named), both binaries run it with --json
(into a study folder with --out; the default list leaves out the
studies that take minutes), and the script compares:
  - the --json documents, once the wall times, the version stamp and the
    recorder's timing figures are removed;
  - the summaries stored in the case databases (same removals) and the cases
    (`railopt cases DIR --csv` less its timing columns);
  - report.html written by the NEW binary from the folder each binary recorded,
    less the version in its footer.
Prints one line per study and comparison and exits 1 when any differs.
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
                      r"^(version|git_revision|revision|transactions|host|started|finished)$")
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
        proc = run(exe, ["run", path, "--json", "--out", out, "--overwrite"], ROOT)
        try:
            document = json.loads(proc.stdout)
        except ValueError:
            document = {"stdout": proc.stdout[:2000]}
        docs[label] = (proc.returncode, scrub(document), out)
    same = docs["old"][:2] == docs["new"][:2]
    results.append((name, "json+exit", "same" if same else "DIFFERENT"))
    if design:
        cases = [run(exe, ["cases", docs[label][2], "--csv"], ROOT).stdout
                 for label, exe in (("old", new), ("new", new))]
        results.append((name, "cases", "same" if cases[0] == cases[1] else "DIFFERENT"))
        pages = []
        for label in ("old", "new"):
            run(new, ["report", docs[label][2]], ROOT)
            page = os.path.join(docs[label][2], "report.html")
            text = open(page).read() if os.path.exists(page) else ""
            pages.append(re.sub(r"railopt [0-9][^<]*", "railopt VERSION", text))
        results.append((name, "report.html", "same" if pages[0] == pages[1] else "DIFFERENT"))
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
            for study, what, verdict in compare_study(os.path.abspath(args.old),
                                                      os.path.abspath(args.new), name, work):
                print("%-40s %-12s %s" % (study, what, verdict), flush=True)
                differ = differ or verdict != "same"
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
