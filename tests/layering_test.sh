#!/usr/bin/env bash
# Dependencies point one way (docs/architecture.md, "Layers"): a library
# includes and links only libraries of a lower tier, never one beside it or
# above it. The tiers:
#   src/ (core physics)
#     0  core
#     1  model, ode, ride, track
#     2  analytic, pneumatic, signal
#     3  vehicle
#   10  optim, identify (independent of each other)
#   runner/ (its rooms)
#   20  base
#   21  report/svg, cluster
#   22  record
#   23  study
#   24  design, data
#   25  report
#   26  kinds/<kind> (a kind includes another only where the table below allows)
#   27  serve (the dashboard)
#   30  apps/, python/, mpi/
# Checked over every #include of the libraries' sources and of include/:
#   - <railopt/...> names a file under include/railopt/ (no symbolic links);
#   - "..." (an internal header) stays inside its own library folder;
#   - the included library is the file's own or of a lower tier;
#   - a library's CMake DEPS name only libraries of a lower tier;
#   - no symbolic link in the tree.
set -u
root=${1:-.}
exec python3 - "$root" <<'PYTHON'
import os, re, subprocess, sys

root = sys.argv[1]
TIERS = {
    "core": 0, "model": 1, "ode": 1, "ride": 1, "track": 1,
    "analytic": 2, "pneumatic": 2, "signal": 2, "vehicle": 3,
    "optim": 10, "identify": 10,
    "runner/base": 20, "runner/report/svg": 21, "runner/cluster": 21, "runner/record": 22,
    "runner/study": 23, "runner/design": 24, "runner/data": 24, "runner/report": 25,
    "runner/kinds": 26, "runner/serve": 27, "apps": 30, "python": 30, "mpi": 30,
}
# A kind that builds on another kind's parts: identify fits the measured
# spectra the ride-test kind reads.
KIND_USES = {"runner/kinds/identify": {"runner/kinds/ride_test"}}
SOURCE_TOPS = ["src", "optim", "identify", "runner", "apps", "python", "mpi", "include"]
problems = []


def library_of_path(rel):
    """The library of a file's path in the tree (src/vehicle/x.cc -> vehicle)."""
    parts = rel.split("/")
    if parts[0] == "include":
        parts = parts[2:]  # include/railopt/<library>/...
        if not parts:
            return None
    elif parts[0] == "src":
        parts = parts[1:]
    if parts[0] != "runner":
        return parts[0] if len(parts) > 1 else None
    if len(parts) > 3 and parts[1] == "kinds":
        return "/".join(parts[:3])
    if len(parts) > 3 and parts[1:3] == ["report", "svg"]:
        return "runner/report/svg"
    return "/".join(parts[:2]) if len(parts) > 2 else None


def tier_of(library):
    if library is None:
        return None
    if library.startswith("runner/kinds/"):
        return TIERS["runner/kinds"]
    return TIERS.get(library)


def allowed(own, included):
    if own == included:
        return True
    if included in KIND_USES.get(own, set()):
        return True
    a, b = tier_of(own), tier_of(included)
    return a is not None and b is not None and b < a


INCLUDE = re.compile(r'^\s*#\s*include\s+([<"])([^>"]+)[>"]', re.M)
for top in SOURCE_TOPS:
    for folder, dirs, files in os.walk(os.path.join(root, top)):
        for name in files:
            if not name.endswith((".h", ".cc")):
                continue
            path = os.path.join(folder, name)
            rel = os.path.relpath(path, root)
            own = library_of_path(rel)
            if tier_of(own) is None:
                problems.append("%s: its folder has no tier (add it to tests/layering_test.sh "
                                "and docs/architecture.md)" % rel)
                continue
            text = open(path, encoding="utf-8", errors="replace").read()
            for match in INCLUDE.finditer(text):
                quote, target = match.groups()
                line = text.count("\n", 0, match.start()) + 1
                where = "%s:%d: %s" % (rel, line, match.group(0).strip())
                if quote == "<":
                    if not target.startswith("railopt/"):
                        continue
                    file = os.path.join("include", target)
                    if not os.path.isfile(os.path.join(root, file)):
                        problems.append("%s names no file under include/" % where)
                        continue
                else:
                    file = os.path.normpath(os.path.join(os.path.dirname(rel), target))
                    if not os.path.isfile(os.path.join(root, file)):
                        continue  # the generated version.h (runner/base), in the build tree
                    if library_of_path(file) != own:
                        problems.append("%s: an internal header of another library" % where)
                        continue
                included = library_of_path(file)
                if not allowed(own, included):
                    problems.append("%s: %s (tier %s) includes %s (tier %s)" % (
                        where, own, tier_of(own), included, tier_of(included)))

# CMake: the DEPS of every railopt library, by target name.
TARGETS = {"railopt_runner_base": "runner/base", "railopt_report_svg": "runner/report/svg",
           "railopt_cluster": "runner/cluster", "railopt_record": "runner/record",
           "railopt_study": "runner/study", "railopt_design": "runner/design",
           "railopt_data": "runner/data", "railopt_report": "runner/report"}
for library in TIERS:
    if "/" not in library:
        TARGETS.setdefault("railopt_" + library, library)
DECLARATION = re.compile(r"(railopt_(?:core|upper)_library|railopt_kind)\(\s*(\w+)(.*?)\)\s*$",
                         re.S | re.M)
for top in ["src", "optim", "identify", "runner"]:
    for folder, dirs, files in os.walk(os.path.join(root, top)):
        if "CMakeLists.txt" not in files:
            continue
        cmake = os.path.join(folder, "CMakeLists.txt")
        text = open(cmake).read()
        for match in DECLARATION.finditer(text):
            function, name, rest = match.groups()
            own = ("runner/kinds/" + name) if function == "railopt_kind" else TARGETS.get(name)
            deps = rest.split("DEPS", 1)[1] if "DEPS" in rest else ""
            for dep in re.findall(r"\brailopt_\w+", deps):
                if dep.startswith("railopt_kind_"):
                    included = "runner/kinds/" + dep[len("railopt_kind_"):]
                else:
                    included = TARGETS.get(dep)
                if included is None:
                    continue
                if not allowed(own, included):
                    problems.append("%s: %s depends on %s (%s, not a lower tier)" % (
                        os.path.relpath(cmake, root), name, dep, included))

links = subprocess.run(["find", root, "-path", os.path.join(root, ".git"), "-prune", "-o",
                        "-path", os.path.join(root, "build*"), "-prune", "-o", "-type", "l",
                        "-print"], capture_output=True, text=True).stdout.split()
for link in links:
    problems.append("%s: a symbolic link" % os.path.relpath(link, root))

for problem in problems:
    print("layering violation: " + problem)
if problems:
    sys.exit(1)
print("layering ok")
PYTHON
