#!/usr/bin/env bash
# Jumps of the wall clock and a reused pid, through the real sweep binary.
#   1. A forward jump of one hour while a healthy job runs (time_limit 30 s) does not kill it as timed out.
#   2. A backward jump of one hour while a job hangs (ignores SIGTERM, time_limit 1.5 s, grace 0.5 s) does
#      not let it live: it is stopped and killed on time.
#      The jumps are simulated for sweep and its children only, by an LD_PRELOAD library built here that
#      adds the number of seconds in a file to CLOCK_REALTIME (needs cc; else these cases are skipped).
#   3. Adoption after kill -9 of sweep, with the running attempt's recorded start time (shim record and
#      attempts row) moved a day into the future (the clock went back, or another host's clock is ahead):
#      the adopted job is timed from adoption, so it is stopped after its limit instead of living forever.
#   4. The same with the start moved a day into the past: the time already spent counts, it is stopped at
#      once on adoption.
#   5. PID reuse: an attempt left 'running' whose processes are gone and whose recorded pid (and group) now
#      belongs to an unrelated process with another start time is not adopted: it is recorded 'lost', the job
#      resumes from its checkpoint and is done, and the unrelated process is not signalled. Its wall time
#      ends at its last sign of life (the newest file it wrote), not when the loss was noticed seconds later.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"
T_SKIP=0
skipped() { T_SKIP=$((T_SKIP + 1)); echo "skip $*"; }
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 # sanitizer builds and LD_PRELOAD

att() { q "SELECT $1 FROM attempts ORDER BY id"; }
running() { [ "$(q "SELECT count(*) FROM attempts WHERE state = 'running'" 2>/dev/null)" = 1 ]; }

# ---- 1, 2: clock jumps under LD_PRELOAD ----
cat >fakeclock.c <<'C'
/* CLOCK_REALTIME (and CLOCK_REALTIME_COARSE) shifted by the seconds written in the file $FAKECLOCK_FILE,
 * read at every call, so a test can make the wall clock jump while the process runs. CLOCK_MONOTONIC is
 * left alone, as a real clock step leaves it. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
int clock_gettime(clockid_t id, struct timespec *ts)
{
    static int (*real)(clockid_t, struct timespec *);
    if (!real) real = (int (*)(clockid_t, struct timespec *))dlsym(RTLD_NEXT, "clock_gettime");
    int rc = real(id, ts);
    if (rc != 0 || (id != CLOCK_REALTIME && id != CLOCK_REALTIME_COARSE)) return rc;
    const char *p = getenv("FAKECLOCK_FILE");
    FILE *f = p ? fopen(p, "r") : NULL;
    long long off = 0;
    if (f) {
        if (fscanf(f, "%lld", &off) != 1) off = 0;
        fclose(f);
    }
    ts->tv_sec += off;
    return 0;
}
C
if command -v cc >/dev/null && cc -shared -fPIC -O1 -o fakeclock.so fakeclock.c -ldl 2>cc.err; then
    export FAKECLOCK_FILE="$SCRATCH/offset"
    echo 0 >offset
    cat >fwd.yaml <<'Y'
campaign: fwd
scene: incline
params: {theta: 24, H: 10, fake-sleep: 3, fake-steps: 6}
run: {max_attempts: 3, time_limit: 30, grace: 1}
Y
    LD_PRELOAD=$SCRATCH/fakeclock.so timeout 60 "$SWEEP" run fwd.yaml --db fwd.db -j 1 >fwd.out 2>&1 &
    spid=$!
    DB=fwd.db wait_for running
    sleep 0.5
    echo 3600 >offset # one hour forward, while the job runs
    wait $spid; rc=$?
    echo 0 >offset
    st=$(DB=fwd.db q "SELECT started_at FROM attempts WHERE attempt_no = 1")
    en=$(DB=fwd.db q "SELECT ended_at FROM attempts WHERE attempt_no = 1")
    check "forward jump: the wall clock seen by sweep did jump (attempt ended $(awk -v a="$st" -v b="$en" 'BEGIN { printf "%.0f", b - a }') s after it started by its clock)" \
        awk -v a="$st" -v b="$en" 'BEGIN { exit !(b - a > 3000) }'
    check "forward jump: the healthy job is done in one attempt, not timed out (exit $rc)" \
        [ "$rc|$(DB=fwd.db q "SELECT state || ' ' || attempts FROM jobs")|$(DB=fwd.db q "SELECT group_concat(state) FROM attempts")" = "0|done 1|done" ]
    check "forward jump: no timeout was announced" bash -c "! grep -q 'wall-clock limit' fwd.out"

    cat >back.yaml <<'Y'
campaign: back
scene: incline
params: {theta: 24, H: 10, fake-sleep: 0.2, fake-steps: 2, fake-mode: hang}
run: {max_attempts: 1, time_limit: 1.5, grace: 0.5}
Y
    t0=$SECONDS
    LD_PRELOAD=$SCRATCH/fakeclock.so timeout 30 "$SWEEP" run back.yaml --db back.db -j 1 >back.out 2>&1 &
    spid=$!
    DB=back.db wait_for running
    echo -3600 >offset # one hour back, while the job hangs
    wait $spid; rc=$?
    el=$((SECONDS - t0))
    echo 0 >offset
    st=$(DB=back.db q "SELECT started_at FROM attempts")
    en=$(DB=back.db q "SELECT ended_at FROM attempts")
    check "backward jump: the wall clock seen by sweep did go back (the attempt ended before it started by its clock)" \
        awk -v a="$st" -v b="$en" 'BEGIN { exit !(b - a < -3000) }'
    check "backward jump: sweep ends by itself (exit $rc; 124 would be the test's timeout) in $el s" [ $rc -eq 1 -a $el -le 15 ]
    check "backward jump: the hung job was stopped as timed out and killed after the grace time" \
        [ "$(DB=back.db q "SELECT state || ' ' || attempts FROM jobs")|$(DB=back.db q "SELECT state || ' ' || term_signal FROM attempts")" = "failed 1|timeout 9" ]
    check "backward jump: the wall time recorded for it is the real one, about limit + grace ($(DB=back.db q "SELECT printf('%.1f', wall_s) FROM attempts") s)" \
        awk -v w="$(DB=back.db q "SELECT wall_s FROM attempts")" 'BEGIN { exit !(w >= 1.5 && w < 10) }'
    kill_run_groups back.db.runs
else
    skipped "clock jumps: no C compiler to build the LD_PRELOAD clock ($(head -c 200 cc.err 2>/dev/null))"
fi

# ---- 3, 4: adoption with a recorded start in the future / in the past ----
# adopt_with_start OFFSET LIMIT: run a hanging job, kill -9 sweep (the job lives on), move its recorded
# start by OFFSET seconds, resume; prints nothing, leaves resume's exit status in $rc and its time in $el
adopt_with_start() {
    local off=$1 limit=$2 spid a sf st
    rm -rf campaign.db* campaign.runs
    cat >adopt.yaml <<Y
campaign: adopt
scene: incline
params: {theta: 24, H: 10, fake-sleep: 0.2, fake-steps: 2, fake-mode: hang}
run: {max_attempts: 1, time_limit: $limit, grace: 0.5}
Y
    "$SWEEP" run adopt.yaml -j 1 >adopt-run.out 2>&1 &
    spid=$!
    wait_for running
    sleep 0.3
    kill -KILL $spid
    wait $spid 2>/dev/null
    a=$(q "SELECT id FROM attempts")
    sf=$(ls campaign.runs/*/.sweep/attempt-$a.start)
    st=$(sed -n 's/^started_at //p' "$sf")
    sed -i "s/^started_at .*/started_at $(awk -v s="$st" -v o="$off" 'BEGIN { printf "%.6f", s + o }')/" "$sf"
    command -v sqlite3 >/dev/null && sqlite3 campaign.db "UPDATE attempts SET started_at = started_at + $off"
    local t0=$EPOCHREALTIME
    timeout 30 "$SWEEP" resume -j 1 >adopt.out 2>&1
    rc=$?
    el=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
    kill_run_groups campaign.runs
}
adopt_with_start 86400 2
check "adopted, start a day in the future: resume ends (exit $rc) in $el s, about limit 2 + grace 0.5" \
    awk -v r="$rc" -v e="$el" 'BEGIN { exit !(r == 1 && e >= 2 && e < 12) }'
check "adopted, start in the future: it was adopted, then timed out and killed" \
    [ "$(grep -c "adopting" adopt.out)|$(att "state || ' ' || term_signal")" = "1|timeout 9" ]
adopt_with_start -86400 5
check "adopted, start a day in the past: stopped at once on adoption, not after 5 more s (exit $rc, $el s)" \
    awk -v r="$rc" -v e="$el" 'BEGIN { exit !(r == 1 && e < 4) }'
check "adopted, start in the past: timed out and killed" [ "$(att "state || ' ' || term_signal")" = "timeout 9" ]

# ---- 5: the recorded pid now belongs to an unrelated process ----
rm -rf campaign.db* campaign.runs
cat >reuse.yaml <<'Y'
campaign: reuse
scene: incline
params: {theta: 24, H: 10, fake-sleep: 4, fake-steps: 20}
run: {max_attempts: 2, time_limit: 60, grace: 1}
Y
"$SWEEP" run reuse.yaml -j 1 >reuse-run.out 2>&1 &
spid=$!
wait_for running
wait_for bash -c 'grep -q "^step 2" campaign.runs/*/log 2>/dev/null' # a checkpoint to resume from
kill -KILL $spid
wait $spid 2>/dev/null
kill_run_groups campaign.runs # the shim and dem die too: the lock is free, no exit record
a=$(q "SELECT id FROM attempts")
sf=$(ls campaign.runs/*/.sweep/attempt-$a.start)
old_pid=$(sed -n 's/^pid //p' "$sf")
old_start=$(sed -n 's/^pid_start //p' "$sf")
setsid sleep 120 >/dev/null 2>&1 </dev/null & # the "reused" pid: its own session and group
other=$!
trap 'kill $other 2>/dev/null; cleanup_scratch' EXIT
wait_for bash -c "[ \$(ps -o pgid= -p $other) -eq $other ] 2>/dev/null"
other_start=$(awk '{ print $22 }' /proc/$other/stat)
sed -i "s/^pid .*/pid $other/; s/^pgid .*/pgid $other/" "$sf"
command -v sqlite3 >/dev/null && sqlite3 campaign.db "UPDATE attempts SET pid = $other, pgid = $other WHERE id = $a"
check "setup: the attempt's start record now names pid $other (was $old_pid), with the old start time $old_start != $other_start" \
    [ "$(sed -n 's/^pid //p' "$sf")" = "$other" -a "$old_start" != "$other_start" ]
# the attempt's last sign of life: every file it wrote, 2 s after its recorded start; noticed 3 s or more later
started=$(sed -n 's/^started_at //p' "$sf")
seen=$(awk -v s="$started" 'BEGIN { printf "%.0f", s + 2 }')
find "$(dirname "$(dirname "$sf")")" -maxdepth 1 -type f -exec touch -d "@$seen" {} +
touch -d "@$seen" "$(dirname "$sf")"/attempt-$a.*
sleep 3
timeout 60 "$SWEEP" resume -j 1 >reuse.out 2>&1; rc=$?
check "lost: its wall time ends at its last sign of life (newest file of the attempt), not when noticed" \
    awk -v w="$(q "SELECT wall_s FROM attempts WHERE id = $a")" -v e="$(q "SELECT ended_at FROM attempts WHERE id = $a")" \
        -v s="$started" -v t="$seen" 'BEGIN { exit !(w > t - s - 0.6 && w < t - s + 0.01 && e > t - 0.6 && e < t + 0.01) }'
check "lost: the reason says when it was last seen, user time unknown" \
    has "last sign of life" q "SELECT reason || '|' || coalesce(user_s, 'unknown') FROM attempts WHERE id = $a"
check "pid reuse: resume finishes the job (exit $rc)" [ $rc -eq 0 -a "$(q "SELECT state FROM jobs")" = done ]
check "pid reuse: the attempt was not adopted but recorded lost, the next one resumed from the checkpoint" \
    [ "$(att "state || ':' || resumed" | tr '\n' ' ')" = "lost:0 done:1 " ]
check "pid reuse: sweep said nothing of adopting it" bash -c "! grep -q adopting reuse.out"
check "pid reuse: the unrelated process $other was not signalled (still alive, same start time)" \
    [ "$(awk '{ print $22 }' /proc/$other/stat 2>/dev/null)" = "$other_start" ]
kill $other 2>/dev/null
echo "$T_PASS passed, $T_FAIL failed, $T_SKIP skipped"
[ "$T_FAIL" -eq 0 ]
