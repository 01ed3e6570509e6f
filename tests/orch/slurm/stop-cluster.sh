#!/usr/bin/env bash
# stop-cluster.sh DIR: stop a cluster of start-cluster.sh: scancel its jobs, stop its daemons (the pids it
# recorded), then kill any process still carrying its marker COHESIM_TEST_SLURM=DIR (a job step that
# outlived its daemons) and that process's group. Signals go only to pids whose environment has the marker.
set -uo pipefail
D=$1
[ -f "$D/pids" ] || exit 0
PATH=$PATH:/usr/sbin:/sbin
export SLURM_CONF=$D/slurm.conf
mark="COHESIM_TEST_SLURM=$D"
ours() { { tr '\0' '\n' <"/proc/$1/environ"; } 2>/dev/null | grep -qxF "$mark"; }
ids=$(timeout 10 squeue -h -o %F 2>/dev/null | sort -u)
[ -n "$ids" ] && timeout 10 scancel $ids 2>/dev/null
for _ in $(seq 1 40); do [ -z "$(timeout 5 squeue -h 2>/dev/null)" ] && break; sleep 0.25; done
while read -r name pid; do
    ours "$pid" && kill -TERM "$pid" 2>/dev/null
done <"$D/pids"
for _ in $(seq 1 50); do
    alive=0
    while read -r name pid; do ours "$pid" && alive=1; done <"$D/pids"
    [ $alive = 0 ] && break
    sleep 0.1
done
while read -r name pid; do ours "$pid" && kill -KILL "$pid" 2>/dev/null; done <"$D/pids"
for p in /proc/[0-9]*; do
    p=${p#/proc/}
    [ "$p" = $$ ] && continue
    ours "$p" && kill -KILL "$p" 2>/dev/null
done
rm -f "$D/pids"
exit 0
