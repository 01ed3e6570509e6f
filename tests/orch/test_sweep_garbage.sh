#!/usr/bin/env bash
# Runs that exit 0 but leave garbage (tests/orch/fake-dem.sh garbage-* modes): a truncated or empty
# summary.yaml, NaN or infinity where a number must be finite, a string where a count must be, a flag of 2,
# a required key missing, the summary of another scene, a result.h5 that is not HDF5. Each must be
# detected: the attempt is a counted failure (state 'crashed', exit code 0, the reason names the file and
# what is wrong), dem is run again (a retry resumes from the checkpoint; the rejected summary is kept as
# .sweep/attempt-ID.rejected-summary.yaml) until max_attempts is used up, and nothing of the run reaches
# results, result_scalars, job_profiles or the job_results view. A run that writes garbage once is done on
# its retry with the numbers of an uninterrupted run; a garbage summary found in a run directory before
# the run (the claim path) is set aside the same way instead of being ingested or claimed forever.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >g.yaml <<'Y'
campaign: garbage
scene: incline
params: {theta: 24, H: 10, fake-steps: 2}
axes:
  fake-mode: [ok, garbage-truncated, garbage-empty, garbage-nan, garbage-inf, garbage-type, garbage-flag,
              garbage-missing, garbage-scene, garbage-h5, garbage-once]
run: {max_attempts: 3}
Y
t0=$SECONDS
timeout 120 "$SWEEP" run g.yaml -j 2 >g.out 2>&1; rc=$?
check "the sweep ends (no job claimed forever) with exit 1 for the failed jobs (exit $rc, $((SECONDS - t0)) s)" [ $rc -eq 1 ]
jid() { q "SELECT id FROM jobs WHERE params LIKE '%\"fake-mode\":\"$1\"%'"; }
job() { q "SELECT $2 FROM jobs WHERE id = $(jid "$1")"; }

# mode | what the reason must say (a grep -E pattern)
while IFS='|' read -r mode why; do
    [ -n "$mode" ] || continue
    id=$(jid "$mode")
    rd=$(job "$mode" run_dir)
    check "$mode: failed after max_attempts = 3 counted attempts" [ "$(job "$mode" "state || ' ' || attempts || ' ' || failures")" = "failed 3 3" ]
    check "$mode: every attempt is a counted failure after exit 0" \
        [ "$(q "SELECT group_concat(state || ':' || exit_code, ' ') FROM attempts WHERE job_id = $id ORDER BY attempt_no")" = "crashed:0 crashed:0 crashed:0" ]
    reasons=$(q "SELECT reason FROM attempts WHERE job_id = $id")
    bad=$(($(printf '%s\n' "$reasons" | grep -cvE "^exit 0 but $PWD/$rd/(summary.yaml|result.h5)") + $(printf '%s\n' "$reasons" | grep -cvE "$why")))
    check "$mode: each attempt's reason names the file and says /$why/ ($(printf '%s\n' "$reasons" | head -1))" [ "$bad" -eq 0 ]
    check "$mode: the job's message says it gave up, with the reason" has "gave up after 3 failed attempt(s): exit 0 but" job "$mode" message
    check "$mode: dem ran for every attempt, the retries from the checkpoint" \
        [ "$(tr '\n' ';' <"$rd/fake-runs")" = "fresh threads=1 omp=1;resume step 2;resume step 2;" ]
    n=0 c=0
    for a in $(q "SELECT id FROM attempts WHERE job_id = $id"); do
        n=$((n + 1))
        [ -f "$rd/.sweep/attempt-$a.rejected-summary.yaml" ] && c=$((c + 1))
    done
    check "$mode: each rejected summary is kept as evidence ($c of $n)" [ "$c/$n" = 3/3 ]
    check "$mode: no summary.yaml left to pass for a finished run" [ ! -e "$rd/summary.yaml" ]
    check "$mode: nothing in results, result_scalars, job_profiles, job_results" \
        [ "$(q "SELECT (SELECT count(*) FROM results WHERE job_id = $id) + (SELECT count(*) FROM result_scalars WHERE job_id = $id) + (SELECT count(*) FROM job_profiles WHERE job_id = $id) + (SELECT count(*) FROM job_results WHERE job_id = $id)")" = 0 ]
    check "$mode: listed in job_failures with the reason" [ "$(q "SELECT count(*) FROM job_failures WHERE job_id = $id AND reason LIKE 'exit 0 but %'")" = 1 ]
done <<'T'
garbage-truncated|malformed YAML|lacks the key
garbage-empty|is not a flat key: value mapping
garbage-nan|sim_time = \.nan is not finite
garbage-inf|v_s = \.inf is infinite
garbage-type|n_grains = many is not a whole number >= 0
garbage-flag|steady = 2 is not a flag \(0 or 1\)
garbage-missing|lacks the key v_s, which every incline summary holds
garbage-scene|is the summary of a collision run, but the job's scene is incline
garbage-h5|result.h5 is not a readable HDF5 file
T

check "ok: done in one attempt" [ "$(job ok "state || ' ' || attempts || ' ' || failures")" = "done 1 0" ]
check "garbage-once: done on its retry, one counted failure" [ "$(job garbage-once "state || ' ' || attempts || ' ' || failures")" = "done 2 1" ]
id=$(jid garbage-once)
rd=$(job garbage-once run_dir)
check "garbage-once: attempt 1 refused as another scene's summary, attempt 2 done" \
    [ "$(q "SELECT group_concat(state, ' ') FROM attempts WHERE job_id = $id ORDER BY attempt_no")|$(q "SELECT count(*) FROM attempts WHERE job_id = $id AND attempt_no = 1 AND reason LIKE '%is the summary of a collision run%'")" = "crashed done|1" ]
reference_run "$rd" ref-once
check "garbage-once: the ingested v_s and scene are those of an uninterrupted run" \
    [ "$(q "SELECT v_s || ' ' || scene FROM results WHERE job_id = $id")" = "$(sed -n 's/^v_s: //p' ref-once/summary.yaml) incline" ]
check "garbage-once: result_scalars hold the good summary, not the rejected one" \
    [ "$(q "SELECT value FROM result_scalars WHERE job_id = $id AND key = 'scene'")|$(q "SELECT count(*) FROM result_scalars WHERE job_id = $id AND key = 'restitution'")" = "incline|0" ]
check "only ok and garbage-once reached job_results" [ "$(q "SELECT count(*) FROM job_results")|$(q "SELECT count(*) FROM results")" = "2|2" ]

# the claim path: a garbage summary already in the run directory of a pending job
cat >pre.yaml <<'Y'
campaign: pre
scene: incline
params: {theta: 23, H: 10, fake-steps: 2}
run: {max_attempts: 2}
Y
"$SWEEP" add pre.yaml >pre-add.out 2>&1
pid=$(q "SELECT id FROM jobs WHERE theta = 23")
prd=$(q "SELECT run_dir FROM jobs WHERE id = $pid")
mkdir -p "$prd"
printf 'scene: collision\nmodel: hooke_jkr\nn_grains: 2\nsteps: 5\nsim_time: 0.1\nwall_s: 0.1\nparticle_steps_per_s: 100\ndem_version: "x"\nrestitution: 0.5\ncontact_time: 0.01\nmax_overlap: 0.001\nstuck: 0\n' >"$prd/summary.yaml"
timeout 60 "$SWEEP" run pre.yaml >pre.out 2>&1; rc=$?
check "claim path: the run ends, exit 0 ($rc)" [ $rc -eq 0 ]
check "claim path: the found summary is a counted failure, then dem runs and the job is done" \
    [ "$(q "SELECT group_concat(state, ' ') FROM attempts WHERE job_id = $pid ORDER BY attempt_no")|$(q "SELECT state || ' ' || failures FROM jobs WHERE id = $pid")" = "crashed done|done 1" ]
check "claim path: the reason says where it was found and why it was refused" \
    [ "$(q "SELECT count(*) FROM attempts WHERE job_id = $pid AND attempt_no = 1 AND reason LIKE 'found in its run directory, but %is the summary of a collision run, but the job''s scene is incline'")" = 1 ]
a1=$(q "SELECT id FROM attempts WHERE job_id = $pid AND attempt_no = 1")
check "claim path: the found summary is kept aside" grep -q "^scene: collision" "$prd/.sweep/attempt-$a1.rejected-summary.yaml"
check "claim path: the results are dem's, not the found ones" [ "$(q "SELECT scene FROM results WHERE job_id = $pid")|$(grep -c "^fresh" "$prd/fake-runs")" = "incline|1" ]
finish
