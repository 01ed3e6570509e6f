#!/usr/bin/env bash
# A full disk mid-sweep (a small tmpfs holds the database and the run directories): sweep keeps its children,
# cannot record, gives up cleanly once nothing runs (exit 3); after space is freed, `sweep resume` finishes
# everything, no job is counted as failed because of the disk, and the database is intact.
# Needs permission to mount a tmpfs (root in most containers); skipped otherwise.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

mkdir disk
if ! mount -t tmpfs -o size=3m tmpfs disk 2>/dev/null; then
    echo "cannot mount a tmpfs here (not root?): full-disk test skipped"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi
trap 'kill_run_groups "$SCRATCH"/disk/*.runs; cd /; umount "$SCRATCH/disk" 2>/dev/null; cleanup_scratch' EXIT
cd disk || exit 1
cat >c.yaml <<'Y'
campaign: disk
scene: incline
params: {H: 10, fake-sleep: 0.8, fake-steps: 4}
axes:
  theta: [22, 23, 24, 25, 26, 27]
run: {max_attempts: 5}
Y
running() { [ "$(q "SELECT count(*) FROM attempts WHERE state = 'running'" 2>/dev/null)" = 2 ]; }
SWEEP_DB_GIVEUP_S=2 "$SWEEP" run c.yaml -j 2 >run.out 2>run.err &
pid=$!
wait_for running
dd if=/dev/zero of=fill bs=64k >/dev/null 2>&1   # until the disk is full
wait $pid; rc=$?
# whichever write fails first decides: the database (exit 3, after SWEEP_DB_GIVEUP_S with nothing running) or
# a new run directory (exit 1: launching stops at once); both end cleanly and say why
check "a full disk ends the run cleanly (exit $rc: 3 database, 1 run directory)" [ $rc -eq 3 -o $rc -eq 1 ]
check "it said the disk is full" grep -Eq "disk full|No space left on device" run.err
stopped_ok=0
if grep -q "giving up: the database stayed unwritable" run.err || grep -q "stopped launching: cannot create run directory" run.err; then
    stopped_ok=1
fi
check "it said why it stopped" [ $stopped_ok = 1 ]
rm -f fill
"$SWEEP" resume -j 2 >resume.out 2>resume.err; rc=$?
check "after freeing space, resume finishes (exit $rc)" [ $rc -eq 0 ]
check "all 6 jobs done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 6 ]
check "the database is intact" [ "$(q "PRAGMA integrity_check")" = ok ]
check "every done job has its results" [ "$(q "SELECT count(*) FROM job_results")" = 6 ]
echo "attempts: $(q "SELECT group_concat(state || '=' || n, ' ') FROM (SELECT state, count(*) n FROM attempts GROUP BY state)")"
finish
