#!/usr/bin/env bash
# Configures and builds railopt (Release) into build/ (or $RAILOPT_BUILD_DIR);
# $RAILOPT_BUILD_TARGETS (space-separated) builds only those targets. Ninja,
# unity batches and ccache (when installed) keep a full build short on two
# cores (CONTRIBUTING.md, "Building"); RAILOPT_UNITY=0 compiles file by file.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${RAILOPT_BUILD_DIR:-build}
generator=()
# A folder configured before keeps its generator.
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja > /dev/null; then
  generator=(-G Ninja)
fi
mkdir -p "$build_dir"
# ccache when its cache folder can be written (an empty or missing cache only
# costs time; an unwritable one would fail every compile).
use_ccache=ON
if command -v ccache > /dev/null; then
  cache_dir=$(ccache --get-config cache_dir 2> /dev/null || true)
  if [ -z "$cache_dir" ] || ! mkdir -p "$cache_dir" 2> /dev/null || [ ! -w "$cache_dir" ]; then
    echo "build: ccache's folder '$cache_dir' cannot be written: compiling without ccache"
    use_ccache=OFF
  fi
fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_UNITY_BUILD="$([ "${RAILOPT_UNITY:-1}" = 0 ] && echo OFF || echo ON)" \
  -DRAILOPT_CCACHE="$use_ccache" \
  "$@" > "$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
# shellcheck disable=SC2086  # the target list is split on purpose
cmake --build "$build_dir" -j"$(nproc)" ${RAILOPT_BUILD_TARGETS:+--target $RAILOPT_BUILD_TARGETS}
