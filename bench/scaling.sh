#!/usr/bin/env bash
# How the cost of `motive reason --all` grows with the data: samples of 1x,
# 2x and 4x the demos (--demos-per-task BASE, 2*BASE, 4*BASE: the same 24
# tasks, more demonstrations of each), each imported into a new project file
# and reasoned on all cores; the figure is CPU time. Printed against the reference of linear growth
# from the 1x time measured in the same run (ratio 1.00 = linear).
#   bench/scaling.sh [BUILD_DIR] [WORK_DIR] [BASE]
# BASE defaults to 4 (1x = the 96-demo sample); BASE=1 starts at 24 demos.
set -euo pipefail
build="${1:-build}"
work="${2:-$(mktemp -d)}"
base="${3:-4}"
motive="$build/app/motive"
mkdir -p "$work"
one_s=""
for factor in 1 2 4; do
  per_task=$((base * factor))
  sample="$work/scaling_$per_task"
  if [ ! -f "$sample/domain.json" ]; then
    "$motive" samples kitchen --out "$sample" --no-video --demos-per-task "$per_task" >/dev/null 2>&1
  fi
  rm -f "$work/scaling.db"*
  "$motive" import "$sample" --db "$work/scaling.db" >/dev/null 2>&1
  demos=$(sqlite3 "$work/scaling.db" "select count(*) from demos")
  frames=$(sqlite3 "$work/scaling.db" "select sum(num_frames) from demos")
  # CPU time (user + system) is the figure: wall time on a shared machine
  # follows its load more than the data.
  /usr/bin/time -f "%e %U %S" -o "$work/scaling.time" \
    "$motive" reason --all --db "$work/scaling.db" --json > "$work/scaling.json" 2>/dev/null
  read -r wall user sys < "$work/scaling.time"
  seconds=$(echo "$user + $sys" | bc -l)
  queries=$(sed -n 's/.*"planner_queries": \([0-9]*\).*/\1/p' "$work/scaling.json")
  segments=$(sqlite3 "$work/scaling.db" "select count(*) from segments")
  [ -n "$one_s" ] || one_s="$seconds"
  printf "%dx: %4d demos, %6d frames, %5d segments, %5d planner queries: %7.1f s CPU (%.1f s wall), %.3f s CPU/demo; vs linear growth from 1x: %.2f\n" \
    "$factor" "$demos" "$frames" "$segments" "$queries" "$seconds" "$wall" "$(echo "$seconds / $demos" | bc -l)" \
    "$(echo "$seconds / ($factor * $one_s)" | bc -l)"
done
