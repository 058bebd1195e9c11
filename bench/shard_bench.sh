#!/usr/bin/env bash
# What sharding costs (README, "Larger datasets"; docs/performance.md):
# `motive reason --all` in one process (--jobs 2) against 2 shards of
# `reason --all --shard K/2 --jobs 1` side by side through GNU parallel, each
# on its own copy of the project, and `motive merge` of the shards; for
# samples of 24, 48 and 96 demos (--demos-per-task 1, 2, 4), with the
# default reasoning parameters. Prints wall and CPU time (user + system) of
# each step and whether the merged decisions export equals the one-process
# one.
#   bench/shard_bench.sh [BUILD_DIR] [WORK_DIR] [PER_TASK...]
set -euo pipefail
build="${1:-build}"
work="${2:-$(mktemp -d)}"
shift 2 2>/dev/null || true
per_tasks=("$@")
[ ${#per_tasks[@]} -gt 0 ] || per_tasks=(1 2 4)
motive="$(cd "$build" && pwd)/app/motive"
command -v parallel >/dev/null || { echo "shard_bench: GNU parallel is not installed" >&2; exit 1; }
mkdir -p "$work"
cd "$work"
timed() {  # LABEL COMMAND...: runs it, appends "LABEL wall cpu" to times.txt
  local label="$1"; shift
  /usr/bin/time -f "%e %U %S" -o t.txt "$@" > /dev/null 2> err.txt || { cat err.txt >&2; exit 1; }
  read -r wall user sys < t.txt
  echo "$label $wall $(echo "$user + $sys" | bc)" >> times.txt
}
printf "%-6s %-9s %-22s %-22s %-16s %s\n" demos segments "1 process wall/CPU" "2 shards wall/CPU" "merge wall/CPU" "same export"
for per_task in "${per_tasks[@]}"; do
  sample="sample_$per_task"
  [ -f "$sample/domain.json" ] || "$motive" samples kitchen --out "$sample" --no-video --demos-per-task "$per_task" >/dev/null 2>&1
  rm -f base.db* one.db* s1.db* s2.db* out.db* times.txt
  "$motive" import "$sample" --db base.db > /dev/null 2>&1
  for copy in one s1 s2 out; do cp base.db "$copy.db"; done
  timed one "$motive" reason --all --db one.db --jobs 2
  timed shards parallel --halt now,fail=1 -j2 "$motive" reason --all --shard {}/2 --db s{}.db --jobs 1 ::: 1 2
  timed merge "$motive" merge --db out.db s1.db s2.db
  "$motive" export decisions --db one.db > one.json
  "$motive" export decisions --db out.db > out.json
  same=no; cmp -s one.json out.json && same=yes
  demos=$(sqlite3 base.db "select count(*) from demos")
  segments=$(sqlite3 out.db "select count(*) from segments")
  # /usr/bin/time of parallel counts its children's CPU too.
  fmt() { awk -v l="$1" '$1 == l { printf "%.2f s / %.2f s", $2, $3 }' times.txt; }
  printf "%-6s %-9s %-22s %-22s %-16s %s\n" "$demos" "$segments" "$(fmt one)" "$(fmt shards)" "$(fmt merge)" "$same"
done
