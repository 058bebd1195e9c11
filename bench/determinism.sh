#!/usr/bin/env bash
# Determinism of `motive reason` (docs/reliability.md):
#  1. the same seed in two separate processes and project files gives a
#     byte-identical decisions export;
#  2. across seeds 1..5 (RRT* is seeded per query from the run's seed), the
#     share of segments whose decision is the same under every seed, and the
#     mean agreement of each seed with seed 1. Target: at least 99 %.
#   bench/determinism.sh [BUILD_DIR] [WORK_DIR] [SAMPLE_ARGS...]
# Default sample: the full 96-demo kitchen without video.
set -euo pipefail
build="${1:-build}"
work="${2:-$(mktemp -d)}"
shift $(( $# > 2 ? 2 : $# ))
motive="$build/app/motive"
mkdir -p "$work"
if [ ! -f "$work/kitchen/domain.json" ]; then
  "$motive" samples kitchen --out "$work/kitchen" --no-video "$@" >/dev/null 2>&1
fi
for copy in a b; do
  rm -f "$work/det_$copy.db"*
  "$motive" import "$work/kitchen" --db "$work/det_$copy.db" >/dev/null 2>&1
done

start=$(date +%s.%N)
"$motive" reason --all --seed 1 --db "$work/det_a.db" >/dev/null 2>&1
end=$(date +%s.%N)
"$motive" reason --all --seed 1 --db "$work/det_b.db" --jobs 1 >/dev/null 2>&1
"$motive" export decisions --db "$work/det_a.db" --format json -o "$work/seed1_a.json" --force >/dev/null
"$motive" export decisions --db "$work/det_b.db" --format json -o "$work/seed1_b.json" --force >/dev/null
if cmp -s "$work/seed1_a.json" "$work/seed1_b.json"; then same="byte-identical"; else same="DIFFERENT"; fi
printf "same seed, two processes (all cores / --jobs 1): decisions export %s (%s bytes); one run %.1f s\n" \
  "$same" "$(stat -c %s "$work/seed1_a.json")" "$(echo "$end - $start" | bc -l)"

for seed in 2 3 4 5; do
  "$motive" reason --all --seed "$seed" --db "$work/det_a.db" >/dev/null 2>&1
done
sqlite3 "$work/det_a.db" <<'SQL'
.mode list
.separator " "
CREATE TEMP TABLE per_segment AS
  SELECT segment_id, COUNT(DISTINCT decision) AS kinds, COUNT(*) AS runs FROM decisions GROUP BY segment_id;
CREATE TEMP TABLE versus_first AS
  SELECT d.run_id, AVG(d.decision = f.decision) AS agree
  FROM decisions d JOIN decisions f ON f.segment_id = d.segment_id AND f.run_id = (SELECT MIN(id) FROM runs)
  WHERE d.run_id != f.run_id GROUP BY d.run_id;
SELECT 'segments:', COUNT(*), 'decided by', MIN(runs), 'seeds each;',
       'same decision under every seed:', SUM(kinds = 1), printf('= %.2f %%', 100.0 * SUM(kinds = 1) / COUNT(*))
FROM per_segment;
SELECT 'mean agreement of seeds 2..5 with seed 1:', printf('%.2f %%', 100.0 * AVG(agree)),
       printf('(lowest %.2f %%)', 100.0 * MIN(agree)) FROM versus_first;
SELECT 'margin spread across seeds (max - min, segments with a finite margin):', COUNT(*), 'segments, mean',
       printf('%.4f', AVG(spread)), 'max', printf('%.4f', MAX(spread)), '(log-likelihood units)'
FROM (SELECT segment_id, MAX(margin) - MIN(margin) AS spread FROM decisions
      WHERE margin IS NOT NULL AND abs(margin) < 1e300 GROUP BY segment_id HAVING COUNT(*) > 1);
SELECT 'segments that change with the seed:', GROUP_CONCAT(demo || ':' || segment_index || ' ' || object, ', ')
FROM segment_view WHERE segment_id IN (SELECT segment_id FROM per_segment WHERE kinds > 1);
SQL
[ "$same" = "byte-identical" ]
