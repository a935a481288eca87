#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Builds isoplane with AddressSanitizer and UndefinedBehaviorSanitizer (-DISOPLANE_SANITIZE=ON,
# Debug) and runs the test suite there. Any sanitizer report aborts the test that triggered it,
# so a clean ctest run is a pass.
#
#   scripts/sanitize.sh                 # the whole suite
#   scripts/sanitize.sh -R hardcases    # extra arguments go to ctest (here: the hard-case suite only)
#
# Environment: BUILD_DIR (default <repo>/build-asan), JOBS (default 2).
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$repo/build-asan}
jobs=${JOBS:-2}
start=$(date +%s)

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DISOPLANE_SANITIZE=ON -DISOPLANE_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)

# halt_on_error / -fno-sanitize-recover: the first finding fails the test. detect_leaks reports
# memory still reachable from nowhere at exit. Tools that the tests run as programs inherit these.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
(cd "$build" && ctest -j "$jobs" --output-on-failure "$@") || status=$?
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s, exit status $status ($build)"
exit $status
