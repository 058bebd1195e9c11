#!/usr/bin/env bash
# Runs every benchmark and prints its figures (see docs/performance.md).
#   bench/run.sh [BUILD_DIR]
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
echo "== overlay video export against an ffmpeg transcode"
bash bench/overlay_bench.sh "$build" "$work/overlay"
