#!/bin/bash
# Reasons about a project's demos as a Slurm job array, one shard per task,
# then merges the shards into the project (README, "Larger datasets").
#
#   sbatch --array=1-16 scripts/slurm/reason_array.sbatch /shared/kitchen.db
#
# Each array task K of N copies the project (on the node's local disk, which
# SQLite prefers to a network file system), runs
#   motive reason --all --shard K/N
# on the copy, which reasons only the demos whose position in name order,
# counted from 0, is K-1 modulo N, and puts the copy back next to the project
# as kitchen.shard-K-of-N.db. Every task must reason with the same method,
# parameters and seed (REASON_ARGS), so that their runs merge into one. The
# last step, a job that starts once every task has succeeded, is
#   motive merge --db kitchen.db kitchen.shard-*-of-N.db
# (see the end of this file: this script submits it from task 1). The merge
# is one transaction: it writes everything or, refusing (another dataset,
# other segments, conflicting results: the message names the shard and the
# demo), nothing.
#
# Costs measured on 2 shared cores (docs/performance.md, "Sharding"): 0.24 s
# of CPU a demo of the kitchen sample to reason with the defaults, the same
# per demo in a shard as in one process; the merge 0.1 s plus under 1 ms a
# demo (0.34 s for 384 demos); the copy
# is the project file (0.27 MB a demo of the sample) at disk speed.
#
#SBATCH --job-name=motive-reason
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=motive-reason-%A_%a.out
set -euo pipefail

project="${1:?usage: sbatch --array=1-N reason_array.sbatch PROJECT.db}"
motive="${MOTIVE:-motive}"
# The reasoning configuration every shard uses (the same in each: method, --set parameters, --seed).
read -r -a reason_args <<< "${REASON_ARGS:---seed 1}"

k="${SLURM_ARRAY_TASK_ID:?run through sbatch --array}"
n="${SLURM_ARRAY_TASK_COUNT:?run through sbatch --array}"
# An array that does not start at 1 (--array=0-15) counts from its minimum.
k=$((k - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
shard="${project%.db}.shard-$k-of-$n.db"

# Task 1 submits the merge, to run after every task of this array succeeded.
if [ "$k" -eq 1 ]; then
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=motive-merge --cpus-per-task=1 \
    --output="motive-merge-${SLURM_ARRAY_JOB_ID}.out" \
    --wrap="'$motive' merge --db '$project' $(for i in $(seq 1 "$n"); do printf "'%s' " "${project%.db}.shard-$i-of-$n.db"; done)"
fi

local_dir="${TMPDIR:-/tmp}/motive-$SLURM_ARRAY_JOB_ID-$k"
mkdir -p "$local_dir"
trap 'rm -rf "$local_dir"' EXIT
# sqlite3's .backup copies a consistent snapshot even while others read the project.
sqlite3 "$project" ".backup '$local_dir/shard.db'"
"$motive" reason --all --shard "$k/$n" --db "$local_dir/shard.db" --jobs "${SLURM_CPUS_PER_TASK:-1}" "${reason_args[@]}"
cp "$local_dir/shard.db" "$shard.part"
mv "$shard.part" "$shard"
