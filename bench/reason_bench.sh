#!/usr/bin/env bash
# Wall time of `motive reason --all` on the generated sample on all cores,
# and planner queries per second; the reference is the same run on one core
# (--jobs 1), measured in the same script.
#   bench/reason_bench.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
run() {  # jobs → seconds, queries
  rm -f "$work/reason.db"*
  "$motive" import "$work/kitchen" --db "$work/reason.db" >/dev/null 2>&1
  local start end
  start=$(date +%s.%N)
  "$motive" reason --all --db "$work/reason.db" --jobs "$1" --json > "$work/reason.json" 2>/dev/null
  end=$(date +%s.%N)
  echo "$(echo "$end - $start" | bc -l) $(sed -n 's/.*"planner_queries": \([0-9]*\).*/\1/p' "$work/reason.json")"
}
read -r all_s queries < <(run "$(nproc)")
read -r one_s _ < <(run 1)
printf "reason --all, %d cores: %.2f s, %d planner queries, %.1f queries/s\n" "$(nproc)" "$all_s" "$queries" "$(echo "$queries / $all_s" | bc -l)"
printf "reason --all, 1 core:  %.2f s\n" "$one_s"
printf "ratio: %.2f x faster on %d cores\n" "$(echo "$one_s / $all_s" | bc -l)" "$(nproc)"
