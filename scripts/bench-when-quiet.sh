#!/usr/bin/env bash
# Runs scripts/bench.sh once the host is quiet, by a rule fixed before any
# figure is seen (on a shared host the figures move by tens of percent within
# minutes; choosing after the fact which run to keep would be cherry-picking).
# Once a minute a pinned single-core probe (BM_FrequencyLoopDirect, 0.5 s) is
# read; the first time it is at or under THRESHOLD_US, or at the DEADLINE
# (any `date -d` time), bench.sh starts, whatever the probe then reads. Every
# probe is logged to stderr.
#   scripts/bench-when-quiet.sh THRESHOLD_US DEADLINE [BUILD_DIR]
#   e.g. scripts/bench-when-quiet.sh 1050 "04:45 UTC"
set -euo pipefail
cd "$(dirname "$0")/.."
threshold=${1:?threshold in us, e.g. 1050 (a quiet host reads about 950)}
deadline=$(date -d "${2:?deadline, e.g. \"04:45 UTC\"}" +%s)
build=${3:-build}
probe="$build/bench/vehicle/vehicle_bench"
[ -x "$probe" ] || { echo "$probe not built" >&2; exit 1; }
while :; do
  us=$(taskset -c $(($(nproc) - 1)) "$probe" --benchmark_filter='BM_FrequencyLoopDirect$' \
    --benchmark_min_time=0.5 --benchmark_format=json 2>/dev/null |
    python3 -c "import json,sys; print(round(json.load(sys.stdin)['benchmarks'][0]['real_time']))")
  echo "$(date -u +%T) probe $us us" >&2
  if [ "$us" -le "$threshold" ] || [ "$(date +%s)" -ge "$deadline" ]; then
    echo "$(date -u +%T) starting scripts/bench.sh" >&2
    exec bash scripts/bench.sh "$build"
  fi
  sleep 60
done
