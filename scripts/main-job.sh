#!/usr/bin/env bash
# Quick start, command 1: install dependencies, build, and run the main job:
#  - the thesis-reproduction studies, writing their tables under results/;
#  - a short Pareto study (ride against power over the local controller's gains)
#    with its HTML report in results/pareto-ride-power/report.html;
#  - the joint design study of the full car with pneumatic actuators (gains,
#    force-loop gain, valve size and speed, dead volume against compressor
#    power; airspring and cylinder, 20 000 evaluations each, ~10 s each) and
#    results/full-car-pneumatic.md, reports in results/full-car-pneumatic/*/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
status=0
for study in studies/pneumatic-reproduction.toml studies/vehicle-reproduction.toml; do
  echo "== railopt run $study --out results"
  ./build/railopt run "$study" --out results || status=$?
done
echo "== railopt run studies/pareto-ride-power.toml --out results/pareto-ride-power"
./build/railopt run studies/pareto-ride-power.toml --out results/pareto-ride-power --overwrite \
  || status=$?
./build/railopt report results/pareto-ride-power || status=$?
echo "== python3 scripts/full-car-pneumatic.py"
python3 scripts/full-car-pneumatic.py || status=$?
exit $status
