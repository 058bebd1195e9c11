#!/usr/bin/env bash
# Configures and builds motive into build/ (optimized, with line tables:
# -g1 is enough for backtraces, perf and sanitizer reports, and compiles in
# about two thirds of the time of full -g; pass
# -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" for a debugger's build),
# on as many cores as the machine has, at most the 2 CI has by default.
# MOTIVE_TARGETS="motive ..." builds only those targets (scripts/demo.sh builds
# the executable alone, not the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${MOTIVE_JOBS:-2}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "$@" >/dev/null
targets=()
for t in ${MOTIVE_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j"$jobs" "${targets[@]}"
