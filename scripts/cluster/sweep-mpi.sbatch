#!/bin/bash
# One sweep (or reproduce, or calibration) across the nodes of one Slurm job, as one MPI job: rank 0 hands the
# runs out one at a time, each rank runs them on --jobs threads, and rank 0 alone writes the journal and the
# result files.
#
#   sbatch scripts/cluster/sweep-mpi.sbatch EXPERIMENT.toml OUT_DIR [more sweep options]
#   sbatch scripts/cluster/sweep-mpi.sbatch --reproduce OUT_DIR [more reproduce options]
#   sbatch scripts/cluster/sweep-mpi.sbatch --calibrate CALIBRATION.toml OUT_DIR [more calibrate options]
#
# Killed by its time limit? Submit the same command again: it runs with --resume, so it continues from the
# journal and never repeats a run. Change the #SBATCH lines (or give sbatch options) to fit your cluster;
# docs/cluster.md says how to choose nodes, ranks and threads.
#SBATCH --job-name=stigmergy-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
#SBATCH --output=%x-%j.out
set -euo pipefail

usage="usage: sbatch sweep-mpi.sbatch (EXPERIMENT.toml | --reproduce | --calibrate CALIBRATION.toml) OUT_DIR [options]"
what=${1:?$usage}
if [ "$what" = --calibrate ]; then
  command=(calibrate "${2:?$usage}")
  shift
else
  command=(sweep "$what")
fi
out=${2:?$usage}
shift 2
if [ "$what" = --reproduce ]; then
  command=(reproduce)
fi

stigmergy=${STIGMERGY:-stigmergy}  # the binary; give its path if it is not on PATH
# LAUNCHER=srun uses Slurm's own launcher (needs Slurm built with PMIx: srun --mpi=list shows pmix);
# the default, Open MPI's mpirun, reads the allocation from Slurm and needs nothing of it.
launcher=${LAUNCHER:-mpirun}
threads=${SLURM_CPUS_PER_TASK:-1}
# Extra options for mpirun, e.g. MPIRUN_OPTIONS="--mca btl_tcp_if_include ib0".
read -r -a mpirun_options <<<"${MPIRUN_OPTIONS:-}"

# The figures need gnuplot, which compute nodes often lack: draw them afterwards with `stigmergy plot OUT_DIR`.
args=("${command[@]}" --out "$out" --jobs "$threads" --resume --no-figures "$@")
case "$launcher" in
  # --kill-on-bad-exit: a rank that fails ends the job, as mpirun does (srun would leave the others waiting).
  srun) exec srun --mpi=pmix --kill-on-bad-exit=1 --cpus-per-task="$threads" "$stigmergy" "${args[@]}" ;;
  # --bind-to none: each rank's threads may use every CPU Slurm gave its task.
  mpirun) exec mpirun --bind-to none "${mpirun_options[@]}" "$stigmergy" "${args[@]}" ;;
  *) echo "sweep-mpi.sbatch: LAUNCHER must be mpirun or srun, not $launcher" >&2; exit 2 ;;
esac
