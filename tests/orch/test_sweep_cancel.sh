#!/usr/bin/env bash
# sweep cancel (pending jobs, a running job stopped by the live runner, --all) and sweep retry (--cancelled,
# --failed, by hash prefix); the embedded schema equals schema/*.sql.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >c.yaml <<'Y'
campaign: cancel
scene: incline
params: {H: 10, fake-sleep: 4, fake-steps: 20}
axes:
  theta: [22, 23, 24, 25]
Y
"$SWEEP" run c.yaml -j 1 >run.out 2>run.err &
pid=$!
wait_for bash -c "[ \"\$('$SWEEP' query \"SELECT count(*) FROM attempts WHERE state = 'running'\" 2>/dev/null)\" = 1 ]"
# the running job first, while most of its 4 s are left (the runner looks for cancellations about once a
# second), then a pending one
run_id=$(q "SELECT job_id FROM attempts WHERE state = 'running'")
"$SWEEP" cancel "$run_id" >c2.out
check "cancelling a running job defers to the live runner" grep -q "the runner (pid $pid on" c2.out
h3=$(q "SELECT hash FROM jobs WHERE theta = 24")
"$SWEEP" cancel "${h3:0:10}" >c1.out; rc=$?
check "cancel a pending job by hash prefix" [ "$rc|$(q "SELECT state FROM jobs WHERE theta = 24")" = "0|cancelled" ]
wait_for bash -c "[ \"\$('$SWEEP' query \"SELECT state FROM attempts WHERE job_id = $run_id\")\" = cancelled ]"
check "the runner stopped the running job" [ "$(q "SELECT state FROM attempts WHERE job_id = $run_id")|$(q "SELECT state FROM jobs WHERE id = $run_id")" = "cancelled|cancelled" ]
"$SWEEP" cancel --all >c3.out
wait $pid; rc=$?
check "cancel --all ends the run (exit $rc)" [ $rc -eq 0 ]
check "all four cancelled" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'cancelled'")" = 4 ]
check "cancelled jobs keep their attempts" [ "$(q "SELECT count(*) FROM attempts WHERE state = 'cancelled'")" -ge 1 ]
"$SWEEP" retry --cancelled >r1.out
check "retry --cancelled puts them back" grep -q "4 job(s) back to pending; run \`sweep resume\` to run them" r1.out
"$SWEEP" resume -j 2 -q; rc=$?
check "resume after retry: all done (exit $rc)" [ "$rc|$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = "0|4" ]
check "the job cancelled while running resumed from its checkpoint" \
    [ "$(q "SELECT resumed FROM attempts WHERE job_id = $run_id ORDER BY attempt_no DESC LIMIT 1")" = 1 ]

cat >f.yaml <<'Y'
campaign: failing
scene: incline
params: {H: 10, theta: 30, fake-sleep: 0.2, fake-steps: 2, fake-mode: crash-once}
run: {max_attempts: 1}
Y
"$SWEEP" run f.yaml -j 1 -q; rc=$?
check "a job out of attempts fails (exit $rc)" [ "$rc|$(q "SELECT state FROM jobs WHERE theta = 30")" = "1|failed" ]
"$SWEEP" retry --failed >r2.out
check "retry --failed" grep -q "1 job(s) back to pending" r2.out
check "its failure count is reset" [ "$(q "SELECT failures FROM jobs WHERE theta = 30")" = 0 ]
"$SWEEP" resume -q; rc=$?
check "and it completes on resume (exit $rc)" [ "$rc|$(q "SELECT state || ' ' || attempts FROM jobs WHERE theta = 30")" = "0|done 2" ]
"$SWEEP" retry nosuchjob >r3.out
check "retry of an unknown job says so" grep -q "no failed or cancelled job matches nosuchjob" r3.out

"$SWEEP" schema >schema.txt
check "sweep schema prints exactly schema/001-core.sql + 002-results.sql" \
    cmp -s schema.txt <(cat "$COHESIM_ROOT/schema/001-core.sql" "$COHESIM_ROOT/schema/002-results.sql")
"$SWEEP" schema 1 >schema1.txt
check "sweep schema 1" cmp -s schema1.txt "$COHESIM_ROOT/schema/001-core.sql"
finish
