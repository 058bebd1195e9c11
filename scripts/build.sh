#!/usr/bin/env bash
# Configures and builds motive into build/ (Release with debug info), on
# as many cores as the machine has, at most the 2 CI has by default.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${MOTIVE_JOBS:-2}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build build -j"$jobs"
