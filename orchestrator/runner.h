/* runner.h: the run loop of `sweep run` and `sweep resume`: a process pool of at most `slots` dem attempts
 * (each under a `sweep __shim` in its own session and process group), supervised with SIGCHLD/waitpid and
 * one database transaction per tick.
 *
 * Protocol (crash-safe at every point; the run directory is the ground truth):
 *   claim    BEGIN IMMEDIATE: job pending -> running, attempt 'launching' with its command line; COMMIT.
 *   spawn    fork, setsid, exec the shim (no SQLite call in the child). The shim takes the run directory's
 *            lock, writes .sweep/attempt-ID.start, runs dem, writes .sweep/attempt-ID.exit.
 *   record   next tick: attempt 'running' with pid/pgid.
 *   finish   the shim is reaped (or, for an adopted one, its exit file appears): classify (DESIGN.md
 *            table), ingest summary.yaml, job -> done | failed | pending, all in one transaction.
 *   startup  attempts left 'launching'/'running' by a dead runner are reconciled: an exit file is ingested;
 *            a held lock means the group still runs and is adopted (polled, signalled, timed); neither
 *            means it is gone ('lost') and the job is resumed from its checkpoint. A job whose directory
 *            already holds summary.yaml is ingested instead of run.
 * Exit classification: 0 done; 2 and 3 failed (no retry); 75 interrupted when sweep asked (not counted),
 * otherwise resumable and counted; any other status or a signal: crashed, retried from the checkpoint
 * until `failures` reaches max_attempts; past the wall-clock limit: SIGTERM, then SIGKILL after the grace
 * time, counted as a timeout. A database that is busy or full only delays recording: children keep
 * running, outcomes are retried each tick, nothing is launched meanwhile. */
#ifndef SWEEP_RUNNER_H
#define SWEEP_RUNNER_H
#include "db.h"
#include "jobclock.h"
#include "spawner.h"

struct runner_opts {
    const char *dem;                  /* absolute path of the solver */
    const char *self_exe;             /* this sweep binary, exec'd as the shim */
    const char *dem_version;          /* provenance for the attempts */
    int slots;                        /* most dem processes at once, >= 1 */
    int cores;                        /* cores this process may use (threads default to cores / slots) */
    long long campaign_id;            /* 0: every pending job in the database */
    long long runner_id;              /* the lease holder's row (db_lease_acquire) */
    int progress;                     /* 1: a live progress line on stderr; 0: plain log lines */
    int quiet;                        /* 1: no per-job lines */
    int no_widen;                     /* 1: never restart the last job on the idle cores (--no-widen) */
    struct spawner *spawner;          /* forks the shims cheaply; NULL: fork + exec of self_exe */
    const struct jobclock_src *clock; /* clocks for the wall-clock limit, grace and intervals (jobclock.h);
                                       * NULL: jobclock_system. Elapsed time of an attempt is monotonic from
                                       * the moment this process launched or adopted it. */
};

enum {
    RUN_OK = 0,          /* every job in scope is done */
    RUN_FAILED = 1,      /* finished; some jobs in scope failed (or could not be launched) */
    RUN_DB_ERROR = 3,    /* the database could not be written for too long */
    RUN_INTERRUPTED = 75 /* stopped by SIGINT/SIGTERM/SIGHUP; `sweep resume` continues */
};

/* runner_run: reconcile, then run until no job in scope is pending or running, or a signal. */
int runner_run(struct db *db, const struct runner_opts *o);
#endif
