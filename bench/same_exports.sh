#!/usr/bin/env bash
# Behaviour lock for refactors (docs/architecture.md): two motive binaries,
# the same sample and seed, byte-identical exports.
#   bench/same_exports.sh OLD_MOTIVE NEW_MOTIVE [WORK_DIR] [SAMPLE_ARGS...]
# Generates the 96-demo kitchen sample (no video) with OLD, imports it into
# one project per binary, reasons every demo with seed 1 (ours, then the
# baselines task-predicates, dgm and ours-no-motion), and compares ours'
# decisions export (JSON, CSV), goals export (JSON, CSV) and the first
# demo's goal as PDDL, and each baseline's decisions (JSON) and goals (CSV).
# Prints one line per export and exits 1 if any differs.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: bench/same_exports.sh OLD_MOTIVE NEW_MOTIVE [WORK_DIR] [SAMPLE_ARGS...]" >&2
  exit 2
fi
old="$(realpath "$1")"; new="$(realpath "$2")"
work="$(realpath "${3:-$(mktemp -d)}")"
shift $(( $# > 3 ? 3 : $# ))
mkdir -p "$work"
if [ ! -f "$work/kitchen/domain.json" ]; then
  "$old" samples kitchen --out "$work/kitchen" --no-video "$@" >/dev/null
fi
export_all() {  # BINARY NAME: project and exports in WORK_DIR/NAME (the same
  # relative paths for both, so that exports naming the project file agree)
  local motive="$1" name="$2"
  mkdir -p "$work/$name"
  (
    cd "$work/$name"
    if [ ! -f done ]; then
      rm -f project.db*
      "$motive" import ../kitchen --db project.db >/dev/null
      "$motive" reason --all --seed 1 --db project.db >/dev/null 2>&1
      # The baselines go through the same run loop (runs 2, 3, 4).
      for method in task-predicates dgm ours-no-motion; do
        "$motive" reason --all --seed 1 --method "$method" --db project.db >/dev/null 2>&1
      done
      touch done
    fi
    "$motive" export decisions --db project.db --run 1 --format json -o decisions.json --force >/dev/null
    "$motive" export decisions --db project.db --run 1 --format csv -o decisions.csv --force >/dev/null
    "$motive" export goals --db project.db --run 1 --format json -o goals.json --force >/dev/null
    "$motive" export goals --db project.db --run 1 --format csv -o goals.csv --force >/dev/null
    "$motive" export pddl 000001 --env ../kitchen/domain.json --db project.db --run 1 -o pddl --force >/dev/null
    cat pddl/domain.pddl pddl/problem.pddl > goal.pddl
    for run in 2 3 4; do
      "$motive" export decisions --db project.db --run "$run" --format json -o "baseline$run.decisions.json" --force >/dev/null
      "$motive" export goals --db project.db --run "$run" --format csv -o "baseline$run.goals.csv" --force >/dev/null
    done
  )
}
# OLD's results are cached in WORK_DIR (old/done): pass the same WORK_DIR
# to check one reference against several new builds.
export_all "$old" old
rm -f "$work/new/done"
export_all "$new" new
status=0
for f in decisions.json decisions.csv goals.json goals.csv goal.pddl \
         baseline{2,3,4}.decisions.json baseline{2,3,4}.goals.csv; do
  if cmp -s "$work/old/$f" "$work/new/$f"; then
    printf "%-16s byte-identical (%s bytes)\n" "$f" "$(stat -c %s "$work/new/$f")"
  else
    printf "%-16s DIFFERENT (%s)\n" "$f" "$(diff "$work/old/$f" "$work/new/$f" | grep -c '^[<>]') lines differ"
    status=1
  fi
done
exit $status
