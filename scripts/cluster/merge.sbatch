#!/bin/bash
# The merge of a job array's shards (sweep-shards.sbatch) into the results of the whole sweep, the same bytes
# as the sweep on one machine. It refuses, with exit 2 and a message, a shard missing, given twice, of
# another experiment, or unfinished; rerun the failed shards (sbatch --array=K ...) and then this again.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/cluster/merge.sbatch OUT_DIR
#
# Reads OUT_DIR/shard-*, writes OUT_DIR/merged.
#SBATCH --job-name=stigmergy-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=%x-%j.out
set -euo pipefail

out=${1:?usage: sbatch merge.sbatch OUT_DIR [more merge options]}
shift
stigmergy=${STIGMERGY:-stigmergy}
shopt -s nullglob
shards=("$out"/shard-*)
if [ ${#shards[@]} -eq 0 ]; then
  echo "merge.sbatch: no shard directories $out/shard-*" >&2
  exit 2
fi
# Figures only where gnuplot is installed; else `stigmergy plot OUT_DIR/merged` afterwards.
figures=()
command -v gnuplot >/dev/null || figures=(--no-figures)
exec "$stigmergy" merge "${shards[@]}" --out "$out/merged" "${figures[@]}" "$@"
