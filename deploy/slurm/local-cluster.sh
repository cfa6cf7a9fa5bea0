#!/usr/bin/env bash
# A one-node Slurm on this machine, for testing sweeps as job arrays.
#
#   deploy/slurm/local-cluster.sh start [DIR]   start munged, slurmctld, slurmd
#   deploy/slurm/local-cluster.sh status [DIR]  say what runs
#   deploy/slurm/local-cluster.sh stop [DIR]    stop what `start` started
#
# DIR (default $AXLEBOX_SLURM_DIR, else /tmp/axlebox-slurm) holds
# everything: the munge key and socket, slurm.conf, state, spool, logs and
# the daemons' pid files. The controller and only node is this host's short
# name, with the CPUs and memory `slurmd -C` reports. Clients find the
# cluster through SLURM_CONF: `source DIR/env.sh`.
#
# Debian's slurm-wlm and munge are installed with apt-get when absent
# (root needed). `start` on a running cluster only reports it; `stop` stops
# only the processes whose pid files DIR holds and whose command line names
# DIR, so it never touches a daemon it did not start. Ports: 6817 and 6818,
# or $AXLEBOX_SLURMCTLD_PORT and $AXLEBOX_SLURMD_PORT.
set -euo pipefail

action="${1:-start}"
dir="${2:-${AXLEBOX_SLURM_DIR:-/tmp/axlebox-slurm}}"
ctld_port="${AXLEBOX_SLURMCTLD_PORT:-6817}"
slurmd_port="${AXLEBOX_SLURMD_PORT:-6818}"
# Seconds to wait for the node to come up idle, and for a daemon to stop.
up_timeout_s=60
stop_timeout_s=20

say() { echo "local-cluster: $*" >&2; }
die() { say "$*"; exit 1; }

# The pid in pid file $1 if that process runs and its command line names
# $dir (so a pid reused by another program is never taken for ours).
our_pid() {
    local file="$1" pid
    [[ -s "$file" ]] || return 1
    pid="$(tr -dc '0-9' < "$file")"
    [[ -n "$pid" && -r "/proc/$pid/cmdline" ]] || return 1
    tr '\0' ' ' < "/proc/$pid/cmdline" | grep -qF -- "$dir" || return 1
    echo "$pid"
}

# Whether process $1 still runs (a zombie, dead but not yet reaped by its
# parent, does not).
alive() {
    kill -0 "$1" 2>/dev/null && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status" 2>/dev/null
}

install_packages() {
    local missing=()
    command -v munged >/dev/null || missing+=(munge)
    command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
        && command -v sbatch >/dev/null || missing+=(slurm-wlm)
    ((${#missing[@]} == 0)) && return 0
    [[ "$(id -u)" == 0 ]] || die "needs ${missing[*]} (apt-get install ${missing[*]}, as root)"
    say "installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" >/dev/null
}

port_free() {
    ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

write_config() {
    local host node
    host="$(hostname -s)"
    node="$(slurmd -C | head -n 1)"
    [[ "$node" == NodeName=* ]] || die "slurmd -C printed no node line: $node"
    # The short name must resolve: the controller and the node are it.
    getent hosts "$host" >/dev/null || die "$host (hostname -s) does not resolve"
    mkdir -p "$dir"/{munge,state,spool,log,run}
    chmod 0700 "$dir/munge"
    cat > "$dir/slurm.conf" <<CONF
# One-node test cluster written by deploy/slurm/local-cluster.sh.
ClusterName=axlebox-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# Finished jobs stay visible to scontrol for 10 minutes.
MinJobAge=600
$node State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    echo "export SLURM_CONF=$dir/slurm.conf" > "$dir/env.sh"
}

start() {
    if our_pid "$dir/run/slurmctld.pid" >/dev/null && our_pid "$dir/run/slurmd.pid" >/dev/null \
        && our_pid "$dir/run/munged.pid" >/dev/null; then
        say "already running in $dir"
        status
        return 0
    fi
    stop quiet
    install_packages
    for p in "$ctld_port" "$slurmd_port"; do
        port_free "$p" || die "port $p is in use (another Slurm?): set AXLEBOX_SLURMCTLD_PORT and AXLEBOX_SLURMD_PORT"
    done
    write_config
    export SLURM_CONF="$dir/slurm.conf"
    if [[ ! -s "$dir/munge/munge.key" ]]; then
        mungekey --create --keyfile="$dir/munge/munge.key"
    fi
    chmod 0400 "$dir/munge/munge.key"
    # --force: the socket's directory lies under /tmp, whose sticky,
    # world-writable parent munged would otherwise refuse.
    munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
        --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
        --seed-file="$dir/munge/munged.seed"
    slurmctld -f "$SLURM_CONF"
    slurmd -f "$SLURM_CONF"
    local waited=0 state=""
    while ((waited < up_timeout_s * 10)); do
        state="$(sinfo -h -o %T 2>/dev/null || true)"
        [[ "$state" == idle ]] && break
        sleep 0.1
        waited=$((waited + 1))
    done
    if [[ "$state" != idle ]]; then
        stop quiet
        die "the node was '${state:-not answering}' after ${up_timeout_s} s; stopped again (logs: $dir/log)"
    fi
    say "up in $((waited / 10)).$((waited % 10)) s: $(sinfo -h -o '%P %D %T %c' | head -n 1) CPUs; source $dir/env.sh"
}

stop() {
    local quiet="${1:-}" name pid n
    for name in slurmd slurmctld munged; do
        pid="$(our_pid "$dir/run/$name.pid")" || { rm -f "$dir/run/$name.pid"; continue; }
        kill -TERM "$pid" 2>/dev/null || true
        n=0
        while alive "$pid" && ((n < stop_timeout_s * 10)); do
            sleep 0.1
            n=$((n + 1))
        done
        if alive "$pid"; then
            kill -KILL "$pid" 2>/dev/null || true
        fi
        rm -f "$dir/run/$name.pid"
        [[ -n "$quiet" ]] || say "stopped $name ($pid)"
    done
}

status() {
    local name pid
    for name in munged slurmctld slurmd; do
        if pid="$(our_pid "$dir/run/$name.pid")"; then
            say "$name running ($pid)"
        else
            say "$name not running"
        fi
    done
    if [[ -s "$dir/slurm.conf" ]]; then
        SLURM_CONF="$dir/slurm.conf" sinfo 2>&1 | sed 's/^/  /' >&2 || true
    fi
}

case "$action" in
    start) start ;;
    stop) stop ;;
    status) status ;;
    *) die "usage: $0 start|status|stop [DIR]" ;;
esac
