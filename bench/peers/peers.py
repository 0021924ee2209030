"""Peers of the railopt car measured side by side, in one run (bench/peers/README.md).

  /usr/bin/python3 bench/peers/peers.py run [--build-dir build] [--write results/peers.md]
  /usr/bin/python3 bench/peers/peers.py check --exporter build/bench/peers/peers_export

`run` compares and times the numpy frequency loop against the C++ evaluation
(vehicle_bench) and scipy's solve_ivp against the C++ time-domain car, and
prints the ratios; `check` (the ctest `peers_agreement`) asserts the
agreements on short cases and exits 1 when one fails.
"""
import os

# One core for every peer: the C++ figures are single-threaded.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.dont_write_bytecode = True  # no __pycache__ in the source tree (the ctest runs it)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_frequency  # noqa: E402
import peer_time  # noqa: E402

# The frequency loop's agreement: both peers are the same equations on the
# same grid, and the C++ modal path agrees with its direct solve to ~2e-8 in
# mean square (docs/vehicle.md, "Speed"): 1e-6 relative on each rms.
FREQUENCY_TOLERANCE = 1e-6
# The time-domain agreement on one track: two integrators of one ODE, each
# converged far below it (the C++ exponential RK4 within 0.1 % at 2 ms).
TIME_TOLERANCE = 5e-3
# A stricter level the ratios are also given at: scipy's loosest tolerances
# pass 0.5 % by a margin of 2-3 only.
STRICT_TOLERANCE = 1e-4

LOCAL = ["control.law=local"]
FREQUENCY_DESIGNS = {
    "passive": [],
    "ideal": LOCAL + ["actuator.dynamics=ideal"],
    "lag1 3 Hz (vehicle_bench's design)": LOCAL + ["actuator.dynamics=lag1",
                                                    "actuator.bandwidth_hz=3"],
    "lag2 5 Hz, xi 0.4, 150 mph": LOCAL + ["actuator.dynamics=lag2", "actuator.bandwidth_hz=5",
                                           "actuator.damping_ratio=0.4",
                                           "operation.speed_mph=150"],
}
BENCH_DESIGN = "lag1 3 Hz (vehicle_bench's design)"
# The ride accelerations, strokes, actuator velocities and forces.
COMPARED = [
    "rms_front_accel_g", "rms_rear_accel_g", "rms_cg_accel_g", "rms_yaw_accel_rad_s2",
    "rms_roll_accel_rad_s2", "rms_front_stroke_in", "rms_rear_stroke_in",
    "rms_front_actuator_velocity_ft_s", "rms_rear_actuator_velocity_ft_s",
    "rms_front_actuator_force_lb", "rms_rear_actuator_force_lb"]
# vehicle_time_bench's design (BM_Realization/pneumatic:0): the thesis gains,
# an ideal actuator, 60 s at a 1 ms step, the bump stops at 1.5 in.
TIME_BENCH_DESIGN = LOCAL + ["actuator.dynamics=ideal"]
# The short case of `check`: 8 s, the stops at 0.3 in, where they move the
# rms strokes by 1 and 3.5 % (checked: the agreement must be able to see them).
TIME_CHECK_DESIGN = LOCAL + ["actuator.dynamics=ideal", "sim.duration=8", "sim.warmup=2",
                             "bumpstop.clearance=0.3"]


def export(exporter, *args):
    out = subprocess.run([exporter, *args], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("%s %s: exit %d\n%s" % (exporter, " ".join(args), out.returncode, out.stderr))
    return json.loads(out.stdout)


def worst_difference(peer, reference):
    """Largest relative difference over COMPARED (an output that is zero in
    both, a passive car's force, is skipped)."""
    worst, where = 0.0, ""
    for name in COMPARED:
        ref, got = reference[name], peer[name]
        if ref == 0.0 and got == 0.0:
            continue
        d = abs(got - ref) / abs(ref)
        if d > worst:
            worst, where = d, name
    return worst, where


def frequency_agreement(exporter):
    rows = []
    for label, keys in FREQUENCY_DESIGNS.items():
        car = peer_frequency.arrays(export(exporter, "frequency", *keys))
        for method in ("direct", "modal"):
            worst, where = worst_difference(peer_frequency.evaluate(car, method), car["cpp_metrics"])
            rows.append((label, method, worst, where))
    return rows


def time_agreement(exporter, keys, runs):
    """The C++ run and each scipy (method, rtol) of `runs` on one exported
    realization (atol = rtol / 1000: strokes of ~0.5 in, wheelset yaws of
    ~1e-4 rad)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "track.bin")
        car = peer_frequency.arrays(export(exporter, "time", path, *keys))
        results = {(m, rtol): peer_time.simulate(car, path, method=m, rtol=rtol, atol=rtol * 1e-3)
                   for m, rtol in runs}
    return car, results


def stroke_difference(car, run):
    return max(abs(a - b) / b for a, b in zip(run["rms_stroke_in"], car["cpp_rms_stroke_in"]))


def check(args):
    failures = 0
    for label, method, worst, where in frequency_agreement(args.exporter):
        ok = worst <= FREQUENCY_TOLERANCE
        failures += not ok
        print("frequency %-36s numpy %-6s worst rel. difference %.2e (%s) %s"
              % (label, method, worst, where, "ok" if ok else "FAIL"))
    car, runs = time_agreement(args.exporter, TIME_CHECK_DESIGN, [("Radau", 1e-4), ("LSODA", 1e-4)])
    contacts = sum(car["cpp_bumpstop_contacts"])
    free, _ = time_agreement(args.exporter, TIME_CHECK_DESIGN + ["bumpstop.stiffness=0"], [])
    # A peer without the stops must miss the agreement by the tolerance again.
    effect = max(abs(b - a) / a for a, b in zip(car["cpp_rms_stroke_in"],
                                               free["cpp_rms_stroke_in"]))
    ok = effect > 2 * TIME_TOLERANCE
    failures += not ok
    print("time: the stops move a C++ rms stroke by %.2f %% (must exceed %.1f %%) %s"
          % (100 * effect, 200 * TIME_TOLERANCE, "ok" if ok else "FAIL"))
    for (method, _), run in runs.items():
        d = stroke_difference(car, run)
        ok = d <= TIME_TOLERANCE
        failures += not ok
        print("time %s: rms strokes %s in, C++ %s in (%d contacts): rel. difference %.2e %s"
              % (method, fmt(run["rms_stroke_in"]), fmt(car["cpp_rms_stroke_in"]), contacts, d,
                 "ok" if ok else "FAIL"))
    return 1 if failures else 0


def fmt(values):
    return "/".join("%.5f" % v for v in values)


def best_time(function, repeats):
    """Median and best CPU time (s) of `function` over `repeats` calls (one
    thread: on a shared host, what the call itself cost)."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        times.append(time.process_time() - start)
    return float(np.median(times)), min(times)


def cpp_benchmarks(build_dir):
    """cpu_time (us, median of 5 repetitions) of the vehicle_bench figures."""
    exe = os.path.join(build_dir, "bench", "vehicle", "vehicle_bench")
    names = "BM_EvaluateActiveNoCriticalSpeed|BM_FrequencyLoopOnly|BM_FrequencyLoopDirect"
    out = subprocess.run([exe, "--benchmark_filter=^(%s)$" % names, "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True)
    result = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            result[b["run_name"]] = b["cpu_time"]  # us (Unit(kMicrosecond))
    return result


def measure(args):
    exporter = os.path.join(args.build_dir, "bench", "peers", "peers_export")
    commit = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "rev-parse",
                             "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    lines = ["# Peers measured side by side", "",
             "Written by `bash bench/peers/run.sh %s --write %s` (bench/peers/README.md) at "
             "commit %s, %s UTC. CPU times of one thread for every figure."
             % (args.build_dir, args.write or "FILE", commit or "?",
                time.strftime("%Y-%m-%d %H:%M", time.gmtime())), ""]
    load = os.getloadavg()[0]
    lines += frequency_section(exporter, args.build_dir)
    lines += time_section(exporter)
    lines += ["Host: %d cores, load average %.1f at the start and %.1f at the end of the run "
              "(other builds share it: the ratios, measured in one run, are the figure to read)."
              % (os.cpu_count(), load, os.getloadavg()[0])]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.write:
        with open(args.write, "w") as f:
            f.write(text)
    return 0


def frequency_section(exporter, build_dir):
    lines = ["## Frequency loop: numpy against the C++ evaluation", "",
             "| design | numpy path | worst rel. difference of the rms | metric |",
             "|---|---|---:|---|"]
    for label, method, worst, where in frequency_agreement(exporter):
        lines.append("| %s | %s | %.1e | %s |" % (label, method, worst, where))
    car = peer_frequency.arrays(export(exporter, "frequency", *FREQUENCY_DESIGNS[BENCH_DESIGN]))
    peer = {m: best_time(lambda m=m: peer_frequency.evaluate(car, m), 200)[0] * 1e6
            for m in ("direct", "modal")}
    cpp = cpp_benchmarks(build_dir)
    lines += ["", "CPU times on %s, %d frequencies, us (C++: vehicle_bench, median of 5; "
              "numpy: median of 200 calls of `peer_frequency.evaluate`, matrices given):"
              % (BENCH_DESIGN, len(peer_frequency.log_grid(car["grid"]))), "",
              "| | us | numpy direct / this | numpy modal / this |", "|---|---:|---:|---:|"]
    lines.append("| numpy direct (batched 15x15 solves) | %.0f | 1 | |" % peer["direct"])
    lines.append("| numpy modal (one np.linalg.eig) | %.0f | | 1 |" % peer["modal"])
    for name in ("BM_FrequencyLoopOnly", "BM_EvaluateActiveNoCriticalSpeed",
                 "BM_FrequencyLoopDirect"):
        us = cpp[name]
        lines.append("| C++ `%s` | %.0f | %.1f | %.1f |"
                     % (name, us, peer["direct"] / us, peer["modal"] / us))
    like = cpp["BM_FrequencyLoopOnly"]
    lines += ["", "- **numpy over C++, the same frequency loop** (`BM_FrequencyLoopOnly`): modal "
              "**%.1fx**, direct **%.1fx**; over the whole C++ evaluation "
              "(`BM_EvaluateActiveNoCriticalSpeed`, ride indices included): modal %.1fx, "
              "direct %.1fx." % (peer["modal"] / like, peer["direct"] / like,
                                 peer["modal"] / cpp["BM_EvaluateActiveNoCriticalSpeed"],
                                 peer["direct"] / cpp["BM_EvaluateActiveNoCriticalSpeed"])]
    return lines + [""]


def time_section(exporter):
    lines = ["## Time-domain car: scipy `solve_ivp` against the C++ integrator", ""]
    for keys, what in ((TIME_BENCH_DESIGN, "vehicle_time_bench's ideal design"),
                       (TIME_BENCH_DESIGN + ["bumpstop.clearance=0.3"],
                        "the same with the stops at 0.3 in (in contact often)")):
        lines += time_rows(exporter, keys, what)
    return lines


def time_rows(exporter, keys, what):
    ladder = [(m, rtol) for m in ("Radau", "LSODA") for rtol in (1e-1, 1e-2, 1e-3, 1e-4)]
    car, runs = time_agreement(exporter, keys, ladder)
    cpp_s = car["cpp_run_cpu_s"]
    lines = ["### %s" % what, "",
             "`%s`, %g s at a %g ms step, one track realization (seed 1). CPU times, one "
             "thread: the C++ run best of 3, each scipy run once (atol = rtol / 1000)."
             % (" ".join(keys), car["duration_s"], car["step_s"] * 1e3), "",
             "| integrator | rms stroke front/rear in | rel. difference | contacts | work "
             "| cpu s | / C++ |", "|---|---|---:|---|---|---:|---:|",
             "| C++ exponential RK4, `TimeDomainCar::Run` | %s | | %s | %d steps | %.4f | 1 |"
             % (fmt(car["cpp_rms_stroke_in"]), "/".join(map(str, car["cpp_bumpstop_contacts"])),
                car["cpp_integrator_steps"], cpp_s),
             "| C++ track synthesis (once per realization, not in the ratio) | | | | | %.4f | |"
             % car["cpp_track_cpu_s"]]
    fastest = {}
    for (method, rtol), run in runs.items():
        d = stroke_difference(car, run)
        lines.append("| scipy %s, rtol %.0e | %s | %.1e | %s | %d rhs, %d LU | %.2f | %.0f |"
                     % (method, rtol, fmt(run["rms_stroke_in"]), d,
                        "/".join(map(str, run["bumpstop_contacts"])), run["rhs_evaluations"],
                        run["lu_decompositions"], run["cpu_s"], run["cpu_s"] / cpp_s))
        for level in (TIME_TOLERANCE, STRICT_TOLERANCE):
            if d <= level and run["cpu_s"] < fastest.get((method, level), (1e300,))[0]:
                fastest[(method, level)] = (run["cpu_s"], rtol)
    lines.append("")
    for (method, level), (cpu, rtol) in sorted(fastest.items(), key=lambda i: -i[0][1]):
        lines.append("- scipy %s, the fastest run within %g %% of the C++ rms strokes%s: rtol "
                     "%.0e, %.2f s, **%.0fx** the C++ integration."
                     % (method, level * 100, " (the brief's equal accuracy)"
                        if level == TIME_TOLERANCE else "", rtol, cpu, cpu / cpp_s))
    return lines + [""]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="measure and print the ratios")
    run.add_argument("--build-dir", default="build")
    run.add_argument("--write", help="also write the tables to this markdown file")
    chk = sub.add_parser("check", help="assert the agreements on short cases")
    chk.add_argument("--exporter", required=True)
    args = parser.parse_args()
    return measure(args) if args.command == "run" else check(args)


if __name__ == "__main__":
    sys.exit(main())
