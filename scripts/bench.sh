#!/usr/bin/env bash
# Runs every benchmark on an otherwise idle machine and writes
# results/benchmarks.md (figures against the targets). Single-core
# figures are pinned to one core with taskset. The file's "## History" section
# (earlier runs of record and the conditions they ran in) is kept as it is.
#   scripts/bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Single-core suites run on the last core: on this VM core 0 also takes the
# host's interrupts (the same benchmark measured ~25 % slower there).
pin="taskset -c $(($(nproc) - 1))"
run() {  # run NAME BINARY "LAUNCHER" [BENCHMARK ARGUMENTS...]
  local name=$1 binary=$2 launcher=$3; shift 3
  if [ ! -x "$binary" ]; then echo "skip $name: $binary not built" >&2; return; fi
  echo "== $name" >&2
  # shellcheck disable=SC2086  # the launcher is words ("$pin" or none)
  $launcher "$binary" "$@" --benchmark_format=json --benchmark_out="$out/$name.json" \
    --benchmark_out_format=json > /dev/null
}
# The host's state at the start and the end of the run: one single-core kernel
# (the direct frequency loop, 154 complex 15x15 LU solves), pinned. On a quiet
# host it reads ~950 us (session 3); a loaded host reads more, and every
# figure below is then disturbed alike. Printed in the results' header.
probe() {
  if [ -x "$build/bench/vehicle/vehicle_bench" ]; then
    $pin "$build/bench/vehicle/vehicle_bench" --benchmark_filter='BM_FrequencyLoopDirect$' \
      --benchmark_min_time=0.5 --benchmark_format=json 2>/dev/null |
      python3 -c "import json,sys; print(round(json.load(sys.stdin)['benchmarks'][0]['real_time']))"
  fi
}
probe_start=$(probe)
echo "== host probe: ${probe_start:-?} us" >&2
run pneumatic "$build/bench/pneumatic/railopt_pneumatic_bench" "$pin"
run vehicle "$build/bench/vehicle/vehicle_bench" "$pin" --benchmark_repetitions=5
run vehicle_pneumatic "$build/bench/vehicle/vehicle_pneumatic_bench" "$pin" \
  --benchmark_filter=PneumaticOverIdeal
run vehicle_time "$build/bench/vehicle/vehicle_time_bench" "$pin" --benchmark_repetitions=5
run engine "$build/bench/runner/railopt_engine_bench" "" --benchmark_filter='-(Pareto|Batch)' \
  --benchmark_repetitions=5
# Parallel efficiency of the batches of 1000: rounds of (1 thread, 2 threads)
# for the vehicle and the pneumatic model in turn, so both thread counts see
# the same host minutes. The 1-thread run is pinned to each core in turn and
# the least time over all rounds is the reference: the fastest single core
# the machine offered, so the efficiency is not flattered by a slow core.
rounds=${RAILOPT_BENCH_ROUNDS:-12}
if [ -x "$build/bench/runner/railopt_engine_bench" ]; then
  echo "== batch efficiency ($rounds rounds)" >&2
  for i in $(seq 1 "$rounds"); do
    for model in Vehicle Airmass; do
      for threads in 1 2; do
        launcher=""
        [ "$threads" = 1 ] && launcher="taskset -c $((i % $(nproc)))"
        # shellcheck disable=SC2086  # the launcher is words
        $launcher "$build/bench/runner/railopt_engine_bench" \
          --benchmark_filter="${model}Batch1000/$threads/" --benchmark_min_time=1 \
          --benchmark_format=json 2>/dev/null |
          python3 -c "import json,sys; b=json.load(sys.stdin)['benchmarks'][0]; print('$i $model $threads', b['real_time'])"
      done
    done
    # The machine's own ceiling in the same minutes: two 1-thread vehicle
    # batches in two processes at once, pinned to cores 0 and 1. They share no
    # memory, heap or lock, so their slowdown against t1 is the hardware's (or
    # the host's) and bounds what any threading code can reach.
    for core in $(seq 0 $(($(nproc) - 1))); do
      taskset -c "$core" "$build/bench/runner/railopt_engine_bench" \
        --benchmark_filter="VehicleBatch1000/1/" --benchmark_min_time=1 \
        --benchmark_format=json 2>/dev/null |
        python3 -c "import json,sys; b=json.load(sys.stdin)['benchmarks'][0]; print('$i Vehicle pair', b['real_time'])" &
    done
    wait
  done > "$out/batch_rounds.txt"
fi
run optim "$build/bench/optim/railopt_optim_bench" ""
run identify "$build/bench/identify/railopt_identify_bench" "$pin"
run signal "$build/bench/signal/railopt_signal_bench" "$pin" --benchmark_repetitions=5
# The recorder's cost: the 20 000-case Pareto study without and with the
# recorder, in alternating pairs (host noise drifts over minutes: pairs cancel it).
pairs=${RAILOPT_BENCH_PAIRS:-12}
if [ -x "$build/bench/runner/railopt_engine_bench" ]; then
  echo "== recorder ($pairs alternating pairs)" >&2
  for i in $(seq 1 "$pairs"); do
    for f in 0 1; do
      "$build/bench/runner/railopt_engine_bench" --benchmark_filter="Pareto.*recorder:$f/" \
        --benchmark_format=json 2>/dev/null |
        python3 -c "import json,sys; b=json.load(sys.stdin)['benchmarks'][0]; print($f, b['real_time'], b.get('recorder_cpu_share_pct', ''))"
    done
  done > "$out/recorder_pairs.txt"
fi
# Before and after, in the same minutes: with RAILOPT_BENCH_BASE=DIR (a folder
# holding an earlier build's vehicle_bench, vehicle_pneumatic_bench and
# vehicle_time_bench), the speed figures of both builds in alternating rounds on
# the same core; the least time of each over the rounds is compared.
base=${RAILOPT_BENCH_BASE:-}
if [ -n "$base" ]; then
  mkdir -p "$out/before-after"
  for i in $(seq 1 "${RAILOPT_BENCH_BA_ROUNDS:-3}"); do
    for side in before after; do
      dir="$build/bench/vehicle"
      [ "$side" = before ] && dir=$base
      echo "== before/after round $i: $side" >&2
      $pin "$dir/vehicle_bench" --benchmark_format=json \
        --benchmark_filter='BM_EvaluateActiveNoCriticalSpeed$|BM_CriticalSpeed(Passive|ActiveLag1)$|BM_FrequencyLoopDirect$' \
        > "$out/before-after/$side-vehicle-$i.json" 2> /dev/null
      $pin "$dir/vehicle_pneumatic_bench" --benchmark_filter='StudyBox' --benchmark_format=json \
        > "$out/before-after/$side-pneumatic-$i.json" 2> /dev/null
      $pin "$dir/vehicle_time_bench" --benchmark_filter='BM_Realization/pneumatic:1$' \
        --benchmark_format=json > "$out/before-after/$side-time-$i.json" 2> /dev/null
    done
  done
fi
# The peers (bench/peers) and, with RAILOPT_BENCH_MILLION=1, the
# million-evaluation study (scripts/million-study.sh, about 10 min) write their
# own results files; their headline figures are quoted below.
if [ -x "$build/bench/peers/peers_export" ]; then
  echo "== peers" >&2
  bash bench/peers/run.sh "$build" --write results/peers.md > /dev/null 2>&1 ||
    echo "peers: failed (results/peers.md not rewritten)" >&2
fi
if [ "${RAILOPT_BENCH_MILLION:-0}" = 1 ]; then
  echo "== million-evaluation study" >&2
  bash scripts/million-study.sh "$build" > /dev/null
fi
probe_end=$(probe)
echo "== host probe: ${probe_end:-?} us" >&2
python3 - "$out" "${probe_start:-?}" "${probe_end:-?}" "$(date -u +%FT%TZ)" <<'PY'
import glob, json, os, platform, sys
out = sys.argv[1]
probe_start, probe_end, finished = sys.argv[2], sys.argv[3], sys.argv[4]
rows = []
minimum = {}  # run_name -> least real time over the repetitions
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    doc = json.load(open(path))
    ctx = doc["context"]
    for b in doc["benchmarks"]:
        if b.get("run_type") == "iteration" and b.get("repetitions", 1) > 1:
            key = b["run_name"]
            minimum[key] = min(minimum.get(key, float("inf")), b["real_time"])
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    doc = json.load(open(path))
    ctx = doc["context"]
    for b in doc["benchmarks"]:
        repeated = b.get("repetitions", 1) > 1
        if repeated and not (b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"):
            continue
        unit = b.get("time_unit", "ns")
        counters = {k: v for k, v in b.items() if k not in (
            "name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "aggregate_name", "aggregate_unit")}
        least = minimum.get(b.get("run_name")) if repeated else None
        rows.append((os.path.basename(path)[:-5], b["name"], b["real_time"], b["cpu_time"], unit,
                     ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                               for k, v in counters.items()), least))
lines = ["# Benchmarks", "",
         "Generated by `scripts/bench.sh` (Google Benchmark, Release build); do not edit by hand "
         "above the History section. "
         f"Machine: {os.cpu_count()} cores, {platform.machine()}, "
         f"{ctx.get('mhz_per_cpu', '?')} MHz; single-core suites pinned to the last core. "
         "Where repetitions were run: the median, and the least time of the repetitions (on a "
         "shared host, noise only ever adds time: the least is the figure least disturbed by "
         "other load; the derived figures below use it).", "",
         f"Host probe (`BM_FrequencyLoopDirect`, pinned, 0.5 s) at the start and the end of the "
         f"run: {probe_start} us and {probe_end} us; a quiet host reads about 950 us. "
         f"Run finished {finished}.", "",
         "| suite | benchmark | wall (median) | least wall | cpu | counters |",
         "|---|---|---:|---:|---:|---|"]
for suite, name, real_, cpu, unit, counters, least in rows:
    least_text = f"{least:.4g} {unit}" if least is not None else ""
    lines.append(f"| {suite} | `{name}` | {real_:.4g} {unit} | {least_text} | {cpu:.4g} {unit} | "
                 f"{counters} |")
def median(v):
    v = sorted(v)
    return 0.5 * (v[(len(v) - 1) // 2] + v[len(v) // 2])
lines += ["", "## Derived figures against the targets", "",
          "| figure | value | target |", "|---|---:|---|"]
realization = minimum.get("BM_Realization/pneumatic:1")
if realization is not None:
    lines.append("| time-domain car: 60 s at a 1 ms output step with pneumatic actuators, one "
                 "core (track synthesis and integration; least of 5 repetitions of "
                 f"`BM_Realization/pneumatic:1`) | {realization:.4g} ms | <= 50 ms |")
rounds_path = os.path.join(out, "batch_rounds.txt")
if os.path.exists(rounds_path):
    times = {}  # (model, threads) -> [ms per round]
    pair = {}   # round -> [ms of each concurrent 1-thread vehicle process]
    for l in open(rounds_path):
        if l.strip():
            i, model, threads, ms = l.split()
            if threads == "pair":
                pair.setdefault(i, []).append(float(ms))
            else:
                times.setdefault((model, int(threads)), []).append(float(ms))
    for model, label in (("Vehicle", "vehicle batch of 1000"),
                         ("Airmass", "pneumatic batch of 1000")):
        t1, t2 = times.get((model, 1), []), times.get((model, 2), [])
        if not t1 or not t2:
            continue
        for threads, t in ((1, t1), (2, t2)):
            lines.insert(lines.index("## Derived figures against the targets") - 1,
                         f"| engine | `BM_{model}Batch1000/{threads}` ({len(t)} rounds) | "
                         f"{median(t):.4g} ms | {min(t):.4g} ms | | |")
        ratios = sorted(100 * a / (2 * b) for a, b in zip(t1, t2))
        lines.append(f"| parallel efficiency, {label}, 2 threads: least t1 / (2 least t2) over "
                     f"{len(t1)} rounds | {100 * min(t1) / (2 * min(t2)):.1f} % (speedup "
                     f"{min(t1) / min(t2):.2f}x; per round: median {median(ratios):.1f} %, range "
                     f"{ratios[0]:.1f}-{ratios[-1]:.1f} %) | >= 90 % (1.8x) |")
        pair_means = [sum(v) / len(v) for v in pair.values() if len(v) > 1]
        if model == "Vehicle" and pair_means:
            lines.append(f"| the machine's ceiling for it: least t1 / least mean time of two 1-thread "
                         f"processes run at once, {len(pair_means)} rounds | "
                         f"{100 * min(t1) / min(pair_means):.1f} % (per-round process slowdown: "
                         f"median {100 * (median(pair_means) / median(t1) - 1):+.1f} %) | "
                         f"(bounds the figure above) |")
            lines.append(f"| the threaded batch against those two processes: least process mean "
                         f"/ (2 least t2) | {100 * min(pair_means) / (2 * min(t2)):.1f} % | "
                         f"(the engine's own share; 100 % = no loss of its own) |")
pairs_path = os.path.join(out, "recorder_pairs.txt")
if os.path.exists(pairs_path):
    pairs = [l.split() for l in open(pairs_path) if l.strip()]
    off = [float(p[1]) for p in pairs if p[0] == "0"]
    on = [float(p[1]) for p in pairs if p[0] == "1"]
    share = [float(p[2]) for p in pairs if p[0] == "1" and len(p) > 2]
    if off and on:
        diffs = [b - a for a, b in zip(off, on)]
        lines.append(f"| 20 000-case vehicle Pareto study, wall, median of {len(off)} "
                     f"alternating pairs: without / with recorder | {median(off):.2f} s / "
                     f"{median(on):.2f} s | < 60 s |")
        lines.append(f"| recorder cost: median of the pairs' differences / median without | "
                     f"{100 * median(diffs) / median(off):.1f} % (pairs: "
                     + ", ".join(f"{d:+.2f}" for d in diffs) + " s) | < 5 % |")
        lines.append(f"| recorder cost: least with / least without - 1 | "
                     f"{100 * (min(on) / min(off) - 1):.1f} % ({min(on):.2f} s / "
                     f"{min(off):.2f} s) | < 5 % |")
        if share:
            lines.append(f"| recorder's own CPU (writer thread + rendering) / the run's process "
                         f"CPU, median of {len(share)} runs | {median(share):.2f} % (range "
                         f"{min(share):.2f}-{max(share):.2f} %) | (direct part of the cost) |")
# Before and after (RAILOPT_BENCH_BASE): the least of the rounds per figure.
ba = os.path.join(out, "before-after")
if os.path.isdir(ba):
    least = {}  # (side, figure) -> least value
    def keep(side, key, value):
        least[(side, key)] = min(least.get((side, key), float("inf")), value)
    for path in glob.glob(os.path.join(ba, "*.json")):
        side = os.path.basename(path).split("-")[0]
        for b in json.load(open(path))["benchmarks"]:
            keep(side, b["name"], b["cpu_time"])
            if "ratio" in b:
                keep(side, "ratio", b["ratio"])
    figures = [
        ("BM_FrequencyLoopDirect", "host probe (`BM_FrequencyLoopDirect`, the same work in both)", "us", ""),
        ("BM_EvaluateActiveNoCriticalSpeed", "vehicle evaluation, no critical speed", "us", "<= 150 us"),
        ("BM_CriticalSpeedPassive", "critical speed, passive", "us", "<= 300 us"),
        ("BM_CriticalSpeedActiveLag1", "critical speed, active lag1", "us", "<= 300 us"),
        ("ratio", "pneumatic car over the ideal one, study box (`BM_PneumaticOverIdealStudyBox`)", "x", "<= 1.3x"),
        ("BM_Realization/pneumatic:1", "60 s of time-domain car, pneumatic actuators, one core", "ms", "<= 50 ms"),
    ]
    rounds = len(glob.glob(os.path.join(ba, "after-vehicle-*.json")))
    lines += ["", "## Before and after", "",
              f"The earlier build's binaries (`RAILOPT_BENCH_BASE`) and this build's, in {rounds} "
              "alternating rounds on the same core; the least cpu time of each over the rounds "
              "(the ratio: its least).", "",
              "| figure | before | after | after / before | target |", "|---|---:|---:|---:|---|"]
    for key, label, unit, target in figures:
        b, a = least.get(("before", key)), least.get(("after", key))
        if b is None or a is None:
            continue
        fmt = (lambda v: f"{v:.2f}x") if unit == "x" else (lambda v: f"{v:.4g} {unit}")
        lines.append(f"| {label} | {fmt(b)} | {fmt(a)} | {a / b:.2f} | {target} |")
# The peers' and the million-evaluation study's headline figures, from their
# own results files (their tables and method are there).
quoted = []
if os.path.exists("results/peers.md"):
    quoted += [l.rstrip() for l in open("results/peers.md")
               if l.startswith("- **numpy over C++") or ("the brief's equal accuracy" in l)]
if os.path.exists("results/million-study.md"):
    body = [l.rstrip() for l in open("results/million-study.md")][1:]  # less its title
    quoted += ["", "From results/million-study.md:"] + body
if quoted:
    lines += ["", "## Peers and a million evaluations", "",
              "From results/peers.md (bench/peers/run.sh, rewritten by this run when "
              "`peers_export` is built):", ""] + quoted
# The hand-written history of earlier runs survives a new run.
history = ""
if os.path.exists("results/benchmarks.md"):
    old = open("results/benchmarks.md").read()
    if "\n## History" in old:
        history = old[old.index("\n## History"):]
open("results/benchmarks.md", "w").write("\n".join(lines) + "\n" + history)
print("wrote results/benchmarks.md")
PY
