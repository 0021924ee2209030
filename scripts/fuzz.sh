#!/usr/bin/env bash
# Builds the libFuzzer targets (Clang, ASan + UBSan; docs/fuzzing.md) in the
# sanitizer build build-asan/ (scripts/sanitizer-build.sh, shared with
# scripts/test.sh --sanitize) and runs each for a bounded time.
#   scripts/fuzz.sh                      every target, 60 s each
#   scripts/fuzz.sh fuzz_set_value       the targets named
#   RAILOPT_FUZZ_SECONDS=600 scripts/fuzz.sh
#   RAILOPT_FUZZ_JOBS=1                  targets run at once (default: 2)
# Each target fuzzes a scratch copy of its seed corpus and regression inputs
# (build-asan/fuzz-run/<target>/corpus), so the repository is never written.
# Prints one line per target and exits 1 if any found a crash, a leak, a
# sanitizer report, an unexpected exception, a timeout or an out-of-memory; the
# input that did it is kept in build-asan/fuzz-crashes/, the log in
# build-asan/fuzz-run/. Its last line, "tests: N run", counts the targets.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${RAILOPT_FUZZ_SECONDS:-60}
jobs=${RAILOPT_FUZZ_JOBS:-2}
build_dir=build-asan
all_targets=(fuzz_study_file fuzz_time_history_csv fuzz_measured_psd_csv fuzz_track_psd_csv
             fuzz_set_value fuzz_cases_where)
targets=("${all_targets[@]}")
[ $# -gt 0 ] && targets=("$@")
start=$(date +%s)

bash scripts/sanitizer-build.sh "${targets[@]}"
built=$(date +%s)

work=$build_dir/fuzz-run
crashes=$build_dir/fuzz-crashes
rm -rf "$work"
mkdir -p "$work" "$crashes"

# fuzz TARGET: runs it for $seconds into $work/TARGET.log and .rc.
fuzz() {
  local target=$1 corpus=$work/$1/corpus
  mkdir -p "$corpus"
  for seeds in fuzz/corpus/"$target" fuzz/regressions/"$target"; do
    if [ -d "$seeds" ]; then cp -r "$seeds"/. "$corpus"/; fi
  done
  local options=(-max_total_time="$seconds" -print_final_stats=1 -timeout=10
                 -rss_limit_mb=2048 -artifact_prefix="$crashes/$target-")
  [ -f fuzz/"$target".dict ] && options+=(-dict=fuzz/"$target".dict)
  local rc=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build_dir/fuzz/$target" "${options[@]}" "$corpus" < /dev/null > "$work/$target.log" 2>&1 \
    || rc=$?
  echo "$rc" > "$work/$target.rc"
}

running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz "$target" &
  running=$((running + 1))
done
wait

# What a failed run found: libFuzzer's or a sanitizer's first error line.
finding() {
  grep -m1 -hoE "ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer): [a-z-]+[^(]*|runtime error: .*|uncaught exception.*|terminate called after.*" \
    "$1" || echo "exit code $(cat "${1%.log}.rc")"
}

failed=0
for target in "${targets[@]}"; do
  log=$work/$target.log
  execs=$(grep -m1 -oE "stat::number_of_executed_units: [0-9]+" "$log" | grep -oE "[0-9]+$" || true)
  if [ "$(cat "$work/$target.rc")" = 0 ]; then
    printf "fuzz: %-24s %10s executions  ok\n" "$target" "${execs:-?}"
  else
    failed=1
    input=$(grep -m1 -oE "Test unit written to [^ ]+" "$log" | sed 's/Test unit written to //' || true)
    printf "fuzz: %-24s %10s executions  FOUND %s (input: %s, log: %s)\n" "$target" \
      "${execs:-?}" "$(finding "$log")" "${input:-none}" "$log"
  fi
done
echo "fuzz: built in $((built - start)) s, fuzzed in $(($(date +%s) - built)) s" \
  "($seconds s per target, $jobs at once)"
echo "tests: ${#targets[@]} run"
exit "$failed"
