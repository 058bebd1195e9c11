#!/usr/bin/env bash
# What online recognition (Eq. 2 on every prefix of each decided segment)
# adds to `motive reason --all` on the generated 96-demo sample: the same
# command with recognition_stride=0 (no recognition) is the reference,
# measured in the same script, alternating, the median of 3 runs each.
# Then the prefix queries behind the curves and the median recognized
# fraction, from the decisions export.
#   bench/recognition_bench.sh [BUILD_DIR] [WORK_DIR] [IMPORT_OPTION...]
# IMPORT_OPTIONs go to `motive import` (e.g. --poses csv, for a WORK_DIR
# whose kitchen/ was generated with tracker noise).
set -euo pipefail
source "$(dirname "$0")/common.sh"
shift $(( $# < 2 ? $# : 2 ))
rm -f "$work/recognition_base.db"*
"$motive" import "$work/kitchen" --db "$work/recognition_base.db" "$@" >/dev/null 2>&1
run() {  # stride → seconds
  rm -f "$work/recognition.db"*
  cp "$work/recognition_base.db" "$work/recognition.db"
  local start end
  start=$(date +%s.%N)
  "$motive" reason --all --db "$work/recognition.db" --set "recognition_stride=$1" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$end - $start" | bc -l
}
median() { printf "%s\n" "$@" | sort -g | sed -n 2p; }
off=() on=()
for _ in 1 2 3; do
  off+=("$(run 0)")
  on+=("$(run 1)")
done
off_s=$(median "${off[@]}")
on_s=$(median "${on[@]}")
printf "reason --all without recognition (recognition_stride=0): %.2f s (median of 3)\n" "$off_s"
printf "reason --all with recognition (every prefix, the default): %.2f s (median of 3)\n" "$on_s"
printf "ratio: %.2f (recognition adds %.0f %%; the target is at most 50 %%)\n" \
  "$(echo "$on_s / $off_s" | bc -l)" "$(echo "100 * ($on_s / $off_s - 1)" | bc -l)"
"$motive" export decisions --db "$work/recognition.db" -o "$work/recognition.json" --force >/dev/null 2>&1
python3 - "$work/recognition.json" <<'PY'
import json, statistics, sys
doc = json.load(open(sys.argv[1]))
recognized = [s["recognition"] for d in doc["demos"] for s in d["segments"] if s.get("recognition")]
decided = sum(len(d["segments"]) for d in doc["demos"])
q = lambda key: sum(r["queries"][key] for r in recognized)
fractions = [r["recognized_fraction"] for r in recognized if r["recognized_fraction"] is not None]
sources = sorted({r["cost_source"] for r in recognized})
print(f"{len(recognized)} of {decided} segment decisions have a curve ({', '.join(sources)}); "
      f"{sum(len(r['frames']) for r in recognized)} prefixes, {q('answered')} prefix queries answered, "
      f"{q('in_goal')} in the goal, {q('failed')} failed, {q('exact_searches')} visibility-graph searches")
if fractions:
    print(f"recognized_fraction: median {statistics.median(fractions):.2f}, "
          f"min {min(fractions):.2f}, max {max(fractions):.2f}")
PY
