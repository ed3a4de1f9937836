#!/bin/bash
# Runs a command against a throw-away single-node Slurm on loopback (munged, slurmctld and slurmd
# in one temporary folder, no systemd, no cgroups, no database), then stops it:
#   tests/cluster/slurm_loopback.sh srun -n 2 --overcommit motionstyle train ... --distributed
# The command sees SLURM_CONF; its exit code is the script's. Needs slurm-wlm and munge, and root
# (SlurmUser=root). Exit code 77 (skip) when they are missing.
set -u

for tool in munged slurmctld slurmd srun scontrol; do
    command -v "$tool" >/dev/null 2>&1 || { echo "slurm_loopback: $tool not found (slurm-wlm, munge)" >&2; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "slurm_loopback: needs root (SlurmUser=root)" >&2; exit 77; }

dir=$(mktemp -d)
chmod 755 "$dir" # munged refuses a socket below a folder others cannot enter
mkdir -p "$dir/key" "$dir/munge" "$dir/spool" "$dir/state" "$dir/log"
chmod 700 "$dir/key"
pids=()

cleanup() {
    scancel --quiet --user=root >/dev/null 2>&1 || true
    scontrol shutdown >/dev/null 2>&1 || true
    for pid in "${pids[@]}"; do
        kill "$pid" 2>/dev/null || true
    done
    for pid in "${pids[@]}"; do
        # Just-exited daemons linger as zombies, so kill -0 is not enough: wait for the process.
        for _ in $(seq 50); do
            state=$(ps -o stat= -p "$pid" 2>/dev/null | tr -d ' ')
            [ -z "$state" ] || [ "${state#Z}" != "$state" ] && break
            sleep 0.1
        done
    done
    rm -rf "$dir"
}
trap cleanup EXIT

# A free TCP port on loopback.
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

dd if=/dev/urandom of="$dir/key/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/key/munge.key"
munged --foreground --force --key-file="$dir/key/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munge/pid" --seed-file="$dir/munge/seed" --log-file="$dir/log/munged.log" \
    >"$dir/log/munged.out" 2>&1 &
pids+=($!)

node=$(slurmd -C | head -1)
name=$(printf '%s\n' "$node" | sed -n 's/^NodeName=\([^ ]*\).*/\1/p')
cat >"$dir/slurm.conf" <<EOF
ClusterName=loopback
SlurmctldHost=$name(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
MailProg=/bin/true
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=loop Nodes=$name Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"

for _ in $(seq 50); do [ -S "$dir/munge/socket" ] && break; sleep 0.1; done
slurmctld -D -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$dir/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
    sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 0.1
done
if ! sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "slurm_loopback: the node did not come up; logs:" >&2
    tail -n 20 "$dir"/log/*.log "$dir"/log/*.out >&2 2>/dev/null
    exit 1
fi

"$@"
code=$?
exit $code
