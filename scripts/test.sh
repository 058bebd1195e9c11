#!/usr/bin/env bash
# Installs the dependencies, builds motive and runs every test; then builds the
# reasoning and store suites with ASan and UBSan (build-asan/) and runs them
# under the sanitizers (scripts/sanitize.sh --quick; docs/reliability.md), and
# fuzzes each bundle reader and the PLY mesh reader for 10 s with a fixed seed
# (scripts/fuzz.sh).
# This is the README's test command; .ci/run calls it and nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 900
bash scripts/sanitize.sh --quick
MOTIVE_FUZZ_SEED=1 bash scripts/fuzz.sh domain_json demo_json scene_camera scene_gt poses_csv mesh_ply
