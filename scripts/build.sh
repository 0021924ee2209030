#!/usr/bin/env bash
# Configures and builds railopt (Release) into build/ (or $RAILOPT_BUILD_DIR);
# $RAILOPT_BUILD_TARGETS (space-separated) builds only those targets.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${RAILOPT_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" > "$build_dir.configure.log" 2>&1 \
  || { cat "$build_dir.configure.log"; exit 1; }
# shellcheck disable=SC2086  # the target list is split on purpose
cmake --build "$build_dir" -j"$(nproc)" ${RAILOPT_BUILD_TARGETS:+--target $RAILOPT_BUILD_TARGETS}
