#!/usr/bin/env bash
# Quick start, command 2: build (if needed) and run the whole test suite.
#   scripts/test.sh              all tests (unit + reproduction), Release build
#   scripts/test.sh --sanitize   the unit tests under ASan+UBSan (build-asan/)
#   scripts/test.sh --tsan       the recorder and batch tests under TSan (build-tsan/)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--tsan" ]; then
  # ThreadSanitizer over the recorder (its writer thread, concurrent producers,
  # WAL readers) and the batch evaluator (OpenMP, stop requests, recorded
  # studies): Clang with LLVM's libomp and its Archer tool, so that OpenMP's
  # own synchronization is known to TSan (docs/reliability.md).
  CC=clang CXX=clang++ RAILOPT_BUILD_DIR=build-tsan \
    RAILOPT_BUILD_TARGETS="railopt_runner_test railopt_optim_test" \
    bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAILOPT_TSAN=ON \
    -DRAILOPT_BUILD_BENCH=OFF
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
  build-tsan/tests/runner/railopt_runner_test --gtest_filter='Recorder*:Resume*:OptimizeStudy*:SweepStudy*:StoppedStudy*'
  build-tsan/tests/optim/railopt_optim_test --gtest_filter='BatchEvaluator*:Stop*:ModelProblem*:Optimizer*'
elif [ "${1:-}" = "--sanitize" ]; then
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
