#!/usr/bin/env bash
# Builds motive and its tests with AddressSanitizer and UndefinedBehaviorSanitizer
# (MOTIVE_SANITIZE=ON, GCC) into build-asan/ and runs the unit tests under them.
#   scripts/sanitize.sh              every test
#   scripts/sanitize.sh REGEX        only the ctest names matching REGEX (e.g. 'store/|exporters/')
# Any sanitizer report fails its test. Leaks are checked, except inside Mesa,
# LibTorch and FFmpeg (scripts/lsan.supp: once-per-process driver state).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${MOTIVE_JOBS:-2}"
regex="${1:-.}"
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIVE_SANITIZE=ON -DMOTIVE_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$jobs"
built=$(date +%s)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
status=0
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 -R "$regex" || status=$?
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s"
exit $status
