#!/usr/bin/env bash
# start-cluster.sh DIR: a private one-node SLURM cluster for tests/orch/test_slurm.sh, everything under DIR
# (config, state, spool, logs), run as root without systemd. Authentication is auth/none (no munged: the
# cluster is reachable only from this machine, for the length of one test). Ports: the first free pair
# from 17817. Prints `export SLURM_CONF=DIR/slurm.conf` on stdout; the daemons' pids go to DIR/pids, and
# every daemon (and so every job step) carries COHESIM_TEST_SLURM=DIR in its environment, which is how
# stop-cluster.sh recognises what it may kill.
set -euo pipefail
D=$1
say() { echo "start-cluster: $*" >&2; }
[ "$(id -u)" = 0 ] || { say "needs root (SlurmUser=root)"; exit 1; }
PATH=$PATH:/usr/sbin:/sbin
mkdir -p "$D"
D=$(cd "$D" && pwd -P)
[ ${#D} -lt 80 ] || { say "$D: too long for the daemons' sockets"; exit 1; }
mkdir -p "$D/state" "$D/spool" "$D/log" "$D/run"
chmod 755 "$D"
: >"$D/pids"
in_use() { # port: listening on TCP (from /proc, no ss needed)
    local h; h=$(printf ':%04X' "$1")
    awk -v h="$h" 'NR > 1 && substr($2, length($2) - 4) == h { f = 1 } END { exit !f }' /proc/net/tcp /proc/net/tcp6 2>/dev/null
}
p=17817
while in_use "$p" || in_use $((p + 1)); do p=$((p + 2)); done
hw=$(slurmd -C | head -n 1 | tr ' ' '\n' | grep -E '^(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore|RealMemory)=' | tr '\n' ' ')
cat >"$D/slurm.conf" <<CONF
ClusterName=cohesimtest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
SlurmctldPort=$p
SlurmdPort=$((p + 1))
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$D/jobcomp.log
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MailProg=/bin/true
ReturnToService=2
MinJobAge=${TEST_SLURM_MINJOBAGE:-300}
KillWait=5
InactiveLimit=0
NodeName=localhost NodeAddr=127.0.0.1 ${hw}State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$D/slurm.conf
for d in slurmctld slurmd; do
    args=(-D)
    [ $d = slurmd ] && args+=(-N localhost)
    env COHESIM_TEST_SLURM="$D" setsid "$d" "${args[@]}" </dev/null >"$D/log/$d.out" 2>&1 &
    echo "$d $!" >>"$D/pids"
done
for _ in $(seq 1 150); do
    [ "$(sinfo -h -n localhost -o %T 2>/dev/null)" = idle ] && { echo "export SLURM_CONF=$D/slurm.conf"; exit 0; }
    sleep 0.2
done
say "the node did not become idle in 30 s:"
tail -n 20 "$D"/log/*.log >&2 || true
exit 1
