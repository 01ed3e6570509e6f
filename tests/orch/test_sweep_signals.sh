#!/usr/bin/env bash
# SIGINT/SIGTERM: stop launching, forward the signal so children checkpoint (exit 75), record, exit 75;
# `sweep resume` continues from the checkpoints. A second `sweep run` on a database being run refuses with
# the owner's pid and host; a dead owner (kill -9) is taken over without any manual unlock.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >c.yaml <<'Y'
campaign: sig
scene: incline
params: {H: 10, fake-sleep: 4.0, fake-steps: 10}
axes:
  theta: [22, 23, 24, 25]
Y
running() { [ "$(q "SELECT count(*) FROM attempts WHERE state = 'running'" 2>/dev/null)" = "$1" ]; }
for sig in INT TERM; do
    rm -rf campaign.db* campaign.runs
    "$SWEEP" run c.yaml -j 2 >run.out 2>run.err &
    pid=$!
    wait_for running 2
    # both children past their first step (a checkpoint each: their signal handlers are in place), with
    # 3.6 s of their 4 left: the signal cannot miss a job on a fast host or a loaded one
    wait_for bash -c '[ "$(ls campaign.runs/*/checkpoint.h5 2>/dev/null | wc -l)" = 2 ]'
    kill -$sig $pid
    wait $pid; rc=$?
    check "SIG$sig: sweep exits 75" [ $rc -eq 75 ]
    check "SIG$sig: both running children were stopped with exit 75 and recorded 'interrupted'" \
        [ "$(q "SELECT count(*) FROM attempts WHERE state = 'interrupted' AND exit_code = 75")" = 2 ]
    check "SIG$sig: their jobs are pending again, no failure counted" \
        [ "$(q "SELECT count(*) FROM jobs WHERE state = 'pending' AND failures = 0")" = 4 ]
    check "SIG$sig: nothing else was launched" [ "$(q "SELECT count(*) FROM attempts")" = 2 ]
    check "SIG$sig: checkpoints were written" [ "$(ls campaign.runs/*/checkpoint.h5 | wc -l)" = 2 ]
    check "SIG$sig: the lease is released" [ "$(q "SELECT count(*) FROM lease")|$(q "SELECT stop_reason FROM runners")" = "0|interrupted" ]
    check "SIG$sig: no dem left running" [ "$(pgrep -f "fake-dem.sh incline --out $SCRATCH" | wc -l)" = 0 ]
done
check "the interruption is explained" grep -q "interrupted: \`sweep resume --db campaign.db\` continues" run.out

# a deadline without SLURM (an interactive allocation, a reclaimed instance): `timeout -s TERM` is the same
# clean stop (docs/orchestrator.md, Interruptions); jobs of 20 s, so that the deadline finds them running
sed 's/fake-sleep: 4.0/fake-sleep: 20/' c.yaml >slow.yaml
timeout -s TERM 3 "$SWEEP" run slow.yaml --db slow.db -j 2 >slow.out 2>slow.err; rc=$?
check "timeout -s TERM: timeout exits 124 (sweep stopped by it)" [ $rc -eq 124 ]
check "timeout -s TERM: both running children stopped at a checkpoint, recorded 'interrupted'" \
    [ "$(DB=slow.db q "SELECT count(*) FROM attempts WHERE state = 'interrupted' AND exit_code = 75")" = 2 ]
check "timeout -s TERM: the lease is released" [ "$(DB=slow.db q "SELECT count(*) FROM lease")" = 0 ]

# resume: the two interrupted jobs continue from their checkpoints; nothing runs twice
"$SWEEP" resume -j 2 >resume.out 2>&1; rc=$?
check "resume exits 0" [ $rc -eq 0 ]
check "resume: all 4 done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 4 ]
check "resume: the 2 interrupted jobs resumed from their checkpoints" \
    [ "$(q "SELECT count(*) FROM attempts WHERE attempt_no = 2 AND resumed = 1 AND state = 'done'")" = 2 ]
check "resume: every job completed exactly once" [ "$(cat campaign.runs/*/fake-completions | wc -l)" = 4 ]

# a second runner refuses while the first lives; a dead first runner is taken over
rm -rf campaign.db* campaign.runs
sed 's/fake-sleep: 4.0/fake-sleep: 3.0/' c.yaml >quick.yaml # the first job's 3 s outlast the refusals and the kill
"$SWEEP" run quick.yaml -j 1 >first.out 2>&1 &
pid=$!
wait_for running 1
"$SWEEP" run quick.yaml -j 1 >second.out 2>second.err; rc=$?
check "second run refuses (exit 4)" [ $rc -eq 4 ]
check "the refusal names the owner's pid and host" grep -q "is being run by pid $pid on host $(hostname)" second.err
"$SWEEP" resume >third.out 2>third.err; rc=$?
check "resume refuses too" [ $rc -eq 4 ]
check "the refusals registered no runner and left the lease alone" \
    [ "$(q "SELECT count(*) FROM runners")|$(q "SELECT r.pid FROM lease l JOIN runners r ON r.id = l.runner_id")" = "1|$pid" ]
{ kill -KILL $pid; wait $pid; } 2>/dev/null
"$SWEEP" status >status.txt
check "status sees that the runner is gone" grep -q "runner: none alive (pid $pid" status.txt
"$SWEEP" resume -j 2 >takeover.out 2>takeover.err; rc=$?
check "a dead owner is taken over without unlocking (exit $rc)" [ $rc -eq 0 ]
check "the takeover is reported" grep -q "the previous runner (pid $pid on $(hostname)" takeover.err
check "the dead runner is marked dead" [ "$(q "SELECT stop_reason FROM runners WHERE pid = $pid")" = dead ]
check "the orphaned child was adopted, not rerun" [ "$(q "SELECT count(*) FROM attempts")|$(cat campaign.runs/*/fake-runs | wc -l)" = "4|4" ]
check "all done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 4 ]
finish
