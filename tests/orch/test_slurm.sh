#!/usr/bin/env bash
# test_slurm.sh: the SLURM backend (orchestrator/slurm.c, docs/slurm.md) on a private one-node cluster that
# this test starts under its scratch directory (tests/orch/slurm/start-cluster.sh, as root) and stops at
# exit. Without root or without the SLURM daemons it skips, saying why.
#   A  fake-solver campaign through SLURM with --throttle 1: the same job_results as the local backend,
#      and never more than one task running (from the tasks' own start/end times)
#   B  one real build/dem collision: the same results through both backends
#   C  a task scancel'ed from outside: stopped with a checkpoint, resubmitted as `dem resume`, finished
#   D  a task stopped by the warning signal before its time limit (--time 1): resumed until done
#   E  the orchestrator killed between claim and sbatch, and between sbatch and recording the array id,
#      and with kill -9 mid-campaign: each resume ends with every job done exactly once, no array twice
#   F  sweep cancel --all scancels the running tasks
source "$COHESIM_ROOT/tests/lib.sh"
skip() {
    echo "skip: $*"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
}
PATH=$PATH:/usr/sbin:/sbin
[ "$(id -u)" = 0 ] || skip "the private SLURM cluster needs root (SlurmUser=root)"
for b in sbatch squeue scancel scontrol sinfo slurmctld slurmd; do
    command -v "$b" >/dev/null || skip "$b is not installed (scripts/install-deps.sh installs slurm)"
done
source "$COHESIM_ROOT/tests/orch/orchlib.sh"
CL="$SCRATCH/cl"
stop_all() {
    bash "$COHESIM_ROOT/tests/orch/slurm/stop-cluster.sh" "$CL" >/dev/null 2>&1
    cleanup_scratch
}
trap stop_all EXIT
if ! env_line=$(bash "$COHESIM_ROOT/tests/orch/slurm/start-cluster.sh" "$CL" 2>"$SCRATCH/start.err"); then
    cat "$SCRATCH/start.err"
    fail "the private SLURM cluster starts"
    finish
    exit 1
fi
eval "$env_line"
export SWEEP_SLURM_POLL_S=0.3
T0=$(date +%s)

results() { # DB: the job results that must not depend on the backend
    "$SWEEP" query --db "$1" "SELECT hash, scene, Nc, theta, v_s, h_c, phi_bulk, yield_tau, steady,
        restitution, contact_time, max_overlap, stuck FROM job_results ORDER BY hash"
}
done_once() { # RUNS_DIR N: N run directories, each completed exactly once, none rerun after its summary
    local n=0 d bad=0
    for d in "$1"/*/; do
        [ -f "$d/params" ] || continue
        n=$((n + 1))
        [ "$(wc -l <"$d/fake-completions" 2>/dev/null)" = 1 ] || { echo "  ($d: $(cat "$d/fake-completions" 2>/dev/null | wc -l) completions)"; bad=1; }
        grep -q "rerun after summary" "$d/fake-runs" 2>/dev/null && { echo "  ($d reran)"; bad=1; }
    done
    [ "$n" = "$2" ] || echo "  ($n run directories, expected $2)"
    [ "$n" = "$2" ] && [ $bad = 0 ]
}

# ---- D first (it waits for SLURM's time-limit warning, ~10-40 s), in the background ----
mkdir -p d && cat >d/c.yaml <<'EOF'
campaign: walltime
scene: incline
params: {fake-sleep: 45, fake-steps: 45, Nc: 10}
run: {max_attempts: 6}
EOF
(cd d && SWEEP_SLURM_SIGNAL_S=50 "$SWEEP" run c.yaml --db d.db --backend slurm --time 1 >out 2>&1; echo $? >rc) &
D_PID=$!

# ---- A: same results as local, throttle 1 ----
mkdir -p a && cat >a/c.yaml <<'EOF'
campaign: small
scene: incline
params: {fake-sleep: 0.6, fake-steps: 3}
axes:
  Nc: [0, 40]
  theta: [22, 25, 28]
EOF
(cd a && "$SWEEP" run c.yaml --db local.db -j 2 -q >local.out 2>&1)
(cd a && FAKE_DEM_TRACE="$SCRATCH/a/trace" "$SWEEP" run c.yaml --db slurm.db --backend slurm --throttle 1 \
    >slurm.out 2>&1)
check "A: the SLURM run exits 0" test $? = 0
DB=a/slurm.db check "A: 6 jobs done" has "6" q "SELECT count(*) FROM jobs WHERE state = 'done'"
check "A: job_results identical to the local backend's" diff <(results a/local.db) <(results a/slurm.db)
check "A: the array ran the manifest's dem commands" test "$(wc -l <a/slurm.runs/.slurm/*.manifest)" = 6
check "A: 6 task starts traced" test "$(grep -c '^start' a/trace)" = 6
check "A: throttle 1 respected: never two tasks at once" has "1" count_overlap a/trace
check "A: every job done exactly once" done_once a/slurm.runs 6
check "A: sweep status shows the array" has "SLURM arrays" "$SWEEP" status --db a/slurm.db

# ---- B: a real dem collision through both backends ----
mkdir -p b && cat >b/c.yaml <<'EOF'
campaign: realcoll
scene: collision
params: {Nc: 20, v: 0.5, t-max: 2}
EOF
(cd b && "$SWEEP" run c.yaml --db local.db --dem "$BUILD/dem" -q >local.out 2>&1)
(cd b && "$SWEEP" run c.yaml --db slurm.db --dem "$BUILD/dem" --backend slurm -q >slurm.out 2>&1)
check "B: real dem job done through SLURM" has "done" "$SWEEP" query --db b/slurm.db "SELECT state FROM jobs"
check "B: real dem results identical through both backends" diff <(results b/local.db) <(results b/slurm.db)
check "B: results are not empty" has "collision" results b/slurm.db

# ---- C: scancel from outside, then resume from the checkpoint ----
mkdir -p c && cat >c/c.yaml <<'EOF'
campaign: scancelled
scene: incline
params: {fake-sleep: 8, fake-steps: 16, Nc: 5}
EOF
(cd c && "$SWEEP" run c.yaml --db c.db --backend slurm >out 2>&1; echo $? >rc) &
C_PID=$!
wait_log_steps() { local f; f=$(ls c/c.runs/*/log 2>/dev/null | head -1); [ -n "$f" ] && [ "$(wc -l <"$f")" -ge 3 ]; }
if wait_for wait_log_steps; then
    jid=$("$SWEEP" query --db c/c.db "SELECT slurm_job_id || '_' || task_index FROM slurm_tasks t JOIN slurm_arrays a ON a.id = t.array_id")
    scancel "$jid"
fi
wait "$C_PID"
check "C: sweep run ends 0 after the outside scancel" test "$(cat c/rc)" = 0
attempts_line() { q "SELECT attempt_no, state, resumed FROM attempts ORDER BY id" | tr '\n' ' '; }
DB=c/c.db check "C: attempt 1 recorded as stopped (exit 75), attempt 2 resumed and done" \
    has "1|stopped|0 2|done|1" attempts_line
check "C: the resume continued from the checkpoint (step > 0)" grep -Eq "resume step [1-9]" c/c.runs/*/fake-runs
check "C: completed exactly once" done_once c/c.runs 1

# ---- E: orchestrator deaths ----
mkdir -p e && cat >e/c.yaml <<'EOF'
campaign: killed
scene: incline
params: {fake-sleep: 1.5, fake-steps: 3}
axes:
  Nc: [0, 10, 20]
  theta: [22, 26]
EOF
(cd e && SWEEP_SLURM_CRASH_BEFORE_SBATCH=1 "$SWEEP" run c.yaml --db e.db --backend slurm -q >out1 2>&1)
check "E: killed between claim and sbatch (exit 99)" test $? = 99
DB=e/e.db check "E: an array left 'submitting'" has "submitting" q "SELECT state FROM slurm_arrays"
(cd e && SWEEP_SLURM_CRASH_AFTER_SBATCH=1 "$SWEEP" resume --db e.db -q >out2 2>&1)
check "E: resume submits it, then dies before recording the id (exit 98)" test $? = 98
"$SWEEP" resume --db e/e.db >e/out3 2>&1 &
E_PID=$!
first_done() { [ -n "$(ls e/e.runs/*/summary.yaml 2>/dev/null)" ]; }
wait_for grep -qs "adopted" e/out3 # the adoption is what this resume must show before it dies
wait_for first_done
kill -9 "$E_PID" 2>/dev/null
wait "$E_PID" 2>/dev/null
(cd e && "$SWEEP" resume --db e.db >out4 2>&1)
check "E: the last resume ends 0" test $? = 0
check "E: the submitted array was adopted by its name, not resubmitted" grep -q "adopted" e/out3
DB=e/e.db check "E: exactly one array for the six jobs" has "1|6" q "SELECT count(*), sum(n_tasks) FROM slurm_arrays"
DB=e/e.db check "E: all 6 done" has "6" q "SELECT count(*) FROM jobs WHERE state = 'done'"
check "E: every job completed exactly once" done_once e/e.runs 6
check "E: results as the local backend's" diff <(cd e && "$SWEEP" run c.yaml --db local.db -q >/dev/null 2>&1; results local.db) <(results e/e.db)

# ---- F: sweep cancel ----
mkdir -p f && cat >f/c.yaml <<'EOF'
campaign: tocancel
scene: incline
params: {fake-sleep: 30, fake-steps: 30}
axes: {Nc: [1, 2]}
EOF
(cd f && "$SWEEP" run c.yaml --db f.db --backend slurm >out 2>&1; echo $? >rc) &
F_PID=$!
started() { [ "$(ls f/f.runs/*/log 2>/dev/null | wc -l)" -ge 1 ]; }
wait_for started
"$SWEEP" cancel --db f/f.db --all >f/cancel.out 2>&1
wait "$F_PID"
DB=f/f.db check "F: both jobs cancelled" has "2" q "SELECT count(*) FROM jobs WHERE state = 'cancelled'"
gone() { [ -z "$(squeue -h --name="$("$SWEEP" query --db f/f.db "SELECT name FROM slurm_arrays")")" ]; }
check "F: no task of the array left on the cluster" wait_for gone

# ---- D: results ----
wait "$D_PID"
check "D: the walltime run ends 0" test "$(cat d/rc)" = 0
DB=d/d.db check "D: stopped by the time-limit warning at least once, then done" \
    has "timeout" q "SELECT group_concat(state) FROM attempts"
DB=d/d.db check "D: the last attempt is a resumed one and done" has "done|1" \
    q "SELECT state, resumed FROM attempts ORDER BY id DESC LIMIT 1"
check "D: completed exactly once" done_once d/d.runs 1
echo "test_slurm: $(($(date +%s) - T0)) s"
finish
