#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds motive, and
# runs the main job end to end on the generated mockup-kitchen sample:
# generate, import, reason, then show a goal, an explanation and the export.
# It builds the executable alone (scripts/test.sh builds and runs the tests).
#   MOTIVE_VIDEO=1 bash scripts/demo.sh   also renders the demos' videos (slower)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
MOTIVE_TARGETS=motive bash scripts/build.sh
motive=./build/app/motive
out="${MOTIVE_SAMPLE_DIR:-kitchen}"
db="${MOTIVE_DB:-kitchen.db}"
video_flag="--no-video"
[ "${MOTIVE_VIDEO:-0}" = "1" ] && video_flag=""
if [ ! -f "$out/domain.json" ]; then
  $motive samples kitchen --out "$out" $video_flag
fi
$motive import "$out" --db "$db"
$motive reason --all --db "$db"
$motive info --db "$db"
echo
$motive goal 000001 --db "$db"
echo
# Explain the first segment judged to be only "out of the way".
first=$(sqlite3 "$db" "select demo || ' ' || segment_index from segment_view where decision = 'motion' order by demo, segment_index limit 1")
if [ -n "$first" ]; then
  # shellcheck disable=SC2086
  $motive explain $first --db "$db"
  echo
fi
$motive export decisions --db "$db" --format json -o decisions.json --force
$motive export goals --db "$db" --format csv -o goals.csv --force
echo "outputs:"
echo "  project file:  $(realpath "$db")  (motive info --db $db; motive shell --db $db)"
echo "  sample bundle: $(realpath "$out")"
echo "  decisions:     $(realpath decisions.json)"
echo "  goals:         $(realpath goals.csv)"
