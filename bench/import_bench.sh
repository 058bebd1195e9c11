#!/usr/bin/env bash
# Import rate of `motive import` against a plain sqlite3 bulk insert of the
# same rows, measured in the same run on the same machine.
#   bench/import_bench.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
source "$(dirname "$0")/common.sh"
rm -f "$work/import.db"*
start=$(date +%s.%N)
"$motive" import "$work/kitchen" --db "$work/import.db" >/dev/null 2>&1
end=$(date +%s.%N)
poses=$(sqlite3 "$work/import.db" "select count(*) from poses")
import_s=$(echo "$end - $start" | bc -l)

# The reference: the same rows, already in binary-free CSV, bulk-inserted by
# the sqlite3 shell into a table of the same shape in one transaction.
sqlite3 -csv "$work/import.db" "select demo_id,obj_id,frame,x,y,z,qw,qx,qy,qz,score,status from poses" > "$work/rows.csv"
rm -f "$work/reference.db"*
cat > "$work/reference.sql" <<SQL
PRAGMA journal_mode = WAL;
PRAGMA synchronous = NORMAL;
CREATE TABLE poses (demo_id INTEGER, obj_id INTEGER, frame INTEGER, x REAL, y REAL, z REAL,
  qw REAL, qx REAL, qy REAL, qz REAL, score REAL, status INTEGER,
  PRIMARY KEY (demo_id, obj_id, frame)) WITHOUT ROWID;
BEGIN;
.mode csv
.import $work/rows.csv poses
COMMIT;
SQL
start=$(date +%s.%N)
sqlite3 "$work/reference.db" < "$work/reference.sql" >/dev/null
end=$(date +%s.%N)
reference_s=$(echo "$end - $start" | bc -l)
ref_poses=$(sqlite3 "$work/reference.db" "select count(*) from poses")

import_rate=$(echo "$poses / $import_s" | bc -l)
reference_rate=$(echo "$ref_poses / $reference_s" | bc -l)
printf "import:    %d poses in %.2f s = %.0f poses/s (parsing JSON, checking, converting frames, interpolating, writing)\n" "$poses" "$import_s" "$import_rate"
printf "reference: %d rows  in %.2f s = %.0f rows/s (sqlite3 .import of the same rows from CSV)\n" "$ref_poses" "$reference_s" "$reference_rate"
printf "ratio:     motive import runs at %.2f x the plain bulk-insert rate\n" "$(echo "$import_rate / $reference_rate" | bc -l)"
