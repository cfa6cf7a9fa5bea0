#!/usr/bin/env bash
# The shipped example sweep on a real, local one-node Slurm
# (local-cluster.sh), checked against a plain local run:
#
# 1. `sweep run` of cases/sweeps/fault-snr.toml on this machine;
# 2. the same sweep as an 8-task job array with its dependent merge job:
#    every record and the manifest byte-identical to (1) (sha256sum);
# 3. another 8-task array with one task cancelled mid-run (scancel): only
#    whole records are left, the merge says the sweep is incomplete; the
#    array resubmitted completes it with no task written twice, no partial
#    file, and a manifest identical to (1).
#
# Needs root when slurm-wlm or munge must be installed. Stops only the
# cluster it started, and removes its scratch directory unless
# AXLEBOX_KEEP=1.
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
sweep="$root/cases/sweeps/fault-snr.toml"
tasks=48
shards=8
# Longest wait for an array (and its merge) to end, s: the 48 records take
# ~20 s of CPU; a loaded 2-core machine may take several times that.
job_timeout_s=900

work="$(mktemp -d /tmp/axlebox-slurm-test.XXXXXX)"
cluster="$work/cluster"
cleanup() {
    "$root/deploy/slurm/local-cluster.sh" stop "$cluster" || true
    [[ "${AXLEBOX_KEEP:-0}" == 1 ]] && echo "kept $work" >&2 || rm -rf "$work"
}
trap cleanup EXIT
say() { echo "test-local: $*" >&2; }
fail() { say "FAILED: $*"; exit 1; }
started=$SECONDS

cargo build --release --quiet
export AXLEBOX="$root/target/release/axlebox"
"$root/deploy/slurm/local-cluster.sh" start "$cluster"
# shellcheck source=/dev/null
source "$cluster/env.sh"

# Waits until none of the given jobs is queued or running.
wait_jobs() {
    local t0=$SECONDS
    while [[ -n "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ]]; do
        ((SECONDS - t0 < job_timeout_s)) || fail "jobs $* still queued after ${job_timeout_s} s"
        sleep 0.2
    done
}
# `STATE EXIT` of a finished job, e.g. `COMPLETED 0:0`.
job_end() {
    scontrol show job "$1" | tr ' ' '\n' | awk -F= '/^JobState=/{s=$2} /^ExitCode=/{e=$2} END{print s, e}'
}
checksums() {
    (cd "$1/records" && sha256sum -- *)
}
# Sum of "N written" (or, with $2 = verified, "N verified") over the
# shards' outputs in directory $1.
shard_sum() {
    local what="${2:-written}"
    cat "$1"/slurm-*_*.out | sed -n "s/.* \\([0-9]*\\) $what.*/\\1/p" | awk '{s+=$1} END{print s+0}'
}

say "local run"
"$AXLEBOX" sweep run "$sweep" --out "$work/local" --quiet
"$AXLEBOX" sweep merge "$work/local" >/dev/null
[[ "$(checksums "$work/local" | wc -l)" == $((2 * tasks)) ]] || fail "local run: not $tasks records"

say "$shards-task array"
mkdir -p "$work/logs-array"
read -r array merge < <(cd "$work/logs-array" && "$root/deploy/slurm/submit.sh" "$sweep" "$work/array" "$shards")
wait_jobs "$array" "$merge"
[[ "$(job_end "$merge")" == "COMPLETED 0:0" ]] || fail "merge job: $(job_end "$merge")"
diff <(checksums "$work/local") <(checksums "$work/array") >/dev/null \
    || fail "array records differ from the local run's"
cmp "$work/local/manifest.csv" "$work/array/manifest.csv" || fail "array manifest differs"
say "records and manifest byte-identical to the local run ($((2 * tasks)) files)"

say "$shards-task array with one task cancelled mid-run"
mkdir -p "$work/logs-cancel"
# `ID SHARD` per task: task i is in shard i mod N + 1 (plan's index column).
"$AXLEBOX" sweep plan "$sweep" | awk -v n="$shards" '$1 ~ /^[0-9]+$/ && length($2) == 16 {print $2, $1 % n + 1}' \
    > "$work/shards.txt"
[[ "$(wc -l < "$work/shards.txt")" == "$tasks" ]] || fail "plan lists $(wc -l < "$work/shards.txt") tasks"
read -r array merge < <(cd "$work/logs-cancel" && "$root/deploy/slurm/submit.sh" "$sweep" "$work/cancel" "$shards")
victim=1
per_shard=$((tasks / shards))
shard_done() {
    local n=0 id k
    while read -r id k; do
        [[ "$k" == "$victim" && -e "$work/cancel/records/$id.json" ]] && n=$((n + 1))
    done < "$work/shards.txt"
    echo "$n"
}
t0=$SECONDS
until (( $(shard_done) >= 1 )); do
    ((SECONDS - t0 < job_timeout_s)) || fail "shard $victim wrote nothing"
    sleep 0.02
done
scancel "${array}_${victim}"
wait_jobs "$array" "$merge"
kept=$(shard_done)
((kept < per_shard)) || fail "shard $victim finished ($kept records) before it was cancelled"
[[ "$(job_end "${array}_${victim}")" == CANCELLED* ]] || fail "shard $victim: $(job_end "${array}_${victim}")"
[[ "$(job_end "$merge")" == "FAILED 1:0" ]] || fail "merge of the cancelled array: $(job_end "$merge") (should exit 1: incomplete)"
status="$("$AXLEBOX" sweep status "$work/cancel" --verify || true)"
expected="$((tasks - per_shard + kept)) done, $((per_shard - kept)) missing, 0 failed"
[[ "$status" == *"$expected"* ]] || fail "after the cancel: $status (expected $expected)"
[[ "$status" != *damaged* && "$status" != *stray* ]] || fail "after the cancel: $status"
say "cancelled shard $victim after $kept of its $per_shard records: $(head -n 1 <<< "$status")"

say "the same array resubmitted"
mkdir -p "$work/logs-resubmit"
read -r array merge < <(cd "$work/logs-resubmit" && "$root/deploy/slurm/submit.sh" "$sweep" "$work/cancel" "$shards")
wait_jobs "$array" "$merge"
[[ "$(job_end "$merge")" == "COMPLETED 0:0" ]] || fail "merge after resubmission: $(job_end "$merge")"
# Each record once: the resubmission writes exactly the missing ones and
# verifies and skips all the others.
missing=$((per_shard - kept))
[[ "$(shard_sum "$work/logs-resubmit")" == "$missing" ]] \
    || fail "the resubmission wrote $(shard_sum "$work/logs-resubmit") records, not the $missing missing"
[[ "$(shard_sum "$work/logs-resubmit" verified)" == $((tasks - missing)) ]] \
    || fail "the resubmission verified $(shard_sum "$work/logs-resubmit" verified) records, not $((tasks - missing))"
[[ -z "$(ls -A "$work/cancel/work")" ]] || fail "work/ not empty: $(ls -A "$work/cancel/work")"
[[ -z "$(find "$work/cancel/records" -name '.*')" ]] || fail "temporary files in records/"
diff <(checksums "$work/local") <(checksums "$work/cancel") >/dev/null \
    || fail "records after resubmission differ from the local run's"
cmp "$work/local/manifest.csv" "$work/cancel/manifest.csv" || fail "manifest after resubmission differs"
"$AXLEBOX" sweep status "$work/cancel" --verify >/dev/null || fail "sweep status after resubmission"
say "complete: each record written once, none partial, manifest identical ($((SECONDS - started)) s)"
