#!/bin/bash
# Submits a sweep as a job array of N shards and the merge job that runs once every shard has succeeded
# (--dependency=afterok): the whole sweep's results land in OUT_DIR/merged.
#
#   scripts/cluster/submit-shards.sh N (EXPERIMENT.toml | --reproduce) OUT_DIR [more sweep options]
#
# Extra sbatch options for the shards (partition, account, time) go in SBATCH_OPTIONS, e.g.
#   SBATCH_OPTIONS="--partition=short --time=01:00:00" scripts/cluster/submit-shards.sh 32 study.toml out
set -euo pipefail

usage="usage: submit-shards.sh N (EXPERIMENT.toml | --reproduce) OUT_DIR [options]"
shards=${1:?$usage}
what=${2:?$usage}
out=${3:?$usage}
shift 3
case "$shards" in
  '' | *[!0-9]* | 0) echo "submit-shards.sh: N must be a whole number >= 1, not $shards" >&2; exit 2 ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
read -r -a options <<<"${SBATCH_OPTIONS:-}"
mkdir -p "$out"
array=$(sbatch --parsable "${options[@]}" --array="1-$shards" "$here/sweep-shards.sbatch" "$what" "$out" "$@")
array=${array%%;*}  # "jobid;cluster" on a federation
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/merge.sbatch" "$out")
echo "shards: job array $array (1-$shards); merge: job ${merge%%;*}, after every shard succeeds"
echo "a shard that failed or hit its time limit: sbatch --array=K $here/sweep-shards.sbatch $what $out $*"
echo "(with SHARDS=$shards in the environment), then the merge again: sbatch $here/merge.sbatch $out"
