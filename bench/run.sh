#!/usr/bin/env bash
# Runs every benchmark and prints its figures (see docs/performance.md).
#   bench/run.sh [BUILD_DIR]
# MOTIVE_SCALING_BASE=N sets the 1x of the scaling benchmark to N demos per
# task (default 4: the 96-demo sample, so 4x is 384 demos; 1 is quicker).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/app/motive" samples kitchen --out "$work/kitchen" --no-video >/dev/null 2>&1
echo "== import"
bash bench/import_bench.sh "$build" "$work"
echo "== planning: RRT* against the exact planar reference"
"$build/bench/bench_planning" 100
echo "== reasoning on the sample"
bash bench/reason_bench.sh "$build" "$work"
echo "== reasoning cost for 1x, 2x and 4x the demos"
bash bench/scaling.sh "$build" "$work" "${MOTIVE_SCALING_BASE:-4}"
echo "== peak memory of import and reason"
bash bench/memory.sh "$build" "$work"
echo "== determinism: the same seed in two processes; agreement across seeds 1..5"
bash bench/determinism.sh "$build" "$work"
if [ -f bench/overlay_bench.sh ]; then
  echo "== overlay video export against an ffmpeg transcode"
  bash bench/overlay_bench.sh "$build" "$work/overlay"
fi
