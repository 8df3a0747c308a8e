#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying `gaitlab slurm` and for tests/slurm.rs.
#
#   scripts/slurm-local.sh start   # munged (if not running), slurmctld, slurmd; waits for `idle`
#   scripts/slurm-local.sh stop    # stops the daemons this script started, by their pid files
#   scripts/slurm-local.sh env     # prints `export SLURM_CONF=...` for sbatch/squeue/sinfo
#
# Needs root and Debian's `slurm-wlm` and `munge` (apt-get install -y slurm-wlm munge). The
# daemons run as root (SlurmUser=root) with Linux process tracking and no task plugin, so no
# cgroups or systemd are needed; their state, spool, logs and pid files live in
# $GAITLAB_SLURM_DIR (default /tmp/gaitlab-slurm), and the configuration is that folder's
# slurm.conf: Slurm's commands find it through SLURM_CONF, nothing under /etc/slurm changes.
set -euo pipefail

dir="${GAITLAB_SLURM_DIR:-/tmp/gaitlab-slurm}"
conf="$dir/slurm.conf"
host="$(hostname -s)"

die() { echo "slurm-local: $*" >&2; exit 1; }

# Waits up to $2 seconds for the command in $1 to succeed.
wait_for() {
    local deadline=$((SECONDS + $2))
    until eval "$1" >/dev/null 2>&1; do
        [ "$SECONDS" -lt "$deadline" ] || return 1
        sleep 0.5
    done
}

start_munge() {
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        return # a munged is already serving; it is not ours to stop
    fi
    if [ ! -s /etc/munge/munge.key ]; then
        install -d -o munge -g munge -m 700 /etc/munge
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
    install -d -o munge -g munge -m 755 /run/munge
    install -d -o munge -g munge -m 700 /var/lib/munge /var/log/munge
    runuser -u munge -- /usr/sbin/munged
    wait_for "munge -n | unmunge" 10 || die "munged did not start (see /var/log/munge/munged.log)"
    # munged writes its pid file as the munge user under /run/munge; keep a copy as the mark
    # that this script started it.
    cp /run/munge/munged.pid "$dir/munged.pid"
}

write_conf() {
    mkdir -p "$dir/state" "$dir/spool"
    cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster for gaitlab's tests.
ClusterName=gaitlab-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# Schedule at once (tests wait on dependencies) and keep finished jobs visible to scontrol.
SchedulerParameters=sched_interval=1,bf_interval=1
MinJobAge=600
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

running() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

start() {
    [ "$(id -u)" = 0 ] || die "needs root (the daemons run as root)"
    command -v slurmctld >/dev/null || die "slurmctld not found: apt-get install -y slurm-wlm munge"
    mkdir -p "$dir"
    if running "$dir/slurmctld.pid" && running "$dir/slurmd.pid"; then
        echo "slurm-local: already running ($conf)"
        return
    fi
    start_munge
    write_conf
    export SLURM_CONF="$conf"
    running "$dir/slurmctld.pid" || slurmctld -f "$conf"
    running "$dir/slurmd.pid" || slurmd -f "$conf"
    if ! wait_for "sinfo -h -n $host -o %T | grep -qx idle" 60; then
        die "node $host not idle after 60 s (see $dir/slurmctld.log and $dir/slurmd.log)"
    fi
    echo "slurm-local: node $host idle; export SLURM_CONF=$conf"
}

stop_one() {
    local pidfile="$dir/$1.pid"
    if running "$pidfile"; then
        local pid
        pid="$(cat "$pidfile")"
        kill "$pid"
        wait_for "! kill -0 $pid" 20 || { kill -9 "$pid" 2>/dev/null || true; }
    fi
    rm -f "$pidfile"
}

stop() {
    # slurmd first, so the controller does not mark the node down while it stops.
    stop_one slurmd
    stop_one slurmctld
    stop_one munged # only present if this script started munged
    echo "slurm-local: stopped"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    env) echo "export SLURM_CONF=$conf" ;;
    *) die "usage: $0 start|stop|env" ;;
esac
