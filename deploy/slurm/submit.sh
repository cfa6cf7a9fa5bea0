#!/usr/bin/env bash
# Submits a sweep as a Slurm job array of SHARDS tasks and a merge job that
# runs once they have all ended; prints the two job ids.
#
#   deploy/slurm/submit.sh SWEEP.toml DIR SHARDS [sbatch options…]
#
# Extra options go to both submissions (e.g. --partition, --time,
# --cpus-per-task). Size SHARDS with `axlebox sweep plan SWEEP.toml
# --shards SHARDS`, which prints the CPU time of the slowest shard.
set -euo pipefail

[[ $# -ge 3 ]] || { echo "usage: $0 SWEEP.toml DIR SHARDS [sbatch options]" >&2; exit 2; }
sweep="$1" out="$2" shards="$3"
shift 3
here="$(cd "$(dirname "$0")" && pwd)"
axlebox="${AXLEBOX:-axlebox}"

# Refuse a bad sweep file before anything is queued.
"$axlebox" sweep plan "$sweep" >/dev/null
array="$(sbatch --parsable --array="1-$shards" "$@" "$here/sweep.sbatch" "$sweep" "$out")"
array="${array%%;*}"
merge="$(sbatch --parsable --dependency="afterany:$array" --job-name=axlebox-merge \
    "$@" "$here/sweep.sbatch" --merge "$out")"
merge="${merge%%;*}"
echo "$array $merge"
