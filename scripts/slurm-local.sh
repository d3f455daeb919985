#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, to try the cluster path of prr-run (issue 17).
#
#   scripts/slurm-local.sh start    install (only what is missing), configure, start, wait
#   scripts/slurm-local.sh stop     stop the daemons by their pid files
#   scripts/slurm-local.sh status   say what runs; exit 0 when the cluster answers
#
# Every command is idempotent. It needs root and Debian's packages (slurmctld, slurmd,
# slurm-client, munge: Slurm 22.05 on bookworm). Written for machines without systemd:
# package scripts cannot start services there, so the daemons are started directly and
# survive this script; `stop` ends them through their pid files.
#
# The configuration keeps SLURM away from the machine's cgroups (ProctrackType=linuxproc,
# TaskPlugin=task/none) and has no accounting (no slurmdbd): `sacct` does not work, which is
# why prr-run's SLURM launcher polls `squeue` instead. It refuses to overwrite a slurm.conf
# it did not write (a real cluster's).
set -euo pipefail

PACKAGES=(slurmctld slurmd slurm-client munge)
CONF=/etc/slurm/slurm.conf
MARKER="# Written by prr-experiments scripts/slurm-local.sh"
RUN_DIR=/run/slurm
MUNGE_RUN=/run/munge
MUNGE_PID=$MUNGE_RUN/munged.pid
CTLD_PID=$RUN_DIR/slurmctld.pid
SLURMD_PID=$RUN_DIR/slurmd.pid
LOG_DIR=/var/log/slurm
STATE_DIR=/var/lib/slurm
LOCK=/run/prr-slurm-local.lock
WAIT_S=${SLURM_LOCAL_WAIT_S:-60}

say() { echo "slurm-local: $*"; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

need_root() {
    [ "$(id -u)" -eq 0 ] || die "must run as root (it installs packages and starts daemons)"
}

installed() {
    command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
        && command -v sbatch >/dev/null && command -v munged >/dev/null
}

install_packages() {
    installed && return 0
    command -v apt-get >/dev/null || die "no apt-get: install ${PACKAGES[*]} by hand"
    say "installing ${PACKAGES[*]}"
    export DEBIAN_FRONTEND=noninteractive
    # The package lists may be missing (a fresh container) or stale: update once on failure.
    apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" >/dev/null \
        || { apt-get update -q >/dev/null && \
             apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" >/dev/null; } \
        || die "apt-get could not install ${PACKAGES[*]}"
}

alive() {  # alive PIDFILE: the process named in PIDFILE runs
    [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

write_config() {
    if [ -e "$CONF" ] && ! grep -qF "$MARKER" "$CONF"; then
        die "$CONF exists and was not written by this script (a real cluster's?): not touching it"
    fi
    local host node
    host=$(hostname -s)
    # The first line of `slurmd -C` describes this machine exactly; a bare CPUs=N line makes
    # slurmd warn about the topology. NodeAddr: the host name may not resolve in a container.
    node=$(slurmd -C | head -n 1)
    mkdir -p /etc/slurm "$RUN_DIR" "$LOG_DIR" "$STATE_DIR/slurmctld" "$STATE_DIR/slurmd"
    cat >"$CONF.tmp" <<EOF
$MARKER: a one-node test cluster.
ClusterName=prr-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$LOG_DIR/slurmctld.log
SlurmdLogFile=$LOG_DIR/slurmd.log
StateSaveLocation=$STATE_DIR/slurmctld
SlurmdSpoolDir=$STATE_DIR/slurmd
# Finished jobs stay visible to squeue for 5 min: without accounting that is how the
# launcher learns how a job ended.
MinJobAge=300
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    if [ -e "$CONF" ] && cmp -s "$CONF.tmp" "$CONF"; then
        rm -f "$CONF.tmp"
    else
        mv "$CONF.tmp" "$CONF"
    fi
}

daemon() {  # daemon COMMAND...: start a daemon detached from our stdio and lock
    # A daemon that kept our stdout would make callers that read it (pytest, CI) wait forever.
    "$@" </dev/null >>"$LOG_DIR/daemons-start.log" 2>&1 9>&-
}

start_munge() {
    if alive "$MUNGE_PID"; then return 0; fi
    mkdir -p "$MUNGE_RUN" /var/log/munge /var/lib/munge
    chown munge:munge "$MUNGE_RUN" /var/log/munge /var/lib/munge
    chmod 0755 "$MUNGE_RUN"
    if [ ! -s /etc/munge/munge.key ]; then
        mungekey --create --keyfile=/etc/munge/munge.key
        chown munge:munge /etc/munge/munge.key
        chmod 0400 /etc/munge/munge.key
    fi
    daemon runuser -u munge -- munged --force
}

wait_for() {  # wait_for WHAT COMMAND...: retry COMMAND for up to WAIT_S seconds
    local what=$1 deadline=$((SECONDS + WAIT_S))
    shift
    until "$@" >/dev/null 2>&1; do
        [ "$SECONDS" -lt "$deadline" ] || die "timed out after ${WAIT_S} s waiting for $what"
        sleep 0.5
    done
}

munge_works() { munge -n | unmunge; }
node_ready() {
    local state
    state=$(sinfo --noheader --format=%T 2>/dev/null | head -n 1)
    [ "$state" = idle ] || [ "$state" = mixed ] || [ "$state" = allocated ]
}

start() {
    need_root
    install_packages
    exec 9>"$LOCK"
    flock 9  # two callers at once (parallel test processes) start the daemons once
    write_config
    start_munge
    wait_for "munge (munge -n | unmunge)" munge_works
    alive "$CTLD_PID" || daemon slurmctld
    wait_for "slurmctld (scontrol ping)" scontrol ping
    alive "$SLURMD_PID" || daemon slurmd
    wait_for "the node to be idle (sinfo)" node_ready
    say "running: $(sinfo --noheader --format='partition %P, node %N, %c CPUs, %m MB, %T')"
}

stop_one() {  # stop_one NAME PIDFILE
    local pid
    if ! alive "$2"; then
        rm -f "$2"
        return 0
    fi
    pid=$(cat "$2")
    kill "$pid"
    for _ in $(seq 1 100); do
        kill -0 "$pid" 2>/dev/null || { rm -f "$2"; say "stopped $1"; return 0; }
        sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$2"
    say "killed $1 (it did not stop within 10 s)"
}

stop() {
    need_root
    exec 9>"$LOCK"
    flock 9
    stop_one slurmd "$SLURMD_PID"
    stop_one slurmctld "$CTLD_PID"
    stop_one munged "$MUNGE_PID"
}

status() {
    local ok=0 name file
    for name in munged slurmctld slurmd; do
        case $name in
            munged) file=$MUNGE_PID ;;
            slurmctld) file=$CTLD_PID ;;
            slurmd) file=$SLURMD_PID ;;
        esac
        if alive "$file"; then say "$name runs (pid $(cat "$file"))"; else say "$name stopped"; ok=1; fi
    done
    if [ "$ok" -eq 0 ] && scontrol ping >/dev/null 2>&1 && node_ready; then
        say "cluster answers: $(sinfo --noheader --format='node %N %T')"
        return 0
    fi
    return 1
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) status ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
