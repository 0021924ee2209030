#!/usr/bin/env bash
# The one Clang build of the sanitizer stage (build-asan/): every library with
# ASan+UBSan and libFuzzer's coverage instrumentation, the unit tests linked
# without the fuzzer driver, the fuzz targets with it (-O1, line tables).
# scripts/test.sh --sanitize runs its unit tests, scripts/fuzz.sh its fuzz
# targets; either builds it first. Arguments: targets to build (default all).
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang CXX=clang++ RAILOPT_BUILD_DIR=build-asan RAILOPT_BUILD_TARGETS="$*" \
  bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAILOPT_SANITIZE=ON \
  -DRAILOPT_FUZZ=ON -DRAILOPT_BUILD_BENCH=OFF
