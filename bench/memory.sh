#!/usr/bin/env bash
# Peak memory (maximum resident set size, /usr/bin/time -v) of `motive
# import` and `motive reason --all` on the sample, each against a reference
# measured in the same run: the bundle's size on disk for import (how many
# times the input it holds at once) and `motive info` (the program's own
# baseline: libraries, LibTorch, the domain) for both.
#   bench/memory.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
peak_kb() {  # command... → maximum resident set size in KiB
  /usr/bin/time -v "$@" 2>&1 >/dev/null | sed -n 's/.*Maximum resident set size (kbytes): //p'
}
rm -f "$work/memory.db"*
import_kb=$(peak_kb "$motive" import "$work/kitchen" --db "$work/memory.db")
info_kb=$(peak_kb "$motive" info --db "$work/memory.db")
reason_kb=$(peak_kb "$motive" reason --all --db "$work/memory.db")
bundle_kb=$(du -sk "$work/kitchen" | cut -f1)
db_kb=$(du -sk "$work/memory.db" | cut -f1)
demos=$(sqlite3 "$work/memory.db" "select count(*) from demos")
printf "bundle %d demos: %.1f MiB on disk; project file %.1f MiB\n" "$demos" "$(echo "$bundle_kb / 1024" | bc -l)" "$(echo "$db_kb / 1024" | bc -l)"
printf "motive info (baseline):   %7.1f MiB peak\n" "$(echo "$info_kb / 1024" | bc -l)"
printf "motive import:            %7.1f MiB peak = %.2f x the bundle on disk, %.2f x the baseline\n" \
  "$(echo "$import_kb / 1024" | bc -l)" "$(echo "$import_kb / $bundle_kb" | bc -l)" "$(echo "$import_kb / $info_kb" | bc -l)"
printf "motive reason --all:      %7.1f MiB peak = %.2f x the project file, %.2f x the baseline\n" \
  "$(echo "$reason_kb / 1024" | bc -l)" "$(echo "$reason_kb / $db_kb" | bc -l)" "$(echo "$reason_kb / $info_kb" | bc -l)"
