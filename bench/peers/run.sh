#!/usr/bin/env bash
# The peer comparisons of bench/peers/README.md on the build in BUILD_DIR
# (default build/): prints the agreements, the times and the ratios.
#   bash bench/peers/run.sh [BUILD_DIR] [--write results/peers.md]
# Needs peers_export and vehicle_bench built there, and numpy and scipy in
# /usr/bin/python3.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build_dir=${1:-build}
shift || true
exec /usr/bin/python3 "$here/peers.py" run --build-dir "$build_dir" "$@"
