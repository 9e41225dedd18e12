#!/usr/bin/env bash
# make install as a consumer meets it: installs the build into a temporary
# prefix, builds examples/calibrate_one against it (find_package(lrfcal),
# lrfcal::lrfcal, <lrfcal/lrfcal.h>), then runs it on scans the installed
# lrfcal simulates on the asymmetric map and checks the pose it prints.
# A second consumer asks for the plot component and writes a PNG.
#
#   install_test.sh BUILD_DIR SOURCE_DIR [CMAKE [CXX_COMPILER]]
set -euo pipefail

build=$1
source=$2
cmake=${3:-cmake}
cxx=${4:-c++}
tmp=$(mktemp -d /tmp/lrfcal_install_test_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

fail() {
  echo "install_test: $*" >&2
  exit 1
}
# Runs a command quietly; on failure shows its output.
quiet() {
  local log=$tmp/step.log
  "$@" >"$log" 2>&1 || { cat "$log" >&2; fail "failed: $*"; }
}

quiet "$cmake" --install "$build" --prefix "$prefix"
config=$(find "$prefix" -name lrfcalConfig.cmake)
[ -n "$config" ] || fail "no lrfcalConfig.cmake under $prefix"
for file in include/lrfcal/lrfcal.h include/lrfcal/core/map.h \
  include/lrfcal/solvers/calibrate.h include/lrfcal/plot/calibration_plot.h \
  bin/lrfcal; do
  [ -e "$prefix/$file" ] || fail "$file is not installed"
done
# The public surface is small (issue 17): at most 15 headers, none of the
# implementation's internal/ ones, and every one compiles on its own with
# nothing but the installed tree (the include check below).
headers=$(cd "$prefix/include" && find . -name '*.h' | sort)
count=$(echo "$headers" | wc -l)
[ "$count" -le 15 ] || fail "$count headers are installed, over 15: $headers"
if echo "$headers" | grep -q internal; then
  fail "an internal header is installed: $headers"
fi
for header in $headers; do
  echo "#include \"${header#./}\"" >"$tmp/one.cc"
  quiet "$cxx" -std=c++17 -fsyntax-only -I"$prefix/include" \
    -I"$prefix/include/lrfcal" \
    -I/usr/include/eigen3 "$tmp/one.cc"
done
if grep -rl '#include <pcl' "$prefix/include" >/dev/null; then
  fail "an installed header includes PCL"
fi
# Nothing installed may name the machine it was built on: the installed
# command must not look for files in the clone (issue 17), nor its CHECK
# messages print the builder's paths. The prefix's own files (the CMake
# package) name only the prefix.
for tree in "$(cd "$source" && pwd -P)" "$(cd "$build" && pwd -P)"; do
  leaks=$(grep -rlF "$tree" "$prefix" || true)
  [ -z "$leaks" ] || fail "installed files name the build machine's $tree: $leaks"
done
[ ! -e "$prefix/bin/lrfcal_study" ] || fail "the studies' tool is installed"

# The example, as its README says to build it. -Werror: the consumer's own
# code (the installed headers are system headers to it).
quiet "$cmake" -S "$source/examples/calibrate_one" -B "$tmp/example" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror"
grep -q "^lrfcal_DIR:PATH=$prefix/" "$tmp/example/CMakeCache.txt" ||
  fail "the example found another lrfcal: $(grep lrfcal_DIR "$tmp/example/CMakeCache.txt")"
quiet "$cmake" --build "$tmp/example" -j2

map=$source/data/maps/asymmetric.csv
quiet "$prefix/bin/lrfcal" simulate --map="$map" --pose=75,0,90 \
  --sensor=sim180 --sweeps=10 --seed=7 --out="$tmp/scans.csv"
# The paper's scenario B guess, 5.5 m off; the heading is unknown.
status=0
"$tmp/example/calibrate_one" "$map" "$tmp/scans.csv" 73.55 -5.28 \
  >"$tmp/out" 2>"$tmp/err" || status=$?
[ "$status" = 0 ] || {
  cat "$tmp/out" "$tmp/err" >&2
  fail "calibrate_one exited $status"
}
cat "$tmp/out"
# "pose      x 75.0012 m, y -0.0021 m, theta 90.003 deg": 10 sweeps at
# sigma 50 mm give a few millimetres.
read -r x y theta < <(sed -n 's/^pose *x \(.*\) m, y \(.*\) m, theta \(.*\) deg$/\1 \2 \3/p' "$tmp/out")
[ -n "${theta:-}" ] || fail "no pose line"
awk -v x="$x" -v y="$y" -v t="$theta" 'BEGIN {
  d = t - 90; if (d < 0) d = -d
  exit !((x - 75) ^ 2 + y ^ 2 < 0.02 ^ 2 && d < 0.2) }' ||
  fail "pose $x, $y, $theta is not 75, 0, 90"
grep -q "^std *x [0-9.]* mm, y [0-9.]* mm, theta [0-9.]* deg$" "$tmp/out" ||
  fail "no std line"
grep -q "^status    ok$" "$tmp/out" || fail "not 'status ok'"

# Bad input: exit 2 and one line naming the file.
status=0
"$tmp/example/calibrate_one" "$tmp/missing.csv" "$tmp/scans.csv" 73.55 -5.28 \
  >/dev/null 2>"$tmp/err" || status=$?
[ "$status" = 2 ] || fail "a missing map exited $status, not 2"
[ "$(wc -l <"$tmp/err")" = 1 ] && grep -q "missing.csv" "$tmp/err" ||
  fail "not one line naming the file: $(cat "$tmp/err")"

# The plot component: lrfcal::lrfcal_plot and cairo through the package.
mkdir -p "$tmp/plot_src"
cat >"$tmp/plot_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(plot_consumer LANGUAGES CXX)
find_package(lrfcal REQUIRED COMPONENTS plot)
add_executable(plot_consumer main.cc)
target_link_libraries(plot_consumer PRIVATE lrfcal::lrfcal lrfcal::lrfcal_plot)
CMAKE
cat >"$tmp/plot_src/main.cc" <<'CC'
#include <lrfcal/lrfcal.h>

#include "plot/calibration_plot.h"

int main(int, char** argv) {
  const lrfcal::Map map = lrfcal::LoadMap(argv[1]);
  lrfcal::CalibrationResult result;
  result.pose = lrfcal::Pose2(75, 0, lrfcal::DegToRad(90));
  lrfcal::PlotCalibration(map, result, lrfcal::CalibrationPlotContext(),
                          lrfcal::PlotOptions())
      .Write(argv[2]);
}
CC
quiet "$cmake" -S "$tmp/plot_src" -B "$tmp/plot" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx"
quiet "$cmake" --build "$tmp/plot" -j2
quiet "$tmp/plot/plot_consumer" "$map" "$tmp/plot.png"
[ -s "$tmp/plot.png" ] || fail "the plot consumer wrote no PNG"
echo "install_test: ok"
