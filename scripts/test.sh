#!/usr/bin/env bash
# Quick start, command 2: build (if needed) and run the whole test suite.
#   scripts/test.sh              all tests (unit + reproduction), Release build
#   scripts/test.sh --sanitize   the unit tests under ASan+UBSan (build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  RAILOPT_BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DRAILOPT_SANITIZE=ON -DRAILOPT_BUILD_BENCH=OFF
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -L unit --output-on-failure -j"$(nproc)"
else
  bash scripts/build.sh
  # Every label, the 1000-trial interval-coverage check of the identification
  # ("coverage", ~150 s on one core) included.
  ctest --test-dir build --output-on-failure -j"$(nproc)"
fi
