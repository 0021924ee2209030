#!/usr/bin/env bash
# Quick start, command 2: build (if needed) and run the whole test suite.
#   scripts/test.sh              all tests (every label), Release build (build/)
#   scripts/test.sh --sanitize   the unit tests under ASan+UBSan (Clang, build-asan/,
#                                the build the fuzz targets share: scripts/fuzz.sh)
#   scripts/test.sh --tsan       the recorder and batch tests under TSan (build-tsan/);
#                                --build-only or --run-only after it does half
# Each prints "tests: N run" last, the count .ci/run reports.
set -euo pipefail
cd "$(dirname "$0")/.."

# ctest_count LOG: the number of tests a ctest run reported.
ctest_count() {
  grep -oE "tests passed, [0-9]+ tests failed out of [0-9]+" "$1" | grep -oE "[0-9]+$" || echo 0
}

# ThreadSanitizer over the recorder (its writer thread, concurrent producers,
# WAL readers) and the batch evaluator (OpenMP, stop requests, recorded
# studies): Clang with LLVM's libomp and its Archer tool, so that OpenMP's own
# synchronization is known to TSan (docs/reliability.md). These tests run over
# the analytic oscillator, so the build leaves out the vehicle and pneumatic
# physics (and identify, which needs the vehicle).
tsan_build() {
  CC=clang CXX=clang++ RAILOPT_BUILD_DIR=build-tsan \
    RAILOPT_BUILD_TARGETS="railopt_runner_test railopt_optim_test" \
    bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAILOPT_TSAN=ON \
    -DRAILOPT_BUILD_BENCH=OFF "-DRAILOPT_ONLY_DOMAINS=core;model;analytic;ride;signal"
}
tsan_run() {
  # libomp itself is not instrumented: Archer asks TSan to ignore its internals.
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1"
  export OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so
  # The canary: TSan must see a deliberate OpenMP race with these settings.
  clang++ -fsanitize=thread -fopenmp -g -O1 tests/sanitizer/tsan_canary.cc -o build-tsan/tsan_canary
  if build-tsan/tsan_canary > /dev/null 2> build-tsan/tsan_canary.log; then
    echo "tsan: the canary's deliberate race was not reported: TSan is not working"; exit 1
  fi
  grep -q "WARNING: ThreadSanitizer: data race" build-tsan/tsan_canary.log
  echo "tsan: the canary's deliberate race is reported"
  build-tsan/tests/runner/railopt_runner_test \
    --gtest_filter='Recorder*:Resume*:OptimizeStudy*:SweepStudy*:StoppedStudy*' | tee build-tsan/runner.log
  build-tsan/tests/optim/railopt_optim_test \
    --gtest_filter='BatchEvaluator*:Stop*:ModelProblem*:Optimizer*' | tee build-tsan/optim.log
  # The canary counts as one test.
  local passed
  passed=$(awk '/^\[  PASSED  \]/ { n += $4 } END { print n + 0 }' build-tsan/runner.log \
    build-tsan/optim.log)
  echo "tests: $((passed + 1)) run"
}

if [ "${1:-}" = "--tsan" ]; then
  [ "${2:-}" = "--run-only" ] || tsan_build
  [ "${2:-}" = "--build-only" ] || tsan_run
elif [ "${1:-}" = "--sanitize" ]; then
  bash scripts/sanitizer-build.sh
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -L unit --output-on-failure -j"$(nproc)" | tee build-asan.ctest.log
  echo "tests: $(ctest_count build-asan.ctest.log) run"
else
  bash scripts/build.sh
  # Every label, the 1000-trial interval-coverage check of the identification
  # ("coverage", ~2 min on one core) included.
  ctest --test-dir build --output-on-failure -j"$(nproc)" | tee build.ctest.log
  echo "tests: $(ctest_count build.ctest.log) run"
fi
