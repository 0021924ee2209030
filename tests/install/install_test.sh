#!/usr/bin/env bash
# Install test: installs a build tree into a temporary prefix, checks the
# installed layout (CLI, libraries, headers, CMake package, pkg-config file),
# then builds examples/downstream against it as a user outside the tree would,
# runs it, and checks that find_package() refuses an incompatible version.
#
#   tests/install/install_test.sh BUILD_DIR SOURCE_DIR
#
# Needs a finished build of BUILD_DIR (the install does not build). Exits
# non-zero at the first failed check, naming it.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/railopt-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
version=0.2.0
# The static libraries railopt::<name>, and the headers' folders include/railopt/<folder>.
libraries=(core model vehicle pneumatic optim identify signal track ride ode analytic
  runner_base cluster record study design data report report_svg)
header_folders=(core model vehicle pneumatic optim identify signal track ride ode analytic
  runner/base runner/cluster runner/record runner/study runner/design runner/data runner/report
  runner/report/svg)
# Interface targets: railopt::runner (every room, kind and model), the kinds, the
# models' registrations.
interfaces=(runner kinds vehicle_models pneumatic_models analytic_models kind_optimize)

step() { echo "install_test: $*"; }
pass() { echo "  ok: $*"; }
fail() {
  echo "install_test: FAIL: $*" >&2
  exit 1
}
# fail, with the last lines of a log.
fail_log() {
  local log=$1
  shift
  echo "---- last lines of $(basename "$log") ----" >&2
  tail -n 40 "$log" >&2
  echo "----" >&2
  fail "$@"
}

# --- install -----------------------------------------------------------------
step "installing $build into $prefix"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
  fail_log "$tmp/install.log" "cmake --install failed"
pass "cmake --install"

# --- layout ------------------------------------------------------------------
step "checking the installed layout"
[[ -x $prefix/bin/railopt ]] || fail "bin/railopt missing or not executable"
cli_version=$("$prefix/bin/railopt" --version 2>&1) || fail "bin/railopt --version failed: $cli_version"
[[ $cli_version == *"$version"* ]] || fail "bin/railopt --version prints '$cli_version', not $version"
pass "bin/railopt --version: $cli_version"

config=$(find "$prefix" -path '*/cmake/railopt/railoptConfig.cmake' -print -quit)
[[ -n $config ]] || fail "railoptConfig.cmake not installed"
config_dir=$(dirname "$config")
libdir=$(dirname "$(dirname "$config_dir")")  # PREFIX/lib (or lib64, ...)
[[ $config_dir == "$prefix/lib/cmake/railopt" ]] ||
  echo "  note: the CMake package is in ${config_dir#"$prefix"/}, not lib/cmake/railopt"
for file in railoptConfig.cmake railoptConfigVersion.cmake railoptTargets.cmake; do
  [[ -f $config_dir/$file ]] || fail "${config_dir#"$prefix"/}/$file not installed"
done
pass "CMake package: ${config_dir#"$prefix"/}/railoptConfig{,Version}.cmake, railoptTargets.cmake"

for library in "${libraries[@]}"; do
  [[ -f $libdir/librailopt_$library.a ]] || fail "${libdir#"$prefix"/}/librailopt_$library.a not installed"
  grep -q "railopt::$library\b" "$config_dir/railoptTargets.cmake" ||
    fail "railoptTargets.cmake does not define railopt::$library"
done
for target in "${interfaces[@]}"; do
  grep -q "railopt::$target\b" "$config_dir/railoptTargets.cmake" ||
    fail "railoptTargets.cmake does not define railopt::$target"
done
for folder in "${header_folders[@]}"; do
  compgen -G "$prefix/include/railopt/$folder/*.h" >/dev/null ||
    fail "no headers in include/railopt/$folder/"
done
pass "libraries, headers and targets of: ${libraries[*]} (and ${interfaces[*]})"
for header in vehicle/vehicle_model.h runner/study/run.h runner/study/study_file.h model/model.h \
  model/model_registry.h core/error.h; do
  [[ -f $prefix/include/railopt/$header ]] || fail "include/railopt/$header not installed"
done
# Only include/ is installed: the installed headers are exactly the tree's
# include/railopt/ (less the dashboard's, which is not installed), so no
# internal header (one beside its library's sources) is.
installed=$(cd "$prefix/include" && find railopt -name '*.h' | sort)
public=$(cd "$source/include" && find railopt -name '*.h' -not -path 'railopt/runner/serve/*' | sort)
[[ $installed == "$public" ]] ||
  fail "the installed headers differ from include/: $(diff <(echo "$public") <(echo "$installed") | head)"
for internal in identify_internal.h recorder_sqlite.h svg_parts.h plot_aliases.h; do
  if find "$prefix" -name "$internal" | grep -q .; then fail "internal header $internal installed"; fi
done
pass "$(wc -l <<<"$installed") headers installed, those of include/ only; no internal header"
# Every <railopt/...> an installed header includes must be installed too (a
# generated header, say, left in the build tree).
missing=$(cd "$prefix/include" &&
  { grep -rhoE '^#include <railopt/[^>]+>' railopt || true; } | sed -E 's/^#include <(.*)>$/\1/' | sort -u |
  while read -r included; do [[ -f $included ]] || echo "$included"; done)
[[ -z $missing ]] || fail "installed headers include headers that are not installed: $missing"
pass "every <railopt/...> include of the installed headers resolves"
# The package must not point back into the trees it was built from.
if grep -lF -e "$build" -e "$source" "$config_dir"/*.cmake "$libdir"/pkgconfig/railopt.pc 2>/dev/null; then
  fail "the installed package files above name the build or source tree"
fi
pass "no installed package file names $build or $source"

# --- studies and data ----------------------------------------------------------
step "checking the installed studies"
for file in studies/vehicle.toml studies/data/table-3.4.1.toml studies/pareto-full-car-pneumatic.toml; do
  [[ -f $prefix/share/railopt/$file ]] || fail "share/railopt/$file not installed"
done
pass "share/railopt/studies with its data"
# A study by its bare name, from a folder that has none: found in the install.
mkdir -p "$tmp/elsewhere"
keys=$(cd "$tmp/elsewhere" && "$prefix/bin/railopt" keys vehicle 2>&1) ||
  fail "railopt keys vehicle from $tmp/elsewhere failed: $keys"
[[ $keys == *"table-3.4.1.toml"* ]] ||
  fail "railopt keys vehicle did not read share/railopt/studies/vehicle.toml with its data"
pass "railopt keys vehicle, from a folder without studies, reads the installed study"

# --- Python package ------------------------------------------------------------
# Installed beside the libraries (RAILOPT_PYTHON_INSTALL_DIR) when the build has it.
if [ -d "$build/python/railopt" ]; then
  step "checking the installed Python package"
  python_dir=$(find "$prefix/lib" -path '*-packages/railopt' -type d | head -n 1)
  [ -n "$python_dir" ] || fail "no railopt Python package under $prefix/lib/*/*-packages"
  imported=$(cd "$tmp" && PYTHONPATH=$(dirname "$python_dir") /usr/bin/python3 -c \
    "import railopt; print(railopt.__file__, railopt.__version__)") ||
    fail "the installed railopt package does not import"
  case $imported in
    "$python_dir"/*" $version") pass "import railopt from the install: $imported" ;;
    *) fail "import railopt gave $imported, not $python_dir/... $version" ;;
  esac
fi

# --- pkg-config --------------------------------------------------------------
step "checking pkg-config"
[[ -f $libdir/pkgconfig/railopt.pc ]] || fail "${libdir#"$prefix"/}/pkgconfig/railopt.pc not installed"
export PKG_CONFIG_PATH=$libdir/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}
pc_version=$(pkg-config --modversion railopt 2>&1) || fail "pkg-config --modversion railopt: $pc_version"
[[ $pc_version == "$version" ]] || fail "pkg-config --modversion railopt prints '$pc_version', not $version"
pass "pkg-config --modversion railopt: $pc_version"
cflags=$(pkg-config --cflags railopt 2>&1) || fail "pkg-config --cflags railopt: $cflags"
# A relocatable railopt.pc (prefix=${pcfiledir}/../..) gives the include folder
# as PREFIX/lib/pkgconfig/../../include: compare the folders, not the texts.
names_include=false
# shellcheck disable=SC2086 # the flags, one word each
for flag in $cflags; do
  if [[ $flag == -I* && $(realpath -m "${flag#-I}") == "$(realpath "$prefix/include")" ]]; then
    names_include=true
  fi
done
$names_include || fail "pkg-config --cflags railopt does not name $prefix/include: $cflags"
pass "pkg-config --cflags railopt names $prefix/include"
unset PKG_CONFIG_PATH

# --- downstream project ------------------------------------------------------
# The compiler of the build tree: static libraries are linked by the consumer.
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
downstream_args=(-S "$source/examples/downstream" -DCMAKE_PREFIX_PATH="$prefix"
  -DCMAKE_BUILD_TYPE=Release ${cxx:+-DCMAKE_CXX_COMPILER="$cxx"}
  # Only the temporary prefix may provide railopt.
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

step "configuring examples/downstream against $prefix"
cmake "${downstream_args[@]}" -B "$tmp/downstream" -DCMAKE_COMPILE_WARNING_AS_ERROR=ON \
  >"$tmp/configure.log" 2>&1 || fail_log "$tmp/configure.log" "configuring examples/downstream failed"
found_dir=$(sed -n 's/^railopt_DIR:[A-Z]*=//p' "$tmp/downstream/CMakeCache.txt")
# find_package(railopt) is quiet when nothing is missing: no dependency's own
# discovery messages (Ceres's SuiteSparse and METIS lines) in the configure log.
if grep -nE 'METIS|SuiteSparse|Could NOT find|Found Ceres|Found (Eigen|Boost|OpenMP)' \
  "$tmp/configure.log"; then
  fail_log "$tmp/configure.log" "find_package(railopt) printed its dependencies' discovery"
fi
pass "find_package(railopt) is quiet"
[[ $found_dir == "$config_dir" ]] || fail "find_package(railopt) found $found_dir, not $config_dir"
pass "find_package(railopt 0.2 REQUIRED) found $found_dir"

step "building examples/downstream (-Wall -Wextra -Wpedantic, warnings as errors)"
cmake --build "$tmp/downstream" -j "$(nproc)" >"$tmp/build.log" 2>&1 ||
  fail_log "$tmp/build.log" "building examples/downstream failed"
if grep -q 'warning:' "$tmp/build.log"; then
  fail_log "$tmp/build.log" "building examples/downstream gave warnings"
fi
pass "built without warnings"

step "running railopt_downstream studies/vehicle.toml studies/optimize-gains.toml"
status=0
(cd "$source" &&
  "$tmp/downstream/railopt_downstream" studies/vehicle.toml studies/optimize-gains.toml) \
  >"$tmp/run.out" 2>"$tmp/run.err" || status=$?
sed 's/^/  | /' "$tmp/run.out"
if [[ $status -ne 0 ]]; then
  cat "$tmp/run.err" >&2
  fail "railopt_downstream exited with $status"
fi
metric=$(sed -nE 's/^model vehicle: rms_front_accel_g = (.*)$/\1/p' "$tmp/run.out")
[[ -n $metric ]] || fail "no 'model vehicle: rms_front_accel_g = ...' line in the output"
# A plain decimal number (not nan or inf), greater than zero.
awk -v x="$metric" 'BEGIN { exit !(x ~ /^[0-9.]+([eE][-+]?[0-9]+)?$/ && x + 0 > 0) }' ||
  fail "rms_front_accel_g = '$metric' is not a finite positive number"
pass "rms_front_accel_g = $metric"
grep -qE '^study optimize-gains \(kind optimize\): [1-9][0-9]* cases, goal met$' "$tmp/run.out" ||
  fail "no 'study optimize-gains (kind optimize): N cases, goal met' line in the output"
evaluations=$(grep -oE '"evaluations":[0-9]+' "$tmp/run.out" | head -n 1 | cut -d: -f2)
[[ ${evaluations:-0} -gt 0 ]] || fail "the optimize summary reports no evaluations"
pass "optimize-gains ran: $evaluations evaluations, goal met"

# --- pkg-config consumer ------------------------------------------------------
# The same program built from railopt.pc alone, with a plain --libs: the
# libraries are static, so railopt.pc lists their dependencies as public.
step "building examples/downstream/main.cc with pkg-config --cflags --libs railopt"
pc_flags=$(PKG_CONFIG_PATH=$libdir/pkgconfig pkg-config --cflags --libs railopt)
# shellcheck disable=SC2086 # the flags, one word each
"${cxx:-c++}" -std=c++20 -Wall -Wextra -Wpedantic -Werror "$source/examples/downstream/main.cc" \
  $pc_flags -o "$tmp/railopt_downstream_pc" >"$tmp/pc-build.log" 2>&1 ||
  fail_log "$tmp/pc-build.log" "building with pkg-config's flags failed"
(cd "$source" && "$tmp/railopt_downstream_pc" studies/vehicle.toml studies/optimize-gains.toml) \
  >"$tmp/pc-run.out" 2>&1 || fail_log "$tmp/pc-run.out" "the pkg-config build of railopt_downstream failed"
grep -qxF "model vehicle: rms_front_accel_g = $metric" "$tmp/pc-run.out" ||
  fail_log "$tmp/pc-run.out" "the pkg-config build printed another rms_front_accel_g than $metric"
pass "built, linked and ran; rms_front_accel_g = $metric again"

# --- version compatibility ---------------------------------------------------
# SameMinorVersion: 0.2.0 satisfies find_package(railopt 0.2) only; 0.3 (newer)
# and 0.1 (an older minor version, whose API 0.2 may have changed) are refused.
for requested in 0.3 0.1; do
  step "checking that find_package(railopt $requested) fails"
  if cmake "${downstream_args[@]}" -B "$tmp/downstream-$requested" \
    -DRAILOPT_REQUIRED_VERSION="$requested" >"$tmp/configure-$requested.log" 2>&1; then
    fail_log "$tmp/configure-$requested.log" "find_package(railopt $requested) accepted version $version"
  fi
  grep -q "compatible with requested version \"$requested\"" "$tmp/configure-$requested.log" ||
    fail_log "$tmp/configure-$requested.log" \
      "configure with railopt $requested failed, but not for the version"
  pass "find_package(railopt $requested) refused $version"
done

step "PASS"
