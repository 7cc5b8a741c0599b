#!/usr/bin/env bash
# Slurm array job for `bdflat batch`: task i of the array runs shard i of N into OUT_DIR
# (a shared file system is the only assumption); the same script with --merge, submitted
# with a dependency on the array, rebuilds OUT_DIR/results.csv and summary.md.
#
#   sbatch --array=1-N bdflat-array.sbatch OUT_DIR INPUTS... [batch / param options]
#   sbatch --dependency=afterany:<array job id> bdflat-array.sbatch --merge OUT_DIR
#
# tools/slurm/submit.sh does both. The executable is $BDFLAT (default: bdflat on PATH); each
# task runs one model at a time with --threads $SLURM_CPUS_PER_TASK. A task that is
# cancelled or hits its Slurm time limit leaves the rows of the models it finished; resubmit
# the same array to run the rest.
#SBATCH --job-name=bdflat
#SBATCH --cpus-per-task=1
#SBATCH --output=bdflat-%A_%a.log
set -euo pipefail
BDFLAT="${BDFLAT:-bdflat}"
if [[ "${1:-}" == "--merge" ]]; then
  exec "$BDFLAT" batch --merge "$2"
fi
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  echo "bdflat-array.sbatch: not an array task (submit with sbatch --array=1-N)" >&2
  exit 2
fi
out="$1"
shift
# Task ids may start anywhere (--array=0-7): shard = id - min + 1 of max - min + 1.
index=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
count=$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))
exec "$BDFLAT" batch "$@" --out "$out" --shard "$index/$count" --jobs 1 \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
