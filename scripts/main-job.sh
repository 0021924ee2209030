#!/usr/bin/env bash
# Quick start, command 1: install dependencies, build, and run the main job:
#  - the thesis-reproduction studies, writing their tables under results/;
#  - the short Pareto studies (ride against power, and against power and stroke,
#    over the local controller's gains; ride against supply flow of the pneumatic
#    single-mass model) with their HTML reports in results/pareto-*/report.html
#    (reports are regenerated here, not committed);
#  - the joint design study of the full car with pneumatic actuators (gains,
#    force-loop gain, valve size and speed, dead volume, travel against
#    compressor power, under the designer's limits; airspring and cylinder) at
#    the thesis's 1.5 in clearance (no feasible front) and at 2.0 in, every
#    front design verified on the time-domain car, with a short budget (the
#    full study: railopt run studies/pareto-full-car-pneumatic.toml, or
#    scripts/full-car-pneumatic.py --full) and results/full-car-pneumatic.md,
#    reports in results/full-car-pneumatic/*/;
#  - where the ideal-actuator stroke and force excess sits
#    (results/stroke-excess.md);
#  - the time-domain car against the frequency-domain car
#    (results/vehicle-time.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
status=0
for study in studies/pneumatic-reproduction.toml studies/vehicle-reproduction.toml; do
  echo "== railopt run $study --out results"
  ./build/railopt run "$study" --out results || status=$?
done
for study in pareto-ride-power pareto-ride-power-stroke pareto-pneumatic-flow; do
  echo "== railopt run studies/$study.toml --out results/$study"
  ./build/railopt run "studies/$study.toml" --out "results/$study" --overwrite || status=$?
  ./build/railopt report "results/$study" || status=$?
done
echo "== python3 scripts/stroke-excess.py"
PYTHONPATH=build/python /usr/bin/python3 scripts/stroke-excess.py > /dev/null || status=$?
echo "== python3 scripts/full-car-pneumatic.py"
python3 scripts/full-car-pneumatic.py || status=$?
echo "== python3 scripts/vehicle-time-check.py"
python3 scripts/vehicle-time-check.py || status=$?
exit $status
