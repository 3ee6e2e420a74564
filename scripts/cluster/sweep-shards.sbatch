#!/bin/bash
# One shard of a sweep per task of a Slurm job array, no MPI: task K of N runs the runs k of the sweep's
# order with k mod N = K - 1, into OUT_DIR/shard-K of its own. submit-shards.sh submits the array and the
# merge job that waits for it; to submit by hand:
#
#   sbatch --array=1-N scripts/cluster/sweep-shards.sbatch EXPERIMENT.toml OUT_DIR [more sweep options]
#
# The array must be 1-N (N = the shard count). A task killed by its time limit, or resubmitted for any
# reason (sbatch --array=K ...), resumes its own journal and never repeats a run.
#SBATCH --job-name=stigmergy-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail

usage="usage: sbatch --array=1-N sweep-shards.sbatch (EXPERIMENT.toml | --reproduce) OUT_DIR [options]"
what=${1:?$usage}
out=${2:?$usage}
shift 2
: "${SLURM_ARRAY_TASK_ID:?not a task of a job array: submit with sbatch --array=1-N}"
if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] && [ -z "${SHARDS:-}" ]; then
  echo "sweep-shards.sbatch: the array must be 1-N (it is ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX}), or set SHARDS=N" >&2
  exit 2
fi
# N: the array's last index, unless SHARDS says (when only some tasks are resubmitted, --array=3,7).
shards=${SHARDS:-$SLURM_ARRAY_TASK_MAX}
k=$SLURM_ARRAY_TASK_ID
if [ "$what" = --reproduce ]; then
  command=(reproduce)
else
  command=(sweep "$what")
fi
stigmergy=${STIGMERGY:-stigmergy}
exec "$stigmergy" "${command[@]}" --shard "$k/$shards" --out "$out/shard-$k" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --no-figures "$@"
