# shellcheck shell=bash
# A one-node Slurm on this machine, without systemd, for scripts/test-slurm.sh and
# scripts/bench-farm.sh (source it). slurm_start DIR installs what is missing (Debian's slurm-wlm and
# munge; root), starts munged as the munge user and slurmctld and slurmd as root, all with their
# sockets, pid files, logs and state under DIR, and waits for the node to be idle. slurm_stop stops
# exactly those three daemons, by the pids in their pid files, and cancels the jobs they ran.
#
# Ports 16817/16818 (not Slurm's defaults), so that a system Slurm, if any, is left alone.
# cred_expire=10: a requeued job waits this long before it is eligible again (120 s by default; the
# node refuses it sooner, "Job credential revoked"), so that the tests' requeues take seconds.

slurm_need() {
    if [ "$(id -u)" != 0 ]; then
        echo "slurm-local: must run as root (it starts munged, slurmctld and slurmd)" >&2
        return 1
    fi
    if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
        echo "slurm-local: installing slurm-wlm and munge" >&2
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > "$SLURM_DIR/apt.log" 2>&1 ||
            { apt-get update -q > /dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > "$SLURM_DIR/apt.log" 2>&1; } ||
            { echo "slurm-local: apt-get install slurm-wlm munge failed (see $SLURM_DIR/apt.log)" >&2; return 1; }
    fi
}

slurm_start() {
    SLURM_DIR=$1
    mkdir -p "$SLURM_DIR"/{munge,state,spool}
    chmod 755 "$SLURM_DIR"
    slurm_need || return 1

    # munged: its own key, socket, pid and log under DIR, owned by the munge user
    chown munge:munge "$SLURM_DIR/munge"
    chmod 755 "$SLURM_DIR/munge"  # munged wants its socket folder searchable by all
    runuser -u munge -- mungekey --create --keyfile="$SLURM_DIR/munge/munge.key" --force > /dev/null ||
        { echo "slurm-local: mungekey failed" >&2; return 1; }
    runuser -u munge -- munged --key-file="$SLURM_DIR/munge/munge.key" --socket="$SLURM_DIR/munge/munge.socket" \
        --pid-file="$SLURM_DIR/munge/munged.pid" --log-file="$SLURM_DIR/munge/munged.log" --seed-file="$SLURM_DIR/munge/munged.seed" ||
        { echo "slurm-local: munged did not start (see $SLURM_DIR/munge/munged.log)" >&2; return 1; }

    # slurm.conf: this machine's CPUs and memory as slurmd measures them, one node named localhost
    local node
    node=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]*/NodeName=localhost/')
    export SLURM_CONF="$SLURM_DIR/slurm.conf"
    cat > "$SLURM_CONF" <<CONF
ClusterName=keyray
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SLURM_DIR/munge/munge.socket,cred_expire=10
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
JobRequeue=1
KillWait=5
MinJobAge=600
SchedulerParameters=defer_batch=0
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/slurmctld.log
SlurmdLogFile=$SLURM_DIR/slurmd.log
$node State=UNKNOWN
PartitionName=main Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    slurmctld -f "$SLURM_CONF" -i || { echo "slurm-local: slurmctld did not start (see $SLURM_DIR/slurmctld.log)" >&2; return 1; }
    slurmd -f "$SLURM_CONF" -N localhost || { echo "slurm-local: slurmd did not start (see $SLURM_DIR/slurmd.log)" >&2; return 1; }

    for _ in $(seq 1 60); do
        if [ "$(sinfo -h -N -o %t 2> /dev/null)" = idle ]; then return 0; fi
        sleep 0.5
    done
    echo "slurm-local: the node did not become idle in 30 s: $(sinfo -N 2>&1 | tail -1)" >&2
    return 1
}

# Stops the daemon whose pid is in file $1 (if it is running), waiting up to 10 s for it to end
slurm_stop_pid() {
    local pid
    [ -f "$1" ] || return 0
    pid=$(cat "$1")
    [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null || return 0
    kill "$pid"
    for _ in $(seq 1 40); do
        kill -0 "$pid" 2> /dev/null || return 0
        sleep 0.25
    done
    kill -9 "$pid" 2> /dev/null
}

slurm_stop() {
    [ -n "${SLURM_DIR:-}" ] || return 0
    if [ -f "$SLURM_DIR/slurmctld.pid" ]; then
        scancel --full --quiet --user=root 2> /dev/null
        # Wait (bounded) for the jobs' steps to end before their slurmd goes
        for _ in $(seq 1 40); do
            [ -z "$(squeue -h -t R,CG 2> /dev/null)" ] && break
            sleep 0.25
        done
    fi
    slurm_stop_pid "$SLURM_DIR/slurmd.pid"
    slurm_stop_pid "$SLURM_DIR/slurmctld.pid"
    slurm_stop_pid "$SLURM_DIR/munge/munged.pid"
}
