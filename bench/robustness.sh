#!/usr/bin/env bash
# Goal recognition under tracker failures (docs/accuracy.md).
#
#   bench/robustness.sh [BUILD_DIR] [WORK_DIR] [--quick] [OPTIONS]
#
# For each grid point (noise 0/2/5/10/15 mm x dropouts 0/5/10 % x outliers
# 0/1/2 % x symmetric spin off/on: 90 points) it generates the 96-demo kitchen
# (`motive samples kitchen --no-video`, fixed seed), imports its poses.csv
# (`import --poses csv`) and runs ours (defaults), task-predicates and
# final-state (`reason --all --jobs 2`), and scores each method's recognized
# goals against the true ones in demo.json: success (goal exactly right) and
# F1_blk (FORMATS.md), averaged over the 96 demos.
#
# The limit: the same bundle imported with `--poses gt` (the exact poses of
# scene_gt.json, so segmentation finds the true segments), decided by ours
# with the exact planar costs (`--set planner_exact=1`), and by
# task-predicates and final-state. Every grid point shares the ground truth
# of one seed (the noise options change only poses.csv), so the limit is
# computed once and reused; each bundle's scene_gt.json and demo.json files
# are hashed to check it, and a bundle with another ground truth would get
# its own limit.
#
# Output: the table (one row per grid point), ours - limit, a CSV
# (WORK_DIR/robustness.csv unless --csv), and the plot (success against
# noise at 5 % dropouts and 1 % outliers, spin off and on) in
# docs/images/robustness.png (gnuplot; `apt-get install -y gnuplot-nox`).
#
# Options:
#   --quick           16 points instead of 90: the plot's two lines (noise
#                     0/2/5/10/15 mm at 5 % dropouts, 1 % outliers, spin off
#                     and on; they hold the issue's target 10/5/1/on), clean
#                     tracks (0/0/0/off), each failure alone at its grid maximum
#                     (15 mm; 10 % dropouts; 2 % outliers; spin), and all of
#                     them at their maximum (15/10/2/on)
#   --noise LIST --dropouts LIST --outliers LIST --spin LIST
#                     the grid's axes (mm, %, %, off/on; comma-separated),
#                     default 0,2,5,10,15 / 0,5,10 / 0,1,2 / off,on; with
#                     --quick, the points of this grid come after the quick
#                     ones (--quick --noise 0,10: the quick points, then every
#                     point at 0 and at 10 mm)
#   --seed S          the generator's seed (default 1)
#   --samples-args "..."  more `samples kitchen` options for every point
#                     (e.g. "--carried-dropout-factor 4 --noise-correlation 0.5")
#   --jobs N          reason --jobs (default 2)
#   --csv FILE        the CSV (default WORK_DIR/robustness.csv)
#   --markdown FILE   the table as markdown too
#   --plot FILE|none  the PNG (default docs/images/robustness.png)
#   --plot-at D,O     the plot's dropouts and outliers, % (default 5,1)
#   --binary FILE     the motive to measure (default BUILD_DIR/app/motive);
#                     WORK_DIR/motive, the copy an earlier run made, resumes
#                     that run with the same program
#   --keep            keep each point's bundle and project files
#   --no-overlap      do not generate and import the next point while the
#                     current one is reasoned
#
# The binary is copied into WORK_DIR at the start, so that a rebuild during
# the run cannot mix two programs in one table; results are cached in
# WORK_DIR per binary (sha256), seed and generator options, so a run that
# was stopped goes on where it was, and --quick's points are reused by a
# full run in the same WORK_DIR.
set -euo pipefail
caller=$(pwd)
cd "$(dirname "$0")/.."
repo=$(pwd)

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
die() { echo "robustness.sh: $*" >&2; exit 1; }

positional=()
quick=0 axes_given=0 seed=1 jobs=2 keep=0 overlap=1 samples_args="" csv="" markdown="" plot_at="5,1"
plot="$repo/docs/images/robustness.png" binary=""
axis_noise="0,2,5,10,15" axis_dropouts="0,5,10" axis_outliers="0,1,2" axis_spin="off,on"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --seed) seed="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --keep) keep=1 ;;
    --binary) binary="$2"; shift ;;
    --no-overlap) overlap=0 ;;
    --samples-args) samples_args="$2"; shift ;;
    --csv) csv="$2"; shift ;;
    --markdown) markdown="$2"; shift ;;
    --plot) plot="$2"; shift ;;
    --plot-at) plot_at="$2"; shift ;;
    --noise) axis_noise="$2"; axes_given=1; shift ;;
    --dropouts) axis_dropouts="$2"; axes_given=1; shift ;;
    --outliers) axis_outliers="$2"; axes_given=1; shift ;;
    --spin) axis_spin="$2"; axes_given=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --*) echo "robustness.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) positional+=("$1") ;;
  esac
  shift
done
[ ${#positional[@]} -le 2 ] || { usage >&2; exit 2; }
abspath() { case "$1" in /*) echo "$1" ;; *) echo "$caller/$1" ;; esac; }
build=$(abspath "${positional[0]:-$repo/build}")
if [ ${#positional[@]} -ge 2 ]; then work=$(abspath "${positional[1]}"); else work=$(mktemp -d /tmp/robustness.XXXXXX); fi
mkdir -p "$work"
[ -z "$csv" ] && csv="$work/robustness.csv"
csv=$(abspath "$csv")
[ -n "$markdown" ] && markdown=$(abspath "$markdown")
[ "$plot" != none ] && plot=$(abspath "$plot")
report="$repo/bench/robustness_report.py"

# --- the points: "noise_mm dropout_pct outliers_pct spin" ----------------
points=()
if [ "$quick" = 1 ]; then
  for spin in off on; do for n in 0 2 5 10 15; do points+=("$n 5 1 $spin"); done; done
  points+=("0 0 0 off" "15 0 0 off" "0 10 0 off" "0 0 2 off" "0 0 0 on" "15 10 2 on")
fi
if [ "$quick" = 0 ] || [ "$axes_given" = 1 ]; then
  IFS=, read -r -a ns <<< "$axis_noise"; IFS=, read -r -a ds <<< "$axis_dropouts"
  IFS=, read -r -a os <<< "$axis_outliers"; IFS=, read -r -a ss <<< "$axis_spin"
  for n in "${ns[@]}"; do for d in "${ds[@]}"; do for o in "${os[@]}"; do for s in "${ss[@]}"; do
    p="$n $d $o $s"
    case " ${points[*]/%/|} " in *" $p|"*) ;; *) points+=("$p") ;; esac
  done; done; done; done
fi
for p in "${points[@]}"; do
  read -r n d o s <<< "$p"
  [[ "$s" == on || "$s" == off ]] || die "spin must be on or off, not '$s'"
  for v in "$n" "$d" "$o"; do [[ "$v" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "not a number: '$v'"; done
done
key_of() { read -r n d o s <<< "$1"; echo "n${n}_d${d}_o${o}_${s}"; }
frac() { awk -v x="$1" 'BEGIN { printf "%g", x / 100 }'; }

# --- the binary: a private copy --------------------------------------------
# Only a binary that is absent or not yet there in full (not executable, or
# changing while copied, as while someone else's build links it) is waited
# for; a complete binary that fails is an error.
src="$build/app/motive"
[ -n "$binary" ] && src=$(abspath "$binary")
motive="$work/motive"
rm -f "$motive.new"
if [ -x "$motive" ] && [ "$(realpath -m "$src")" = "$(realpath -m "$motive")" ]; then
  cp -p "$motive" "$motive.new"  # --binary WORK_DIR/motive: the earlier run's copy as it is
fi
for try in $(seq 1 60); do
  [ -f "$motive.new" ] && break
  if [ -f "$src" ] && [ -x "$src" ]; then
    before=$(stat -c '%Y %s' "$src")
    if [ $(( $(date +%s) - ${before%% *} )) -ge 3 ] && cp "$src" "$motive.new" 2>/dev/null &&
       [ "$(stat -c '%Y %s' "$src" 2>/dev/null)" = "$before" ] && [ -x "$motive.new" ]; then
      break
    fi
    rm -f "$motive.new"
  fi
  [ "$try" = 60 ] && die "$src is absent (waited 5 min for a rebuild to finish)"
  echo "waiting for $src (absent or being rebuilt) ..." >&2
  sleep 5
done
mv "$motive.new" "$motive"
version=$("$motive" --version) || die "$motive --version failed"
binhash=$(sha256sum "$motive" | cut -c1-12)
gitrev=$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git -C "$repo" status --porcelain --untracked-files=no 2>/dev/null | wc -l)
genkey=$(printf 'seed=%s args=%s' "$seed" "$samples_args" | sha256sum | cut -c1-8)
cache="$work/cache/$binhash/$genkey"
mkdir -p "$cache" "$work/logs"
read -r -a extra <<< "$samples_args"

# Where the binary came from (kept beside the copy, so that a run resumed
# with --binary WORK_DIR/motive still says where the program was built).
if [ -f "$src.origin" ] && [ "$(sha256sum "$src" | cut -c1-12)" = "$binhash" ]; then
  origin=$(cat "$src.origin")
else
  origin="copied from $src at $(date '+%F %T'); repo HEAD then $gitrev, $dirty modified tracked files"
fi
[ "$src" = "$motive" ] || echo "$origin" > "$motive.origin"
echo "motive $version (binary sha256 $binhash, $origin)"
echo "grid: ${#points[@]} points$([ "$quick" = 1 ] && echo " (--quick)"), seed $seed${samples_args:+, samples options: $samples_args}; reason --jobs $jobs; $(nproc) cores"
echo "work folder: $work (results cached in $cache)"

# --- steps ------------------------------------------------------------------
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

prep() {  # KEY "n d o s": generate the bundle and import its poses.csv
  local key="$1" n d o s dir
  read -r n d o s <<< "$2"
  dir="$work/points/$key"
  rm -rf "$dir"; mkdir -p "$dir"
  local t0 t1 t2 spin_flag=()
  [ "$s" = on ] && spin_flag=(--symmetric-spin)
  t0=$(now)
  "$motive" samples kitchen --out "$dir/bundle" --no-video --force --seed "$seed" --noise-mm "$n" \
    --dropout "$(frac "$d")" --outliers "$(frac "$o")" "${spin_flag[@]}" "${extra[@]}" \
    > "$work/logs/$key.samples.log" 2>&1 || return 1
  t1=$(now)
  "$motive" import "$dir/bundle" --db "$dir/csv.db" --poses csv > "$work/logs/$key.import.log" 2>&1 || return 1
  t2=$(now)
  python3 "$report" gt-hash "$dir/bundle" > "$dir/gt_hash" || return 1
  echo "$(elapsed "$t0" "$t1") $(elapsed "$t1" "$t2")" > "$dir/prep_seconds"
}

reason_export() {  # DB METHOD OUT.json LOG [--set ...]: one run, its decisions
  local db="$1" method="$2" out="$3" log="$4" run
  shift 4
  "$motive" reason --all --db "$db" --method "$method" --jobs "$jobs" --json "$@" > "$out.reason" 2>> "$log" || return 1
  run=$(sed -n 's/.*"run": *\([0-9][0-9]*\).*/\1/p' "$out.reason")
  [ -n "$run" ] || { echo "no run id from reason --method $method (see $log)" >&2; return 1; }
  "$motive" export decisions --db "$db" --run "$run" --format json -o "$out" --force >> "$log" 2>&1 || return 1
}

limit() {  # GT_HASH BUNDLE: the limit for this ground truth
  local h="$1" bundle="$2" dir="$work/limit-$1" log="$work/logs/limit.log" t0
  t0=$(now)
  rm -rf "$dir"; mkdir -p "$dir"
  "$motive" import "$bundle" --db "$dir/gt.db" --poses gt > "$log" 2>&1 || return 1
  reason_export "$dir/gt.db" ours "$dir/ours.json" "$log" --set planner_exact=1 || return 1
  reason_export "$dir/gt.db" task-predicates "$dir/task-predicates.json" "$log" || return 1
  reason_export "$dir/gt.db" final-state "$dir/final-state.json" "$log" || return 1
  python3 "$report" point --out "$cache/limit-$h.json" --bundle "$bundle" --meta gt_hash="$h" \
    --meta seconds="$(elapsed "$t0" "$(now)")" \
    --method ours="$dir/ours.json" --method task-predicates="$dir/task-predicates.json" \
    --method final-state="$dir/final-state.json" > /dev/null || return 1
  [ "$keep" = 1 ] || rm -rf "$dir"
  echo "limit for ground truth ${h:0:16}...: $(python3 "$report" brief "$cache/limit-$h.json") (success/F1_blk; $(elapsed "$t0" "$(now)") s)"
}

decide() {  # KEY "n d o s": the three methods on a prepared point
  local key="$1" n d o s dir h t0 t1 t2 t3 log
  read -r n d o s <<< "$2"
  dir="$work/points/$key"; log="$work/logs/$key.reason.log"; : > "$log"
  h=$(cat "$dir/gt_hash")
  if [ ! -f "$cache/limit-$h.json" ]; then limit "$h" "$dir/bundle" || die "the limit failed (see $work/logs/limit.log)"; fi
  t0=$(now)
  reason_export "$dir/csv.db" ours "$dir/ours.json" "$log" || die "$key: reason --method ours failed (see $log)"
  t1=$(now)
  reason_export "$dir/csv.db" task-predicates "$dir/task-predicates.json" "$log" || die "$key: reason --method task-predicates failed (see $log)"
  t2=$(now)
  reason_export "$dir/csv.db" final-state "$dir/final-state.json" "$log" || die "$key: reason --method final-state failed (see $log)"
  t3=$(now)
  read -r ts ti < "$dir/prep_seconds"
  python3 "$report" point --out "$cache/$key.json" --bundle "$dir/bundle" \
    --meta noise_mm="$n" --meta dropout_pct="$d" --meta outliers_pct="$o" --meta spin="$s" --meta gt_hash="$h" \
    --meta seconds="$(awk -v a="$ts" -v b="$ti" -v c="$(elapsed "$t0" "$t3")" 'BEGIN { printf "%.1f", a + b + c }')" \
    --meta seconds_samples="$ts" --meta seconds_import="$ti" --meta seconds_ours="$(elapsed "$t0" "$t1")" \
    --meta seconds_task_predicates="$(elapsed "$t1" "$t2")" --meta seconds_final_state="$(elapsed "$t2" "$t3")" \
    --method ours="$dir/ours.json" --method task-predicates="$dir/task-predicates.json" \
    --method final-state="$dir/final-state.json" > /dev/null || die "$key: scoring failed"
  [ "$keep" = 1 ] || rm -rf "$dir"
}

prep_pid=""
cleanup() {  # the background preparation we started, and its children
  if [ -n "$prep_pid" ]; then pkill -P "$prep_pid" 2>/dev/null; kill "$prep_pid" 2>/dev/null; fi
  true
}
trap cleanup EXIT
start_prep() {  # index: prepare points[index] in the background
  local i="$1" key
  prep_pid=""
  [ "$i" -lt ${#points[@]} ] || return 0
  key=$(key_of "${points[$i]}")
  [ -f "$cache/$key.json" ] && return 0
  ( prep "$key" "${points[$i]}"; echo $? > "$work/points/$key.rc" ) > /dev/null 2>&1 &
  prep_pid=$!
  prep_key="$key"
}
wait_prep() {  # key: the point is prepared (in the background or now)
  local key="$1" i="$2"
  if [ -n "$prep_pid" ] && [ "$prep_key" = "$key" ]; then
    wait "$prep_pid" || true
    prep_pid=""
    [ "$(cat "$work/points/$key.rc" 2>/dev/null)" = 0 ] || { tail -5 "$work"/logs/"$key".*.log >&2; die "preparing $key failed (logs in $work/logs)"; }
  else
    prep "$key" "${points[$i]}" || { tail -5 "$work"/logs/"$key".*.log >&2; die "preparing $key failed (logs in $work/logs)"; }
  fi
}

# --- the grid -----------------------------------------------------------------
run_start=$(now)
done_count=0 done_seconds=0 first_timed=0
for i in "${!points[@]}"; do
  p="${points[$i]}"; key=$(key_of "$p")
  if [ -f "$cache/$key.json" ]; then
    printf "[%2d/%d] %-18s cached: %s\n" $((i + 1)) ${#points[@]} "$key" \
      "$(python3 "$report" brief "$cache/$key.json")"
    continue
  fi
  t0=$(now)
  wait_prep "$key" "$i"
  if [ "$first_timed" = 1 ] && [ "$overlap" = 1 ]; then start_prep $((i + 1)); fi
  if [ "$first_timed" = 0 ]; then
    # The first point is timed alone (no overlap); the limit is computed (and
    # timed) apart from it.
    h=$(cat "$work/points/$key/gt_hash")
    if [ ! -f "$cache/limit-$h.json" ]; then limit "$h" "$work/points/$key/bundle" || die "the limit failed (see $work/logs/limit.log)"; fi
  fi
  decide "$key" "$p"
  t1=$(now)
  sec=$(elapsed "$t0" "$t1")
  remaining=0
  for j in $(seq $((i + 1)) $((${#points[@]} - 1))); do
    [ -f "$cache/$(key_of "${points[$j]}").json" ] || remaining=$((remaining + 1))
  done
  if [ "$first_timed" = 0 ]; then
    first_timed=1
    read -r sec ts ti < <(python3 -c "import json,sys; p=json.load(open(sys.argv[1])); print(p['seconds'], p['seconds_samples'], p['seconds_import'])" "$cache/$key.json")
    echo "one grid point alone: $sec s (samples $ts s, import $ti s, then ours, task-predicates, final-state);" \
      "estimated total for the $remaining other point(s): $(awk -v s="$sec" -v r="$remaining" 'BEGIN { printf "%.0f min", s * r / 60 }')" \
      "$([ "$overlap" = 1 ] && echo "or less, the next point's samples+import overlapping each point's reasoning")"
    [ "$overlap" = 1 ] && start_prep $((i + 1))
  fi
  done_count=$((done_count + 1))
  done_seconds=$(awk -v a="$done_seconds" -v b="$sec" 'BEGIN { print a + b }')
  printf "[%2d/%d] %-18s %5.1f s  %s  (eta %s min)\n" $((i + 1)) ${#points[@]} "$key" "$sec" "$(python3 "$report" brief "$cache/$key.json")" \
    "$(awk -v s="$done_seconds" -v c="$done_count" -v r="$remaining" 'BEGIN { printf "%.0f", s / c * r / 60 }')"
done
total=$(elapsed "$run_start" "$(now)")

# --- the report -------------------------------------------------------------------
files=()
for p in "${points[@]}"; do files+=("$cache/$(key_of "$p").json"); done
echo
ndemos=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['methods']['ours']['demos'])" "${files[0]}")
echo "success and F1_blk over the $ndemos demos of each grid point's bundle (seed $seed); limit: the same bundle's exact poses, ours with exact planar costs"
plotdata="$work/robustness_plot.dat"
python3 "$report" report --limit-dir "$cache" --csv "$csv" ${markdown:+--markdown "$markdown"} \
  --plot-data "$plotdata" --plot-at "$plot_at" "${files[@]}" || [ $? = 3 ]
echo "csv: $csv${markdown:+; markdown: $markdown}"
if [ "$plot" != none ]; then
  if ! command -v gnuplot > /dev/null; then
    echo "plot: gnuplot is not installed (Debian: apt-get install -y gnuplot-nox); the table and CSV are complete without it"
  elif [ -s "$plotdata" ] && grep -q '^[0-9]' "$plotdata"; then
    IFS=, read -r pd po <<< "$plot_at"
    # (a panel without points, e.g. spin off when the grid has only spin on, is left empty)
    gnuplot -e "data='$plotdata'; out='$plot'; at='$pd % dropouts, $po % outliers; $ndemos demos'" "$repo/bench/robustness.gp" 2>&1 |
      { grep -v 'Skipping data file with no valid points' || true; } >&2
    echo "plot: $plot"
  fi
fi
echo "wall time: $total s for ${#points[@]} points ($done_count computed, $(( ${#points[@]} - done_count )) cached)"
