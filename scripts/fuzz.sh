#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan + libFuzzer) into
# build-fuzz/ and runs each one on its seed corpus (tests/fuzz/corpus/NAME).
#   scripts/fuzz.sh            each target for 10 s (the quick mode)
#   scripts/fuzz.sh --long     each target for 10 min (MOTIVE_FUZZ_SECONDS overrides)
#   scripts/fuzz.sh TARGET...  only these (domain_json demo_json scene_camera scene_gt poses_csv models_info
#                              mesh_ply shell_tokenizer shell_line find_query set_param; the last four link the
#                              whole app)
# MOTIVE_FUZZ_SEED=N fixes libFuzzer's seed (CI uses 1, so that a CI run can
# be repeated exactly); without it each run draws its own.
# New inputs go to build-fuzz/corpus/NAME (the seeds in the repository stay
# as they are); a crash leaves build-fuzz/artifacts/NAME/crash-* and exits 1.
# Every crash found becomes a regression input under tests/fuzz/regressions/
# (tests/reliability/fuzz_corpus_test.cc replays them in the unit tests).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${MOTIVE_FUZZ_SECONDS:-10}"
targets=()
for arg in "$@"; do
  case "$arg" in
    --long) seconds="${MOTIVE_FUZZ_SECONDS:-600}" ;;
    -*) echo "usage: scripts/fuzz.sh [--long] [TARGET...]" >&2; exit 2 ;;
    *) targets+=("$arg") ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(domain_json demo_json scene_camera scene_gt poses_csv models_info mesh_ply
                                     shell_tokenizer shell_line find_query set_param)
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 is not installed (scripts/install-deps.sh)" >&2; exit 1; }

jobs="${MOTIVE_JOBS:-2}"
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DMOTIVE_FUZZ=ON -DMOTIVE_SANITIZE=ON -DMOTIVE_WERROR=OFF -DMOTIVE_BUILD_TESTS=OFF -DMOTIVE_BUILD_BENCH=OFF \
  -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >/dev/null
cmake --build build-fuzz -j"$jobs" --target "${targets[@]/#/fuzz_}"

# Leaks are real findings in our parsers; the fixed domain of the targets is
# a static that lives as long as the process.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
seed_flag=()
[ -n "${MOTIVE_FUZZ_SEED:-}" ] && seed_flag=(-seed="$MOTIVE_FUZZ_SEED")
status=0
for name in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$name" "build-fuzz/artifacts/$name"
  echo "== fuzz_$name: ${seconds} s"
  if ! "build-fuzz/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
      "${seed_flag[@]}" -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$name/" \
      "build-fuzz/corpus/$name" "tests/fuzz/corpus/$name" 2> "build-fuzz/artifacts/$name/log.txt"; then
    echo "fuzz_$name FAILED: see build-fuzz/artifacts/$name/log.txt" >&2
    tail -40 "build-fuzz/artifacts/$name/log.txt" >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "build-fuzz/artifacts/$name/log.txt" | tr '\n' ' '
  echo
done
exit $status
