#!/usr/bin/env bash
# Builds motive and its tests with AddressSanitizer and UndefinedBehaviorSanitizer
# (MOTIVE_SANITIZE=ON, GCC) and runs the unit tests under them.
#   scripts/sanitize.sh              every suite (the whole build, in build-asan/)
#   scripts/sanitize.sh --quick      the CI subset (scripts/test.sh runs it): only the
#                                    libraries and test executables of reasoning and
#                                    store are built, and only their tests run
#   scripts/sanitize.sh REGEX        the whole build; only the ctest names matching
#                                    REGEX run (e.g. 'store/|exporters/')
# MOTIVE_ASAN_DIR chooses the build folder (default build-asan), MOTIVE_JOBS the
# parallelism (default 2). Any sanitizer report fails its test. Leaks are
# checked, except inside Mesa, LibTorch and FFmpeg (scripts/lsan.supp:
# once-per-process library state). docs/reliability.md, "Sanitizers".
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${MOTIVE_JOBS:-2}"
dir="${MOTIVE_ASAN_DIR:-build-asan}"
targets=()
suites=()
regex="."
case "${1:-}" in
  --quick)
    targets=(--target test_reasoning_all test_store_all)
    # One process per suite, not ctest's one per test: an instrumented start
    # costs seconds on a loaded machine. The rnn suite (tests/rnn, LibTorch)
    # is not in this subset: instrumenting LibTorch's translation unit alone
    # costs about 7 min of CPU.
    suites=(reasoning store)
    ;;
  -*) echo "sanitize.sh: unknown option $1 (use --quick or a ctest regex)" >&2; exit 2 ;;
  "") ;;
  *) regex="$1" ;;
esac
start=$(date +%s)
# -O1 -g1: what the sanitizers' documentation advises (reports with lines,
# frames intact), and a third faster to compile than -O2 -g.
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DMOTIVE_SANITIZE=ON -DMOTIVE_BUILD_BENCH=OFF >/dev/null
cmake --build "$dir" -j"$jobs" "${targets[@]}"
built=$(date +%s)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
status=0
if ((${#suites[@]})); then
  for suite in "${suites[@]}"; do
    # As ctest would run it: from the tests folder, with the test environment.
    (cd "$dir/tests" && MOTIVE_TEST=1 "./test_${suite}_all" --gtest_brief=1) || { echo "sanitize.sh: $suite suite FAILED" >&2; status=1; }
  done
else
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 1800 -R "$regex" || status=$?
fi
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s"
exit $status
