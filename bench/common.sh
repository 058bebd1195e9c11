# Sourced by the bench scripts: `build`, `work` and `motive` from the
# script's arguments [BUILD_DIR] [WORK_DIR], and the 96-demo kitchen sample
# (no video) generated in WORK_DIR/kitchen unless it is there already.
build="${1:-build}"
work="${2:-$(mktemp -d)}"
motive="$build/app/motive"
mkdir -p "$work"
if [ ! -f "$work/kitchen/domain.json" ]; then
  "$motive" samples kitchen --out "$work/kitchen" --no-video >/dev/null 2>&1
fi
