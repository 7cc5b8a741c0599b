#!/usr/bin/env bash
# Submits a sharded `bdflat batch` to Slurm: an array of N tasks (tools/slurm/bdflat-array.sbatch,
# one shard each) and a merge job that runs after the whole array (afterany: also when some
# tasks failed or were cancelled). Prints the two job ids.
#
#   tools/slurm/submit.sh N OUT_DIR INPUTS... [batch / param options]
#
# sbatch options come from the environment (SBATCH_PARTITION, SBATCH_TIMELIMIT,
# SBATCH_ACCOUNT, ...; see `man sbatch`), e.g. SBATCH_TIMELIMIT=02:00:00; CPUS_PER_TASK
# (default 1) is each task's --cpus-per-task and so its thread count. BDFLAT names the
# executable (default: build/tools/bdflat of this checkout); it must be reachable from the
# compute nodes, like OUT_DIR and the inputs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if (($# < 3)); then
  awk 'NR > 1 && !/^#/ {exit} NR > 1 {print}' "${BASH_SOURCE[0]}" >&2
  exit 2
fi
n="$1"
out="$2"
shift 2
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
  echo "submit.sh: N must be a positive integer (got '$n')" >&2
  exit 2
fi
export BDFLAT="${BDFLAT:-$ROOT/build/tools/bdflat}"
mkdir -p "$out/slurm"
array=$(sbatch --parsable --array="1-$n" --cpus-per-task="${CPUS_PER_TASK:-1}" \
  --output="$out/slurm/shard-%a.log" \
  "$ROOT/tools/slurm/bdflat-array.sbatch" "$out" "$@")
array="${array%%;*}"
merge=$(sbatch --parsable --dependency="afterany:$array" --job-name=bdflat-merge \
  --output="$out/slurm/merge.log" "$ROOT/tools/slurm/bdflat-array.sbatch" --merge "$out")
merge="${merge%%;*}"
echo "array $array"
echo "merge $merge"
