#!/usr/bin/env bash
# One Slurm array task of a sweep, or the merge after the array.
#
# As an array task (`sbatch --array=1-N`), runs shard
# $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT of the sweep:
#   sbatch --array=1-8 deploy/slurm/sweep.sbatch cases/sweeps/fault-snr.toml out/fault-snr
# Outside an array, merges the output directory (manifest.csv,
# timings.csv) and says whether every task has its record:
#   sbatch --dependency=afterany:JOBID deploy/slurm/sweep.sbatch --merge out/fault-snr
# (deploy/slurm/submit.sh does both.) Shards are numbered from 1, so the
# array must be 1-N; task i of the plan belongs to shard i mod N + 1.
# A task cancelled or preempted mid-run leaves no partial record:
# resubmit the same array and the shards skip what is done.
#
# The binary is $AXLEBOX if set, else `axlebox` on PATH (sbatch passes the
# submitting shell's environment); each shard runs
# ${SLURM_CPUS_PER_TASK:-1} worker threads.
#SBATCH --job-name=axlebox-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
set -euo pipefail

axlebox="${AXLEBOX:-axlebox}"

if [[ "${1:-}" == "--merge" ]]; then
    [[ $# == 2 ]] || { echo "usage: sweep.sbatch --merge DIR" >&2; exit 2; }
    exec "$axlebox" sweep merge "$2"
fi

[[ $# == 2 ]] || { echo "usage: sbatch --array=1-N sweep.sbatch SWEEP.toml DIR" >&2; exit 2; }
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" || -z "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
    echo "sweep.sbatch: not an array task: submit with --array=1-N" >&2
    exit 2
fi
exec "$axlebox" sweep run "$1" --out "$2" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
