#!/bin/bash
# A throw-away single-node Slurm cluster on 127.0.0.1, for tests: munged, slurmctld and slurmd run
# as the calling user (root) from one temporary folder, without systemd, cgroups or a database.
#
#   slurm_loopback.sh available        exit 0 when slurm-wlm and munge are installed, else print what
#                                      is missing and exit 77 (ctest's SKIP_RETURN_CODE)
#   slurm_loopback.sh start            start a cluster and print its folder (CLUSTER) on stdout; it
#                                      runs until 'stop'. Wait for the node is included: jobs can be
#                                      submitted as soon as this returns.
#   slurm_loopback.sh env CLUSTER      print "export SLURM_CONF=..." for eval: every client command
#                                      (sbatch, srun, squeue, scontrol...) needs SLURM_CONF
#   slurm_loopback.sh stop CLUSTER     cancel every job, stop the daemons and remove the folder
#   slurm_loopback.sh run CMD [ARG...] start, run CMD with SLURM_CONF (and SLURM_LOOPBACK=CLUSTER)
#                                      exported, then stop, also when CMD fails or a signal arrives;
#                                      exits with CMD's status
#
# The cluster: one node named after this host with the CPUs and memory 'slurmd -C' reports, one
# partition "loopback" (default), free TCP ports on 127.0.0.1. Limits of such a cluster: no sacct
# (poll squeue), '%a' is expanded in --output/--error only, and more tasks than CPUs wait forever
# unless --overcommit is given. Daemon logs are CLUSTER/*.log (printed by 'stop' when
# SLURM_LOOPBACK_VERBOSE=1). Every wait is bounded (SLURM_LOOPBACK_TIMEOUT seconds, default 60).

set -u

timeout_s=${SLURM_LOOPBACK_TIMEOUT:-60}

die() {
    echo "slurm_loopback: $*" >&2
    exit 1
}

available() {
    local missing=()
    for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
        command -v "$tool" >/dev/null 2>&1 || missing+=("$tool")
    done
    if ((${#missing[@]})); then
        echo "slurm_loopback: skipped: not installed: ${missing[*]} (packages slurm-wlm and munge)" >&2
        return 77
    fi
    if [ "$(id -u)" != 0 ]; then
        echo "slurm_loopback: skipped: slurmd must run as root to start jobs" >&2
        return 77
    fi
    return 0
}

# A TCP port nobody listens on (between 20000 and 60000).
free_port() {
    local p
    for _ in $(seq 100); do
        p=$((20000 + RANDOM % 40000))
        if ! ss -Htln "sport = :$p" 2>/dev/null | grep -q .; then
            echo "$p"
            return 0
        fi
    done
    return 1
}

# true while the process runs (a zombie, an exited daemon not yet reaped, does not count).
running() {
    local state
    state=$(ps -o stat= -p "$1" 2>/dev/null) || return 1
    [ -n "$state" ] && [[ $state != Z* ]]
}

stopped() { ! running "$1"; }

wait_for() { # SECONDS COMMAND...
    local until=$((SECONDS + $1))
    shift
    while ! "$@" >/dev/null 2>&1; do
        ((SECONDS < until)) || return 1
        sleep 0.1
    done
}

node_idle() {
    SLURM_CONF="$1/slurm.conf" timeout 5 sinfo -h -N -o '%t' 2>/dev/null | grep -qx 'idle'
}

start() {
    available || exit $?
    local dir host node cpus ctld_port d_port
    dir=$(mktemp -d "${TMPDIR:-/tmp}/slurm-loopback.XXXXXX") || die "cannot create a folder"
    chmod 755 "$dir"
    mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
    chmod 700 "$dir/munge" # the key's folder; the socket's must be open to all (munged checks both)
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge/munge.key"
    setsid munged --foreground --socket="$dir/munge.sock" --key-file="$dir/munge/munge.key" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed" \
        </dev/null >>"$dir/munged.log" 2>&1 &
    echo $! >"$dir/munged.pid"
    if ! wait_for "$timeout_s" test -S "$dir/munge.sock"; then
        cat "$dir/munged.log" >&2
        stop_dir "$dir"
        die "munged did not start"
    fi

    host=$(hostname)
    node=$(slurmd -C | head -n 1) # "NodeName=HOST CPUs=... RealMemory=..."
    [[ $node == NodeName=* ]] || { stop_dir "$dir"; die "slurmd -C gave no node line"; }
    cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$node")
    ctld_port=$(free_port) && d_port=$(free_port) || { stop_dir "$dir"; die "no free port"; }
    while [ "$d_port" = "$ctld_port" ]; do d_port=$(free_port); done
    cat >"$dir/slurm.conf" <<EOF
ClusterName=loopback
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=loopback Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    echo "$cpus" >"$dir/cpus"
    setsid slurmctld -D -f "$dir/slurm.conf" </dev/null >>"$dir/slurmctld.out" 2>&1 &
    echo $! >"$dir/slurmctld.daemon"
    setsid slurmd -D -f "$dir/slurm.conf" </dev/null >>"$dir/slurmd.out" 2>&1 &
    echo $! >"$dir/slurmd.daemon"
    if ! wait_for "$timeout_s" node_idle "$dir"; then
        tail -n 20 "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/*.out >&2 2>/dev/null
        stop_dir "$dir"
        die "the node did not become idle within $timeout_s s"
    fi
    echo "$dir"
}

stop_dir() {
    local dir=$1 pid
    [ -f "$dir/slurm.conf" ] || [ -f "$dir/munged.pid" ] || die "$dir is not a cluster of this script"
    export SLURM_CONF="$dir/slurm.conf"
    if [ -f "$dir/slurmctld.daemon" ]; then
        timeout 10 scancel --full --quiet --user="$(id -un)" >/dev/null 2>&1
        timeout 10 scontrol shutdown >/dev/null 2>&1
    fi
    for name in slurmd slurmctld munged; do
        local file="$dir/$name.daemon"
        [ "$name" = munged ] && file="$dir/munged.pid"
        [ -f "$file" ] || continue
        pid=$(cat "$file")
        [ -n "$pid" ] || continue
        [ "$name" = munged ] && kill -TERM "$pid" 2>/dev/null # munged has no shutdown request
        wait_for 15 stopped "$pid" || kill -TERM "$pid" 2>/dev/null
        wait_for 10 stopped "$pid" || kill -KILL "$pid" 2>/dev/null
    done
    if [ "${SLURM_LOOPBACK_VERBOSE:-0}" = 1 ]; then
        tail -n 50 "$dir"/*.log >&2 2>/dev/null
    fi
    rm -rf "$dir"
}

cmd=${1:-}
shift || true
case "$cmd" in
available) available ;;
start) start ;;
env)
    [ -f "${1:-}/slurm.conf" ] || die "usage: $0 env CLUSTER"
    echo "export SLURM_CONF=$1/slurm.conf"
    ;;
stop)
    [ -n "${1:-}" ] || die "usage: $0 stop CLUSTER"
    stop_dir "$1"
    ;;
run)
    (($#)) || die "usage: $0 run CMD [ARG...]"
    available || exit $?
    cluster=$(start) || exit 1
    trap 'stop_dir "$cluster"' EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM
    export SLURM_CONF="$cluster/slurm.conf" SLURM_LOOPBACK="$cluster"
    "$@"
    status=$?
    exit $status
    ;;
*)
    sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'
    [ "$cmd" = help ] || [ "$cmd" = --help ] || exit 2
    ;;
esac
