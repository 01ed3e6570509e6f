#!/usr/bin/env bash
# A database locked by another process: sweep waits for the busy timeout and, past it, fails cleanly
# without writing; during a run, a lock only delays recording (children keep running, nothing is lost,
# nothing runs twice). An unwritable run directory stops launching, burns no attempt, and resume recovers.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

if ! command -v sqlite3 >/dev/null; then
    echo "sqlite3 command not found: the lock tests need it to hold a lock (apt-get install sqlite3)"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi
# hold_lock_open / release_lock: an exclusive write lock on campaign.db from another process, in the
# background, held until the test releases it (whatever the host's speed)
hold_lock_open() {
    rm -f lock.out release.fifo # the last locker's "locked" must not be taken for this one's
    mkfifo release.fifo
    { echo "PRAGMA busy_timeout = 10000; BEGIN EXCLUSIVE; SELECT 'locked';"; read -r _ <release.fifo
      echo "COMMIT;"; } | sqlite3 campaign.db >lock.out 2>&1 &
    LOCKER=$!
    wait_for grep -qs locked lock.out
}
release_lock() {
    echo >release.fifo
    wait $LOCKER
}
# hold_lock SECONDS: the same lock, released SECONDS after it was taken (`wait $LOCKER` for its end)
hold_lock() {
    hold_lock_open
    { sleep "$1"; echo >release.fifo; } &
}

cat >c.yaml <<'Y'
campaign: lock
scene: incline
params: {H: 10, fake-sleep: 0.4, fake-steps: 2}
axes:
  theta: [22, 23, 24, 25]
Y
"$SWEEP" plan c.yaml >/dev/null
"$SWEEP" run c.yaml -j 2 -q; rc=$?          # creates the database and runs it once
check "first run exits 0" [ $rc -eq 0 ]

sed 's/theta: \[22, 23, 24, 25\]/theta: [22, 23, 24, 25, 26, 27]/' c.yaml >c2.yaml
# a short lock: sweep waits for it
hold_lock 1
SWEEP_BUSY_TIMEOUT_MS=8000 "$SWEEP" run c2.yaml -j 2 -q; rc=$?
wait $LOCKER
check "a lock shorter than the busy timeout is waited out (exit $rc)" [ $rc -eq 0 ]
check "and the run completes" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 6 ]

# a long lock: sweep gives up with a clear message and writes nothing
sed 's/theta: \[22, 23, 24, 25\]/theta: [30]/' c.yaml >c3.yaml
hold_lock_open
SWEEP_BUSY_TIMEOUT_MS=300 "$SWEEP" run c3.yaml -j 2 >long.out 2>long.err; rc=$?
release_lock
check "a lock past the busy timeout: exit 3" [ $rc -eq 3 ]
check "the message says the database is locked" grep -q "database .*campaign.db is locked by another process" long.err
check "nothing was written" [ "$(q "SELECT count(*) FROM jobs")|$(q "SELECT count(*) FROM lease")" = "6|0" ]
hold_lock_open
"$SWEEP" status >st.txt 2>&1; rc=$?
release_lock
check "status works while a writer holds the lock (exit $rc)" grep -q "campaign lock: 6 jobs: 6 done" st.txt

# a lock in the middle of a run: outcomes are recorded when it goes away, nothing runs twice
sed 's/theta: \[22, 23, 24, 25\]/theta: [31, 32, 33, 34]/' c.yaml >c4.yaml
SWEEP_BUSY_TIMEOUT_MS=200 "$SWEEP" run c4.yaml -j 2 >mid.out 2>mid.err &
pid=$!
wait_for bash -c "[ \"\$('$SWEEP' query --db campaign.db \"SELECT count(*) FROM attempts WHERE state = 'running'\")\" = 2 ]"
hold_lock 1.5
wait $LOCKER
wait $pid; rc=$?
check "a run survives a lock taken in its middle (exit $rc)" [ $rc -eq 0 ]
check "it said so" grep -q "cannot write the database" mid.err
check "all its jobs done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done' AND theta > 30")" = 4 ]
check "each ran once" [ "$(q "SELECT count(*) FROM attempts a JOIN jobs j ON j.id = a.job_id WHERE j.theta > 30")" = 4 ]

# an unwritable run directory: the runs folder is a file, so no run directory can be made
sed 's/campaign: lock/campaign: rundir/; s/theta: \[22, 23, 24, 25\]/theta: [40, 41, 42]/' c.yaml >c5.yaml
echo "not a directory" >rd.runs
"$SWEEP" run c5.yaml --db rd.db -j 2 >rd.out 2>rd.err; rc=$?
check "unwritable run directory: exit 1" [ $rc -eq 1 ]
check "the message names the directory and the reason" grep -q "cannot create run directory .*rd.runs/.*: Not a directory" rd.err
check "no job failed or burnt an attempt" [ "$(DB=rd.db q "SELECT count(*) FROM jobs WHERE state = 'pending' AND failures = 0")" = 3 ]
check "the attempt is recorded as launch_failed" [ "$(DB=rd.db q "SELECT count(*) FROM attempts WHERE state = 'launch_failed'")" -ge 1 ]
check "launching stopped at the first failure" [ "$(DB=rd.db q "SELECT count(*) FROM attempts")" -le 2 ]
rm rd.runs
"$SWEEP" resume --db rd.db -j 2 -q; rc=$?
check "after fixing it, resume runs everything (exit $rc)" [ "$rc|$(DB=rd.db q "SELECT count(*) FROM jobs WHERE state = 'done'")" = "0|3" ]
finish
