#!/usr/bin/env bash
# What --jobs buys `motive samples kitchen` (with video, 640x480) and
# `motive export video --all`: each at --jobs 2 against --jobs 1 (the
# reference), measured side by side in the same run, and the outputs
# compared byte for byte (they must be the same).
#   bench/jobs_bench.sh [BUILD_DIR] [WORK_DIR] [DEMOS]
# DEMOS: the first N demos of the sample (default 8, about a twelfth of the
# 96; ALL=1 also times the whole 96 once at --jobs 2). Each side runs RUNS
# times (default 2), alternating with the other so that both see the same
# load; the fastest run counts. The machine's load (uptime) is printed
# before and after: on a shared machine, run it when that is low.
set -euo pipefail
build="${1:-build}"
work="${2:-$(mktemp -d)}"
demos="${3:-8}"
runs="${RUNS:-2}"
motive="$build/app/motive"
mkdir -p "$work"
cores=$(nproc)
load_before=$(uptime | sed 's/.*load average: //')

best() { sort -g | head -1; }
time_of() {  # seconds of wall time of the command (its output discarded)
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$end - $start" | bc -l
}
same() {  # "same" when the two folders hold the same files, byte for byte
  if diff -r "$1" "$2" >/dev/null; then echo same; else echo DIFFERENT; fi
}
kitchen() {  # kitchen JOBS OUT [ENV...]
  local jobs="$1" out="$2"
  shift 2
  rm -rf "$out"
  env "$@" "$motive" samples kitchen --out "$out" --max-demos "$demos" --jobs "$jobs"
}

# samples kitchen, with video.
k1=() k2=()
for i in $(seq "$runs"); do
  k1+=("$(time_of kitchen 1 "$work/kitchen1")")
  k2+=("$(time_of kitchen 2 "$work/kitchen2")")
done
k1_s=$(printf '%s\n' "${k1[@]}" | best)
k2_s=$(printf '%s\n' "${k2[@]}" | best)
kitchen_same=$(same "$work/kitchen1" "$work/kitchen2")
# llvmpipe's own threads (LP_NUM_THREADS, default: the cores) beside the jobs.
k0_s=$(time_of kitchen 2 "$work/kitchen0" LP_NUM_THREADS=0)
lp0_same=$(same "$work/kitchen1" "$work/kitchen0")
frames=0
for f in "$work"/kitchen1/demos/*/demo.json; do
  frames=$((frames + $(sed -n 's/.*"num_frames": \([0-9]*\).*/\1/p' "$f")))
done

# export video --all over the same demos, reasoned with a short planner budget.
rm -f "$work/kitchen.db"
"$motive" import "$work/kitchen1" --db "$work/kitchen.db" >/dev/null 2>&1
"$motive" reason --all --db "$work/kitchen.db" --set planner_iterations=300 >/dev/null 2>&1
v1=() v2=()
for i in $(seq "$runs"); do
  v1+=("$(time_of "$motive" export video --all --db "$work/kitchen.db" --out-dir "$work/videos1" --jobs 1 --force)")
  v2+=("$(time_of "$motive" export video --all --db "$work/kitchen.db" --out-dir "$work/videos2" --jobs 2 --force)")
done
v1_s=$(printf '%s\n' "${v1[@]}" | best)
v2_s=$(printf '%s\n' "${v2[@]}" | best)
videos_same=$(same "$work/videos1" "$work/videos2")

printf "machine:   %s cores; load before: %s\n" "$cores" "$load_before"
printf "sample:    %s demos, %s frames, 640x480 with video\n" "$demos" "$frames"
printf "kitchen:   --jobs 1  %6.2f s = %4.0f frames/s (reference)\n" "$k1_s" "$(echo "$frames / $k1_s" | bc -l)"
printf "kitchen:   --jobs 2  %6.2f s = %4.0f frames/s, %.2f x faster; files %s\n" "$k2_s" \
  "$(echo "$frames / $k2_s" | bc -l)" "$(echo "$k1_s / $k2_s" | bc -l)" "$kitchen_same"
printf "kitchen:   --jobs 2, LP_NUM_THREADS=0  %6.2f s, %.2f x faster than --jobs 1; files %s\n" "$k0_s" \
  "$(echo "$k1_s / $k0_s" | bc -l)" "$lp0_same"
printf "kitchen:   96 demos at this rate: --jobs 1 ~%.0f s, --jobs 2 ~%.0f s\n" \
  "$(echo "$k1_s * 96 / $demos" | bc -l)" "$(echo "$k2_s * 96 / $demos" | bc -l)"
printf "video:     export video --all --jobs 1  %6.2f s = %4.0f frames/s (reference)\n" "$v1_s" \
  "$(echo "$frames / $v1_s" | bc -l)"
printf "video:     export video --all --jobs 2  %6.2f s = %4.0f frames/s, %.2f x faster; videos %s\n" "$v2_s" \
  "$(echo "$frames / $v2_s" | bc -l)" "$(echo "$v1_s / $v2_s" | bc -l)" "$videos_same"
if [ "${ALL:-0}" = 1 ]; then
  all_s=$(time_of env "$motive" samples kitchen --out "$work/kitchen96" --jobs 2 --force)
  printf "kitchen:   all 96 demos, --jobs 2  %6.1f s\n" "$all_s"
fi
printf "load after: %s\n" "$(uptime | sed 's/.*load average: //')"
[ "$kitchen_same" = same ] && [ "$videos_same" = same ] && [ "$lp0_same" = same ]
