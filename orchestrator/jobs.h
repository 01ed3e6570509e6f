/* jobs.h: a campaign's jobs in the database: insertion (idempotent, content-addressed), the dry-run plan,
 * and the small vocabulary shared by the commands (job states, N_c^eff).
 * Functions over a struct db handle; errors as -1 with the message on the handle. */
#ifndef SWEEP_JOBS_H
#define SWEEP_JOBS_H
#include <stddef.h>
#include <stdio.h>

#include "campaign.h"
#include "db.h"

enum job_state { JS_PENDING, JS_RUNNING, JS_DONE, JS_FAILED, JS_CANCELLED, JS_NSTATES };
const char *job_state_name(int s);
int job_state_parse(const char *s); /* -1 when unknown */

/* Provenance recorded with each application of a campaign. */
struct jobs_prov {
    const char *command_line;
    const char *dem_path;
    const char *dem_version;
    const char *dem_sha256; /* may be NULL */
};

struct jobs_counts {
    size_t n_jobs;               /* the campaign's jobs */
    size_t n_new;                /* not in the database before */
    size_t by_state[JS_NSTATES]; /* of the jobs that were already there */
    long long campaign_id;
};

/* jobs_apply: in one transaction, register the campaign and its text, add missing parameter columns, insert
 * the jobs that are new (a job already present, from this or another campaign, is only linked) and refresh
 * max_attempts/time_limit/grace/threads of the campaign's jobs that are not running or done. */
int jobs_apply(struct db *db, struct campaign *c, const struct jobs_prov *prov, struct jobs_counts *counts);
/* jobs_plan: what jobs_apply would do, without writing; db may be NULL (no database yet). verbose lists every
 * job on out with its state and axis values. */
int jobs_plan(struct db *db, struct campaign *c, int verbose, FILE *out, struct jobs_counts *counts);

/* nc_eff: N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4 for hooke_jkr and N_c (N_c/k_n)^1/3 / Q^3/4 for hertz_dmt
 * (d = 1; DESIGN.md, paper Eq. for the effective adhesion). Returns 0 when undefined for the model or the
 * values (then *v is untouched). */
int nc_eff(const char *model, double Nc, double kn, double Q, double *v);
/* jobs_run_dir: "<db stem>.runs/<first 16 hex digits of the hash>" relative to the database directory. */
char *jobs_run_dir(const char *db_path, const char *hash);
/* jobs_run_dir_abs: the absolute form of a run directory as stored in jobs.run_dir (relative to the database
 * directory; an absolute one is kept). Falls back to the database-relative join when the working directory
 * cannot be read. Fresh string, owned by the caller. */
char *jobs_run_dir_abs(struct db *db, const char *rel);
/* jobs_end_running: job job_id goes running -> to, adding count_failure to its failures, with message
 * (NULL: none) and not_before (<= 0: none); state_changed_at is now, and ended_at too when `to` is done or
 * failed. A job no longer running (cancelled meanwhile) is left as it is. Call inside the caller's
 * transaction. 0, or -1 with the message on the handle. */
int jobs_end_running(struct db *db, long long job_id, const char *to, int count_failure, const char *message,
                     double not_before);
/* jobs_resumable_end: after a resumable attempt end described by reason, whether the job gives up: returns
 * "failed" when the end counts (count) and failures + 1 reaches max_attempts, else "pending"; *message gets
 * the job message for it (fresh string, owned by the caller). */
const char *jobs_resumable_end(int count, int failures, int max_attempts, const char *reason, char **message);

/* What sweep had done to an attempt before it ended (both backends). */
enum end_cause {
    END_NONE,     /* nothing: any stop came from outside sweep */
    END_SHUTDOWN, /* sweep was interrupted and stopped it */
    END_WIDEN,    /* stopped to resume on the idle cores (the last job of a sitting) */
    END_TIMEOUT,  /* past its wall-clock limit (run.time-limit), stopped by sweep */
    END_WALLTIME  /* warned of its SLURM time limit */
};
/* An attempt's end that is neither success nor cancellation, classified: state (an attempts.state), reason
 * (fresh string, owned by the caller), whether it counts towards max_attempts, and fatal when the job fails
 * for good without a retry (exit 2, bad input; exit 3, numerical instability: the same input fails again). */
struct attempt_end {
    const char *state;
    char *reason;
    int count, fatal;
};
/* jobs_classify_end: the end of an attempt with exit status code (have_code) or signal sig, whose stderr's
 * last line is last; cause and limit_s (END_TIMEOUT's limit, s) say what sweep did; killed: sweep sent
 * SIGKILL after the grace period; hint follows "from outside sweep" in the reason of an outside stop
 * (e.g. " (scancel?)", or ""). */
struct attempt_end jobs_classify_end(int have_code, int code, int sig, const char *last, enum end_cause cause,
                                     double limit_s, int killed, const char *hint);
#endif
