#!/usr/bin/env bash
# Children that crash, hang past their limit, or exit 2/3/75, and runs without a summary: each is classified
# as DESIGN.md says (2 and 3: failed, no retry; 75: resumable; crash/signal: retried from the checkpoint up to
# max_attempts; over the wall-clock limit: TERM, then KILL after the grace time).
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >modes.yaml <<'Y'
campaign: modes
scene: incline
params: {theta: 24, H: 10, fake-sleep: 0.1, fake-steps: 2}
axes:
  fake-mode: [ok, crash, crash-once, instability, badinput, exit75-once, nosummary]
run: {max_attempts: 2}
Y
"$SWEEP" run modes.yaml -j 2 >modes.out 2>&1; rc=$?
check "a sweep with failed jobs exits 1" [ $rc -eq 1 ]
job() { q "SELECT $2 FROM jobs WHERE params LIKE '%\"fake-mode\":\"$1\"%'"; }
att() { q "SELECT $3 FROM attempts WHERE attempt_no = $2 AND job_id = (SELECT id FROM jobs WHERE params LIKE '%\"fake-mode\":\"$1\"%')"; }
check "ok: done in one attempt" [ "$(job ok "state || ' ' || attempts")" = "done 1" ]
check "crash: failed after max_attempts=2 tries" [ "$(job crash "state || ' ' || attempts || ' ' || failures")" = "failed 2 2" ]
check "crash: attempts are 'crashed' with SIGSEGV recorded" [ "$(att crash 1 "state || ' ' || term_signal")" = "crashed 11" ]
check "crash: the retry resumed from the checkpoint" [ "$(att crash 2 resumed)" = 1 ]
t1=$(att crash 1 command_line | sed -n 's/.* --threads \([0-9]*\).*/\1/p')
check "crash: the resume runs on this attempt's thread count (dem resume DIR --threads $t1)" \
    [ -n "$t1" ] && [[ "$(att crash 2 command_line)" == *" resume "*" --threads $t1" ]]
check "crash: the message says why" has "gave up after 2 failed attempt(s): crashed: signal 11" job crash message
check "crash: stderr tail kept" has "dem: about to crash at step 1" att crash 2 stderr_tail
check "crash-once: done on the second attempt" [ "$(job crash-once "state || ' ' || attempts")" = "done 2" ]
rd=$(job crash-once run_dir)
check "crash-once: the second run continued from the step-1 checkpoint" [ "$(tr '\n' ';' <"$rd/fake-runs")" = "fresh threads=1 omp=1;resume step 1;" ]
reference_run "$rd" ref-crash-once
check "crash-once: its summary equals an uninterrupted run's" \
    [ "$(grep -v -e wall_s -e particle_steps "$rd/summary.yaml")" = "$(grep -v -e wall_s -e particle_steps ref-crash-once/summary.yaml)" ]
check "crash-once: the ingested v_s is the uninterrupted one" [ "$(job crash-once "(SELECT v_s FROM results WHERE job_id = jobs.id)")" = "$(sed -n 's/^v_s: //p' ref-crash-once/summary.yaml)" ]
check "instability (exit 3): failed at once, with the message" \
    [ "$(job instability "state || ' ' || attempts")" = "failed 1" ]
check "instability message names the cause" has "numerical instability (exit 3): dem: numerical instability: NaN" job instability message
check "bad input (exit 2): failed, no retry" [ "$(job badinput "state || ' ' || attempts || ' ' || message")" = "failed 1 bad input (exit 2): dem: --fake-mode = badinput: rejected on purpose (allowed: anything else)" ]
check "exit 75 (preempted): resumed and done" [ "$(job exit75-once "state || ' ' || attempts")" = "done 2" ]
check "exit 75: first attempt 'stopped' with code 75, second resumed" \
    [ "$(att exit75-once 1 "state || ' ' || exit_code")|$(att exit75-once 2 resumed)" = "stopped 75|1" ]
check "exit 0 without summary.yaml is not success" [ "$(job nosummary "state || ' ' || attempts")" = "failed 2" ]
check "failed jobs in the job_failures view" [ "$(q "SELECT count(*) FROM job_failures")" = 4 ]
check "sweep status -v lists failures" bash -c "'$SWEEP' status -v | grep -q 'gave up after 2'"

# hang past the wall-clock limit: TERM is ignored, KILL after the grace time, counted as a timeout
cat >hang.yaml <<'Y'
campaign: hang
scene: incline
params: {theta: 23, H: 10, fake-sleep: 0.2, fake-steps: 2}
axes:
  fake-mode: [hang, hang-once]
run: {max_attempts: 2, time_limit: 1, grace: 0.5}
Y
t0=$SECONDS
"$SWEEP" run hang.yaml -j 2 >hang.out 2>&1; rc=$?
check "hang: sweep finishes (exit 1) instead of waiting forever" [ $rc -eq 1 ]
el=$((SECONDS - t0))
check "hang: took about 2 x (limit + grace), not forever ($el s)" [ $el -le 20 ]
check "hang: failed after 2 timeouts, killed by SIGKILL" [ "$(job hang "state || ' ' || attempts")|$(att hang 1 "state || ' ' || term_signal")" = "failed 2|timeout 9" ]
check "hang: the message says it passed its limit" has "passed its wall-clock limit of 1 s" job hang message
check "hang-once: timed out once, then resumed and done" [ "$(job hang-once "state || ' ' || attempts")|$(att hang-once 2 resumed)" = "done 2|1" ]
alive=0
for l in campaign.runs/*/.sweep/lock; do   # a held lock means a shim or dem still lives in that directory
    flock -n "$l" true || alive=$((alive + 1))
done
check "no process is left behind in any run directory ($alive)" [ $alive -eq 0 ]

# a slow job that honours SIGTERM: each attempt stops at the limit with a checkpoint and the next continues
cat >slow.yaml <<'Y'
campaign: slow
scene: incline
params: {theta: 25, H: 10, fake-sleep: 1.2, fake-steps: 4}
run: {max_attempts: 10, time_limit: 0.8, grace: 5}
Y
"$SWEEP" run slow.yaml -j 1 >slow.out 2>&1; rc=$?
check "slow job finishes through successive checkpoints" [ "$rc|$(q "SELECT state FROM jobs WHERE theta = 25")" = "0|done" ]
n=$(q "SELECT attempts FROM jobs WHERE theta = 25")
check "slow job needed several attempts ($n), each timed out with exit 75 but the last" \
    [ "$(q "SELECT count(*) FROM attempts a JOIN jobs j ON j.id = a.job_id WHERE j.theta = 25 AND a.state = 'timeout' AND a.exit_code = 75")" = $((n - 1)) ]
check "slow job ran to completion exactly once" [ "$(cat "$(q "SELECT run_dir FROM jobs WHERE theta = 25")/fake-completions" | wc -l)" = 1 ]
finish
