#!/usr/bin/env bash
# Parallel efficiency of distributed studies on this machine, and rank 0's
# cost per evaluation (docs/distributed.md, results/benchmarks.md).
#   bench/mpi/scaling.sh [build/railopt]
# A Latin-hypercube sweep of the oscillator model with `solver.busy_s` (each
# evaluation spins that long, as a real model of that cost would) runs in one
# process on one thread (T1), then under mpirun on 2 and 3 ranks of one thread
# each (1 and 2 workers; rank 0 dispatches and records). Efficiency per worker:
# T1 / (workers x T). Rank 0's cost: the same sweep of free evaluations
# (busy_s = 0) on 2 ranks, wall time per evaluation.
set -euo pipefail
railopt=${1:-build/railopt}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cat > "$work/osc.toml" <<'TOML'
[study]
model = "oscillator"
TOML
study() {  # study BUSY_S SAMPLES
  cat <<TOML
[study]
kind = "sweep"
model = "osc.toml"
set = { "solver.busy_s" = $1 }
[[variables]]
key = "oscillator.stiffness"
lower = 1000.0
upper = 4000.0
[[variables]]
key = "oscillator.damping"
lower = 50.0
upper = 400.0
[sweep]
method = "lhs"
samples = $2
seed = 1
TOML
}
# seconds COMMAND...: the sweep's own wall time (summary.sweep_wall_time_s:
# dispatch, evaluation, gathering and recording; not the processes' start-up)
# of a run that records into a fresh folder.
seconds() {
  rm -rf "$work/out"
  "$@" --out "$work/out" --quiet --json 2> /dev/null |
    python3 -c "import json, sys; print(json.load(sys.stdin)['summary']['sweep_wall_time_s'])"
}
mpi() {
  local ranks=$1
  shift
  mpirun --oversubscribe -np "$ranks" --mca btl self,tcp --mca btl_tcp_if_include lo \
    --mca oob_tcp_if_include lo "$railopt" "$@"
}
echo "| evaluation | points | 1 process, 1 thread | 2 ranks (1 worker) | 3 ranks (2 workers, oversubscribed) |"
echo "|---|---:|---:|---:|---:|"
for setup in "0.0005 4000" "0.1 40"; do
  read -r busy samples <<< "$setup"
  study "$busy" "$samples" > "$work/sweep.toml"
  t1=$(seconds "$railopt" run "$work/sweep.toml" --threads 1)
  t2=$(seconds mpi 2 run "$work/sweep.toml" --threads 1)
  t3=$(seconds mpi 3 run "$work/sweep.toml" --threads 1)
  python3 - "$busy" "$samples" "$t1" "$t2" "$t3" <<'PY'
import sys
busy, n, t1, t2, t3 = sys.argv[1], int(sys.argv[2]), *map(float, sys.argv[3:])
print(f"| {float(busy) * 1e3:g} ms | {n} | {t1:.2f} s | {t2:.2f} s ({100 * t1 / t2:.1f} %) "
      f"| {t3:.2f} s ({100 * t1 / (2 * t3):.1f} %) |")
PY
done
study 0 20000 > "$work/free.toml"
tfree1=$(seconds "$railopt" run "$work/free.toml" --threads 1)
tfree2=$(seconds mpi 2 run "$work/free.toml" --threads 1)
python3 - "$tfree1" "$tfree2" <<'PY'
import sys
t1, t2 = map(float, sys.argv[1:])
n = 20000
per = t2 / n
print()
print(f"rank 0, free evaluations: {n} in {t2:.2f} s on 2 ranks = {1e6 * per:.1f} us per evaluation "
      f"({n / t2:.0f} evaluations/s; one process alone: {1e6 * t1 / n:.1f} us)")
for cost in (0.0005, 0.1):
    for threads in (1, 32):
        saturation = cost / per / threads
        print(f"  {cost * 1e3:g} ms evaluations, {threads} threads per rank: rank 0 saturates at "
              f"about {saturation:.0f} worker ranks")
demand = 256 * 1 / 0.1
print(f"  256 ranks x 1 thread of 0.1 s evaluations ask {demand:.0f} evaluations/s: rank 0 busy "
      f"{100 * demand * per:.1f} % of the time")
PY
