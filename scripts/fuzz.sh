#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets (fuzz/CMakeLists.txt) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into ${BUILD_DIR:-build-fuzz}, and runs every target for SECONDS
# (default 60) on a copy of its checked-in seed corpus (fuzz/corpus/<target>/), PARALLEL
# targets at a time (default 2). Prints, per target, the executions, the corpus size and the
# findings; crash files stay in ${BUILD_DIR}/fuzz-runs/<target>/. Exit status 1 when any target
# found something.
#
#   bash scripts/fuzz.sh 180                          # every target for 3 minutes
#   TARGETS="fuzz_table_lookup fuzz_volume_nrrd" bash scripts/fuzz.sh 60
#
# Needs clang and its libFuzzer runtime (Debian: clang, libclang-rt-14-dev; scripts/setup-fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${BUILD_DIR:-build-fuzz}
parallel=${PARALLEL:-2}
all="fuzz_table_reader fuzz_table_lookup fuzz_volume_nrrd fuzz_volume_nifti fuzz_volume_hdf5 fuzz_volume_npy
     fuzz_image_png fuzz_image_raw fuzz_png_deflate fuzz_manifest fuzz_scene_table fuzz_table_cache
     fuzz_table_hdf5"
targets=${TARGETS:-$all}

# The same configuration as scripts/build.sh (Release), with clang; only the fuzz targets are built.
CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DISOPLANE_BUILD_TESTS=OFF -DISOPLANE_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j"$(nproc)" --target $targets

runs=$build/fuzz-runs
mkdir -p "$runs"
# Findings abort with a report; leaks count as findings. The 2 GiB RSS limit is libFuzzer's
# default, stated so that a run elsewhere means the same.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local t=$1 dir=$runs/$1
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/crashes"
  cp fuzz/corpus/"$t"/* "$dir/corpus/" 2>/dev/null || true
  # -max_total_time stops the run; -timeout makes a slow input (> 25 s) a finding; -rss_limit_mb
  # makes runaway memory one.
  # libhdf5 keeps allocations of a file it failed to open (its free lists and caches, freed only by
  # H5close), which LeakSanitizer would report for every damaged input: leaks are not counted there.
  # It also overflows buffers on crafted files (docs/design/hostile-inputs.md), so that target runs in
  # fork mode, which goes on after a crash; its findings are then triaged by their stacks.
  local extra=(-detect_leaks=1)
  [ "$t" = fuzz_volume_hdf5 ] || [ "$t" = fuzz_table_hdf5 ] && extra=(-detect_leaks=0 -fork=1 -ignore_crashes=1)
  "$build/bin/$t" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -max_len=65536 "${extra[@]}" \
    -print_final_stats=1 -artifact_prefix="$dir/crashes/" "$dir/corpus" >"$dir/log" 2>&1 || true
}

pids=()
for t in $targets; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$parallel" ]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
wait

status=0
printf '%-20s %8s %12s %10s %8s  %s\n' target seconds executions exec/s corpus findings
for t in $targets; do
  dir=$runs/$t
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log" | tail -1)
  # Fork mode prints no final stats: its last status line "#N: cov: ..." counts the executions.
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$dir/log" | tail -1)
  [ -n "$rate" ] || rate=$(sed -n 's/^#[0-9]*: cov:.* exec\/s: \([0-9]*\).*/\1/p' "$dir/log" | tail -1)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  findings=$(find "$dir/crashes" -type f | wc -l)
  printf '%-20s %8s %12s %10s %8s  %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "$corpus" "$findings"
  if [ "$findings" -gt 0 ] || [ -z "$execs" ]; then
    status=1
    find "$dir/crashes" -type f | sed 's/^/    /'
    grep -m3 -E 'ERROR|runtime error|SUMMARY' "$dir/log" | sed 's/^/    /' || true
  fi
done
exit $status
