#!/usr/bin/env bash
# One damsph case on several nodes with Slurm (docs/mpi.md). By default
# each MPI rank holds the whole particle store and computes a share of the
# rate pass, so give every rank the memory of the whole run (`damsph check
# CASE` prints the estimate) and its cores as OpenMP threads. With
# DECOMPOSITION=space each rank steps its own region of space and a halo (the
# same results; the set-up and each output still hold the whole store).
#
#   sbatch scripts/slurm/damsph.sbatch CASE.toml OUT [--set KEY=VALUE ...]
#   sbatch scripts/slurm/damsph.sbatch --resume OUT [--set time.end=T]
#
# A job stopped by its time limit (Slurm sends SIGTERM first, see
# --signal below) writes a checkpoint; submit the --resume form to go on,
# on any number of nodes.
#SBATCH --job-name=damsph
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=damsph-%j.out
set -euo pipefail

DAMSPH=${DAMSPH:-$(command -v damsph || echo build/damsph)}
threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads OMP_PROC_BIND=close OMP_PLACES=cores

if [ "${1:-}" = "--resume" ]; then
  [ $# -ge 2 ] || { echo "usage: $0 --resume OUT [--set time.end=T]" >&2; exit 2; }
  out=$2; shift 2
  cmd=(resume "$out" "$@")
else
  [ $# -ge 2 ] || { echo "usage: $0 CASE.toml OUT [--set KEY=VALUE ...]" >&2; exit 2; }
  case_file=$1 out=$2; shift 2
  cmd=(run "$case_file" --out "$out" "$@")
fi

# srun starts one rank per task with its cores (--cpus-per-task); only the
# first rank writes OUT, which must be on a file system every node sees.
# (With Open MPI's launcher instead: mpirun --map-by ppr:1:node:pe=$threads.)
srun --cpu-bind=cores "$DAMSPH" "${cmd[@]}" --threads "$threads" --decomposition "${DECOMPOSITION:-replicated}"
