#!/usr/bin/env bash
# Runs every libFuzzer target built in BUILD_DIR (make fuzz) for SECONDS each,
# JOBS at a time (default: the cores; each target is one process, so CI's
# 9 targets x 30 s take 2.5 minutes on 2 cores rather than 4.5). Each grows its
# corpus in BUILD_DIR/fuzz/corpus/<name>/
# (kept between runs, never committed) from the example files CMake copied to
# BUILD_DIR/fuzz/seeds/<name>/ and from fuzz/seeds/<name>/; a crash leaves its
# input in BUILD_DIR/fuzz/artifacts/<name>/ and fails the run once every
# target has run. Full logs: BUILD_DIR/fuzz/logs/<name>.log.
#
# usage: fuzz/run.sh BUILD_DIR SECONDS [JOBS]
set -uo pipefail
build=$1
seconds=$2
jobs=${3:-$(nproc)}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
# Any report is a failure, with the stack that explains it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

shopt -s nullglob
fuzzers=("$build"/fuzz/*_fuzzer)
if [ ${#fuzzers[@]} -eq 0 ]; then
  echo "fuzz: no *_fuzzer in $build/fuzz: build them first (make fuzz)" >&2
  exit 2
fi
# One target: its summary line in $log.summary, its exit status in
# $log.status (the runs go on in the background, several at once).
run_one() {
  local exe=$1
  local name corpus artifacts log dict start status elapsed runs cov size
  name=$(basename "$exe" _fuzzer)
  corpus=$build/fuzz/corpus/$name
  artifacts=$build/fuzz/artifacts/$name
  log=$build/fuzz/logs/$name.log
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  rm -f "$log.summary" "$log.status"
  dict=()
  if [ -f "$source_dir/fuzz/dicts/$name.dict" ]; then
    dict=(-dict="$source_dir/fuzz/dicts/$name.dict")
  fi
  # -timeout: an input that takes 10 s under ASan is a bug (a loop or an
  # allocation a header made the reader do), reported like a crash.
  # -max_len: libFuzzer's default for small seeds; from the 38 kB CARMEN
  # excerpt it would take 38 kB, and run 8 times fewer inputs.
  # stdin is /dev/null: nothing may wait on a terminal.
  start=$(date +%s)
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" \
    "$corpus" "$build/fuzz/seeds/$name" "$source_dir/fuzz/seeds/$name" \
    </dev/null >"$log" 2>&1
  status=$?
  elapsed=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  size=$(find "$corpus" -type f | wc -l)
  {
    if [ $status -eq 0 ]; then
      echo "fuzz: $name: ok, ${runs:-?} runs in ${elapsed}s, ${cov:-cov: ?}, corpus $size"
    else
      echo "fuzz: $name: FAILED (exit $status) after ${elapsed}s; log $log"
      grep -E 'ERROR|SUMMARY|contract broken|threw|Check failed|runtime error|Test unit written' "$log" | head -20
    fi
  } >"$log.summary"
  echo "$status" >"$log.status"
}

for exe in "${fuzzers[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
  run_one "$exe" &
done
wait
# In the targets' order, whichever finished first.
failed=()
for exe in "${fuzzers[@]}"; do
  name=$(basename "$exe" _fuzzer)
  log=$build/fuzz/logs/$name.log
  cat "$log.summary"
  [ "$(cat "$log.status")" = 0 ] || failed+=("$name")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}" >&2
  exit 1
fi
