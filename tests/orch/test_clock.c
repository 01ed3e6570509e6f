/* test_clock.c: jumps of the wall clock. The elapsed-time measure of the wall-clock limit (jobclock.h) with
 * injected clocks: forward and backward jumps for an attempt launched here and for adopted ones (time
 * already spent, clamped to >= 0, then monotonic). The lease (db.c) on this host and boot: liveness by pid,
 * pid start time and boot id beats any wall time, so a live owner whose heartbeat and expiry lie far in the
 * past is refused and a dead owner whose expiry lies far in the future is taken over; only another host is
 * judged by the expiry. Scratch files under /tmp/sweep-test-clock-PID. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "db.h"
#include "dbq.h"
#include "harness.h"
#include "jobclock.h"
#include "proc.h"
#include "xalloc.h"

/* a settable pair of clocks: the wall clock jumps when the test says so, the monotonic one only advances */
static double fake_wall_s, fake_mono_s;
static double fake_wall(void)
{
    return fake_wall_s;
}
static double fake_mono(void)
{
    return fake_mono_s;
}
static const struct jobclock_src fake = {fake_wall, fake_mono};
static void advance(double s) /* time passes: both clocks move */
{
    fake_wall_s += s;
    fake_mono_s += s;
}

static void test_jobclock(void)
{
    struct jobclock c;
    fake_wall_s = 1.7e9;
    fake_mono_s = 5000;
    jobclock_launched(&c, &fake);
    advance(10);
    CHECK_REL(jobclock_elapsed(&c, &fake), 10, 0, "launched: 10 s later, 10 s elapsed");
    fake_wall_s += 3600; /* NTP steps the clock an hour forward */
    CHECK_REL(jobclock_elapsed(&c, &fake), 10, 0, "a forward jump of 1 h adds nothing (no false timeout)");
    advance(5);
    fake_wall_s -= 7200; /* and two hours back */
    CHECK_REL(jobclock_elapsed(&c, &fake), 15, 0, "a backward jump of 2 h takes nothing away");
    advance(100);
    CHECK_REL(jobclock_elapsed(&c, &fake), 115, 0,
              "time keeps counting after a backward jump (a hang is caught)");

    /* adopted: the shim's start record says when it started, in wall time */
    fake_wall_s = 1.7e9;
    jobclock_adopted(&c, fake_wall_s - 250, &fake);
    CHECK_REL(jobclock_elapsed(&c, &fake), 250, 0, "adopted: the 250 s already spent count");
    advance(20);
    fake_wall_s += 1e5;
    CHECK_REL(jobclock_elapsed(&c, &fake), 270, 0,
              "adopted: then monotonic, a jump after adoption adds nothing");
    jobclock_adopted(&c, fake_wall_s + 3600, &fake); /* started "in the future": the clock went back since */
    CHECK_REL(jobclock_elapsed(&c, &fake), 0, 0, "adopted with a start in the future: clamped to 0");
    advance(7);
    CHECK_REL(jobclock_elapsed(&c, &fake), 7, 0, "... and counting from adoption (the limit still applies)");
    jobclock_adopted(&c, 0, &fake);
    CHECK(jobclock_elapsed(&c, &fake) == 0, "an unknown start (0) counts as now");
    jobclock_adopted(&c, NAN, &fake);
    CHECK(jobclock_elapsed(&c, &fake) == 0, "a NaN start counts as now");
    fake_mono_s -= 1; /* a monotonic clock never goes back; if it did, elapsed would not shrink below base */
    CHECK(jobclock_elapsed(&c, &fake) >= 0, "elapsed is never negative");

    /* the system pair is the real one */
    CHECK(jobclock_system.wall == now_wall && jobclock_system.mono == now_mono,
          "jobclock_system: now_wall, now_mono");
    struct jobclock r;
    jobclock_launched(&r, &jobclock_system);
    double e = jobclock_elapsed(&r, &jobclock_system);
    CHECK(e >= 0 && e < 1, "real clocks: just launched, %g s", e);
}

/* the lease held by runner 100: host, pid, its start time, boot id, heartbeat and expiry (wall times) */
static void set_owner(struct db *db, const char *host, int pid, unsigned long long start, const char *boot,
                      double heartbeat, double expires)
{
    char *sql =
        xasprintf("DELETE FROM lease; DELETE FROM runners WHERE id = 100; INSERT INTO runners(id, host, "
                  "pid, pid_start, boot_id, started_at, heartbeat_at, slots, cores, sweep_version, "
                  "command_line) VALUES (100, '%s', %d, %llu, '%s', %.17g, %.17g, 1, 1, 'x', 'x'); "
                  "INSERT INTO lease VALUES (1, 100, %.17g)",
                  host, pid, start, boot, heartbeat, heartbeat, expires);
    CHECK(db_exec(db, sql) == 0, "set the owner: %s", db_errmsg(db));
    free(sql);
}

static void test_lease_jumps(const char *tmp)
{
    char *path = xasprintf("%s/lease.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "create %s: %s", path, cause ? cause : "");
    char host[256], boot[64];
    proc_hostname(host);
    proc_boot_id(boot);
    long long me = 0;
    struct db_owner o;
    int took = 0;
    double now = now_wall();
    pid_t live = getppid();
    unsigned long long live_start = proc_start_time(live);

    /* alive on this host and boot, but its heartbeat and expiry are a year in the past (the clock jumped
     * forward, or it was stopped for long): refused all the same */
    set_owner(db, host, (int)live, live_start, boot, now - 3.2e7, now - 3.2e7);
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 1 && o.alive && o.pid == (int)live,
          "a live owner whose lease expired a year ago by the wall clock is still refused");
    CHECK(o.heartbeat_age > 3e7, "(its heartbeat is %.3g s old)", o.heartbeat_age);
    set_owner(db, host, (int)live, live_start, boot, 1, 1); /* at the epoch */
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 1 && o.alive,
          "... and one whose heartbeat is at the epoch");

    /* dead on this host and boot (a child of ours, reaped), but the lease runs a century into the future
     * (its clock was ahead, or ours jumped back): taken over */
    pid_t kid = fork();
    if (kid == 0) _exit(0);
    unsigned long long kid_start = proc_start_time(kid);
    waitpid(kid, NULL, 0);
    set_owner(db, host, (int)kid, kid_start ? kid_start : 1, boot, now + 3.2e9, now + 3.2e9);
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 0 && took,
          "a dead owner (exited pid %d) whose lease expires in a century is taken over", (int)kid);
    CHECK(q1(db, "SELECT stop_reason = 'dead' FROM runners WHERE id = 100") == 1, "... and marked dead");
    db_lease_release(db, me, "finished");
    /* the same with a reused pid: the live parent's pid, with another start time */
    set_owner(db, host, (int)live, live_start + 1, boot, now + 3.2e9, now + 3.2e9);
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 0 && took,
          "an owner whose pid now belongs to another process (start time differs) is taken over, whatever "
          "its expiry says");
    db_lease_release(db, me, "finished");

    /* another host: only the expiry can tell (wall time, necessarily: db.c) */
    set_owner(db, "another-host.example", 12345, 1, "other-boot", now - 3.2e7, now - 3.2e7);
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 0 && took,
          "another host's lease that expired by the wall clock is taken over");
    db_lease_release(db, me, "finished");
    set_owner(db, "another-host.example", 12345, 1, "other-boot", now, now + 3.2e9);
    CHECK(db_lease_acquire(db, 1, 1, "test", &me, &o, &took) == 1 && o.alive,
          "another host's unexpired lease is respected, however far ahead its clock put it");
    db_close(db);
    free(path);
    free(cause);
}

int main(void)
{
    char *tmp = xasprintf("/tmp/sweep-test-clock-%d", (int)getpid());
    mkdir_p(tmp);
    test_jobclock();
    test_lease_jumps(tmp);
    char *cmd = xasprintf("rm -rf '%s'", tmp);
    if (system(cmd) != 0) printf("could not remove %s\n", tmp);
    free(cmd);
    free(tmp);
    return test_report();
}
