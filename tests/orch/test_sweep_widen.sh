#!/usr/bin/env bash
# The tail of a sweep: when one job is left running and cores idle, sweep stops it at a checkpoint and
# resumes it on all the cores (runner.c, widen_tail). The stop is an interruption that does not count as a
# failure, the resume continues from the checkpoint, and the results are those of an uninterrupted run (the
# fake solver's results are a function of the parameters). --no-widen and run.threads keep the count.
# SWEEP_WIDEN_MIN_S=1 stands in for the 60 s a job must have run before it is widened.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cores=$("$SWEEP" cores | head -1)
if [ "$cores" -lt 2 ]; then
    skip "$cores core(s) visible: nothing to widen onto"
    finish
    exit 0
fi
export SWEEP_WIDEN_MIN_S=1
# a short job and a long one (40 steps of 0.1 s); -j 2 on $cores cores: one thread each at first
cat >c.yaml <<'Y'
campaign: widen
scene: incline
params: {theta: 24, H: 10, fake-steps: 40}
axes:
  fake-sleep: [0.3, 4]
Y
"$SWEEP" run c.yaml --db w.db -j 2 >w.out 2>&1; rc=$?
DB=w.db
long="(SELECT id FROM jobs WHERE params LIKE '%\"fake-sleep\":4%')"
check "widen: the sweep exits 0" [ $rc -eq 0 ]
check "widen: both jobs done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 2 ]
check "widen: the short job ran once, on one thread" \
    [ "$(q "SELECT count(*) || ' ' || max(command_line LIKE '% --threads 1') FROM attempts WHERE job_id != $long")" = "1 1" ]
check "widen: the long job ran twice" [ "$(q "SELECT attempts || ' ' || failures FROM jobs WHERE id = $long")" = "2 0" ]
check "widen: its first attempt, on 1 thread, was interrupted (not counted) to widen" \
    [ "$(q "SELECT state || ' ' || exit_code || ' ' || (command_line LIKE '% --threads 1') FROM attempts WHERE job_id = $long AND attempt_no = 1")" = "interrupted 75 1" ]
check "widen: the message says why" has "to resume on the idle cores" \
    q "SELECT reason FROM attempts WHERE job_id = $long AND attempt_no = 1"
check "widen: the second resumed from the checkpoint on $cores threads" \
    [ "$(q "SELECT state || ' ' || resumed || ' ' || (command_line LIKE '% resume %--threads $cores') FROM attempts WHERE job_id = $long AND attempt_no = 2")" = "done 1 1" ]
rd=$(q "SELECT run_dir FROM jobs WHERE id = $long")
first=$(sed -n 's/^resume step //p' "w.runs/${rd##*/}/fake-runs")
check "widen: it continued where it stopped (step $first of 40, after the short job ended)" \
    [ "${first:-0}" -gt 0 -a "${first:-0}" -lt 40 ]
check "widen: the log line names it" has "the last job, on 1 of $cores cores" cat w.out
reference_run "w.runs/${rd##*/}" ref
check "widen: its results are those of an uninterrupted run" \
    [ "$(grep -v -E '^(wall_s|particle_steps_per_s):' "w.runs/${rd##*/}/summary.yaml" | md5sum)" = "$(grep -v -E '^(wall_s|particle_steps_per_s):' ref/summary.yaml | md5sum)" ]

# --no-widen: the long job keeps its one thread to the end
"$SWEEP" run c.yaml --db n.db -j 2 --no-widen >n.out 2>&1; rc=$?
DB=n.db
check "--no-widen: exits 0, both done" [ "$rc $(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = "0 2" ]
check "--no-widen: the long job ran once, on one thread" \
    [ "$(q "SELECT count(*) || ' ' || max(command_line LIKE '% --threads 1') FROM attempts WHERE job_id = $long")" = "1 1" ]

# run.threads: a count the campaign fixed is never changed
sed 's/^params:/run: {threads: 1}\nparams:/' c.yaml >t.yaml
"$SWEEP" run t.yaml --db t.db -j 2 >t.out 2>&1; rc=$?
DB=t.db
check "run.threads: exits 0, the long job ran once on its 1 thread" \
    [ "$rc $(q "SELECT count(*) || ' ' || max(command_line LIKE '% --threads 1') FROM attempts WHERE job_id = $long")" = "0 1 1" ]
finish
