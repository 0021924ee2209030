#!/usr/bin/env bash
# Installs every build and test dependency of railopt from Debian packages.
# Idempotent; needs root (or sudo). No other network access is used.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  ninja-build ccache       # the build: Ninja, and ccache's cache outside the tree (CONTRIBUTING.md)
  clang-format             # the format check of .ci/run
  libeigen3-dev            # linear algebra (core physics)
  libboost-dev             # Boost.Odeint (adaptive integrator, header-only)
  libtomlplusplus-dev      # study files
  libcli11-dev             # command line
  nlohmann-json3-dev       # --json output
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev         # benchmarks
  libnlopt-cxx-dev coinor-libipopt-dev libceres-dev  # optimizer and identification layers
  libsqlite3-dev sqlite3   # case recorder (sqlite3: the CLI, for inspecting cases.sqlite)
  libcpp-httplib-dev       # `railopt serve`, the read-only web dashboard (runner/serve/, docs/dashboard.md)
  libfftw3-dev             # Welch PSDs
  liblapack-dev            # reference LAPACK: the eigenvalue-solver benchmark's peer (bench/vehicle/eigen_solver_bench.cc)
  libdlib-dev              # kernel ridge regression: the correction surfaces of [verify] refine
  chromium                 # headless browser check of the HTML reports (tests/report_browser_test.sh)
  python3                  # the main job's results script (scripts/full-car-pneumatic.py)
  clang libclang-rt-14-dev # libFuzzer targets (scripts/fuzz.sh) and the TSan build
  libomp-14-dev            # LLVM's OpenMP with Archer: OpenMP under TSan (scripts/test.sh --tsan)
  python3-dev pybind11-dev python3-numpy  # the Python package (python/, docs/python.md)
  python3-pytest           # its test suite (tests/python/)
  python3-scipy            # examples/python/optuna_or_scipy.py and its test
  python3-matplotlib       # examples/python/plot_front.py (skipped when absent)
  python3-openturns        # the peer of the sensitivity kind's Sobol indices (tests/python/test_sensitivity_peer.py)
  libopenmpi-dev openmpi-bin  # distributed studies: the MPI plugin and mpirun (docs/distributed.md)
  python3-optuna           # test-time peer only: the Optuna adapter of a study as a problem (tests/python/test_problem.py)
  libpagmo-dev             # test-time peer only: pagmo's NSGA-II on a study as a problem (tests/runner/study_problem_pagmo_test.cc)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
