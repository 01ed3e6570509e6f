/* slurm.c: see slurm.h.
 *
 * Tables (idempotent DDL, created by the first SLURM run; the numbered schema is untouched):
 *   slurm_config (id = 1): the backend options of the last run, for `sweep resume`.
 *   slurm_arrays: one row per submitted array: its job name (unique), SLURM job id (NULL until recorded or
 *     when found only through its files), task count, manifest path, state submitting|submitted|failed.
 *   slurm_tasks: attempt -> (array, task index), plus whether sweep scancel'ed it.
 * Invariants: an attempt of this backend has a slurm_tasks row from the commit that creates it; live[]
 * holds every active attempt in scope, and an entry leaves it only in the commit that records its end.
 * The signal handlers only set a flag (file-scope: a handler has no other way to reach the loop). */
#include "slurm.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "campaign.h"
#include "ingest.h"
#include "jobs.h"
#include "proc.h"
#include "runner.h"
#include "sha256.h"
#include "shim.h"
#include "xalloc.h"

static const char slurm_ddl[] =
    "CREATE TABLE IF NOT EXISTS slurm_config (id INTEGER PRIMARY KEY CHECK (id = 1), partition TEXT, "
    "  account TEXT, time_limit TEXT, throttle INTEGER NOT NULL DEFAULT 0, updated_at REAL);"
    "CREATE TABLE IF NOT EXISTS slurm_arrays (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, "
    "  slurm_job_id INTEGER, n_tasks INTEGER NOT NULL, manifest TEXT NOT NULL, runner_id INTEGER, "
    "  state TEXT NOT NULL CHECK (state IN ('submitting', 'submitted', 'failed')), "
    "  created_at REAL NOT NULL, submitted_at REAL, message TEXT);"
    "CREATE TABLE IF NOT EXISTS slurm_tasks (attempt_id INTEGER PRIMARY KEY REFERENCES attempts(id), "
    "  array_id INTEGER NOT NULL REFERENCES slurm_arrays(id), task_index INTEGER NOT NULL, "
    "  scancelled INTEGER NOT NULL DEFAULT 0, UNIQUE (array_id, task_index));";

/* the batch script: argv $1 = manifest, $2 = the sweep binary; one manifest line per task index:
 * ATTEMPT_ID <TAB> RUN_DIR <TAB> THREADS <TAB> shell-quoted dem argv */
static const char batch_script[] =
    "#!/bin/bash\n"
    "# written by sweep (cohesim): one array task runs one line of the manifest under `sweep __shim`.\n"
    "# It never opens the database; it writes only into the job's run directory.\n"
    "set -u\n"
    "manifest=$1 sweep=$2\n"
    "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$manifest\")\n"
    "IFS=$'\\t' read -r attempt run_dir threads cmd <<<\"$line\"\n"
    "if [ -z \"${cmd:-}\" ]; then echo \"sweep task: no line $SLURM_ARRAY_TASK_ID in $manifest\" >&2; exit "
    "120; fi\n"
    "eval \"set -- $cmd\"\n"
    "mkdir -p \"$run_dir/.sweep\" || exit 120\n"
    "pid=\n"
    "forward() { [ -n \"$pid\" ] && kill -TERM -- \"-$pid\" 2>/dev/null; }\n"
    "trap ': >\"$run_dir/.sweep/attempt-$attempt.walltime\"; forward' USR1\n"
    "trap forward TERM INT\n"
    "setsid \"$sweep\" __shim \"$attempt\" \"$run_dir\" \"$threads\" -- \"$@\" &\n"
    "pid=$!\n"
    "while :; do wait \"$pid\"; rc=$?; kill -0 \"$pid\" 2>/dev/null || break; done\n"
    "rec=\"$run_dir/.sweep/attempt-$attempt.slurm\"\n"
    "printf 'status %d\\njob %s_%s\\nhost %s\\nended_at %s\\n' \"$rc\" \"${SLURM_ARRAY_JOB_ID:-?}\" "
    "\"$SLURM_ARRAY_TASK_ID\" \"$(hostname)\" \"$(date +%s.%N)\" >\"$rec.tmp\" && mv -f \"$rec.tmp\" "
    "\"$rec\"\n"
    "exit \"$rc\"\n";

static volatile sig_atomic_t slurm_stop_sig;

static void on_stop(int sig)
{
    slurm_stop_sig = sig;
}

enum { T_UNKNOWN, T_QUEUED, T_RUNNING, T_ENDED, T_TIMEOUT };

struct task {
    long long job_id, attempt_id, array_id;
    long long slurm_job_id; /* 0: unknown */
    int task_index, attempt_no, scancelled;
    double submitted_at;
    char *run_dir, *hash;
    int sched;     /* T_* from the last squeue */
    int absent;    /* consecutive polls with neither an end record nor the scheduler knowing it */
    int timed_out; /* the scheduler said TIMEOUT at some point */
    int running_recorded;
};

struct srun {
    struct db *db;
    const struct slurm_opts *o;
    struct task *t;
    int nt, cap;
    int max_array;
    int blocked; /* an sbatch failed: submit nothing more */
    char *blocked_why;
    int lease_lost;
    char *runs_dir; /* absolute: DBNAME.runs */
    size_t n_done, n_failed;
};

__attribute__((format(printf, 2, 3))) static void say(struct srun *s, const char *fmt, ...)
{
    (void)s;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "sweep: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static int ensure_tables(struct db *db)
{
    return db_exec(db, slurm_ddl);
}

static int has_tables(struct db *db)
{
    sqlite3_stmt *st = db_stmt(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = "
                                   "'slurm_arrays'");
    int n = 0;
    if (st && sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int(st, 0);
    if (st) sqlite3_reset(st);
    return n > 0;
}

/* ---- running the SLURM commands ---- */

static char *find_tool(const char *name)
{
    const char *path = getenv("PATH");
    char *copy = xstrdup(path && *path ? path : "/usr/bin:/bin");
    char *res = NULL, *save = NULL;
    for (char *d = strtok_r(copy, ":", &save); d && !res; d = strtok_r(NULL, ":", &save)) {
        char *p = path_join(*d ? d : ".", name);
        if (access(p, X_OK) == 0)
            res = p;
        else
            free(p);
    }
    free(copy);
    return res;
}

/* tool: argv[0] is a command name looked up in PATH; stdout into *out; 0 when it exited 0 */
static int tool(char **argv, char **out, char **cause)
{
    char *exe = find_tool(argv[0]);
    if (!exe) return set_cause(cause, "%s: not found in PATH", argv[0]);
    char *name = argv[0];
    argv[0] = exe;
    char *o = NULL, *e = NULL;
    int status = 0;
    int rc = proc_capture(argv, 60, &o, &e, &status, cause);
    argv[0] = name;
    free(exe);
    if (rc == 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        char *st = proc_status_text(status);
        char *last = e ? e : xstrdup("");
        size_t n = strlen(last);
        while (n && (last[n - 1] == '\n' || last[n - 1] == ' '))
            last[--n] = '\0';
        set_cause(cause, "%s: %s: %s", name, st, last);
        free(st);
        rc = -1;
    }
    free(e);
    if (rc == 0 && out)
        *out = o;
    else
        free(o);
    return rc;
}

int slurm_available(char **cause)
{
    const char *need[] = {"sbatch", "squeue", "scancel", "scontrol"};
    for (size_t i = 0; i < sizeof need / sizeof *need; i++) {
        char *p = find_tool(need[i]);
        if (!p)
            return set_cause(cause,
                             "--backend slurm: %s is not in PATH (install slurm-client, or run on the "
                             "cluster's submit host)",
                             need[i]);
        free(p);
    }
    return 0;
}

/* MaxArraySize of `scontrol show config` (tasks get indices 0 .. MaxArraySize-1); 1001 when unreadable */
static int max_array_size(void)
{
    char *argv[] = {"scontrol", "show", "config", NULL}, *out = NULL, *cause = NULL;
    int n = 1001;
    if (tool(argv, &out, &cause) == 0) {
        const char *p = strstr(out, "MaxArraySize");
        if (p && (p = strchr(p, '='))) n = atoi(p + 1);
        if (n < 1) n = 1001;
    }
    free(out);
    free(cause);
    const char *e = getenv("SWEEP_SLURM_MAX_ARRAY"); /* tests: force chunking */
    if (e && atoi(e) > 0 && atoi(e) < n) n = atoi(e);
    return n;
}

/* seconds of a SLURM time spec (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S); -1 when not understood */
static double slurm_seconds(const char *t)
{
    if (!t || !*t) return -1;
    int d = 0, v[3] = {0, 0, 0}, nv = 0;
    const char *p = t, *dash = strchr(t, '-');
    if (dash) {
        d = atoi(t);
        p = dash + 1;
    }
    while (*p && nv < 3) {
        char *end;
        long x = strtol(p, &end, 10);
        if (end == p) return -1;
        v[nv++] = (int)x;
        p = *end == ':' ? end + 1 : end;
        if (*end != ':') break;
    }
    if (*p) return -1;
    if (dash) { /* D-H[:M[:S]] */
        return 86400.0 * d + 3600.0 * v[0] + 60.0 * v[1] + v[2];
    }
    if (nv == 1) return 60.0 * v[0];
    if (nv == 2) return 60.0 * v[0] + v[1];
    return 3600.0 * v[0] + 60.0 * v[1] + v[2];
}

/* ---- settings ---- */

int slurm_settings_save(struct db *db, const struct slurm_opts *o)
{
    if (ensure_tables(db) != 0 || db_begin(db) != 0) return -1;
    sqlite3_stmt *st = db_stmt(db, "INSERT OR REPLACE INTO slurm_config(id, partition, account, time_limit, "
                                   "throttle, updated_at) VALUES (1, ?, ?, ?, ?, ?)");
    if (!st) goto fail;
    if (o->partition) sqlite3_bind_text(st, 1, o->partition, -1, SQLITE_TRANSIENT);
    if (o->account) sqlite3_bind_text(st, 2, o->account, -1, SQLITE_TRANSIENT);
    if (o->time_limit) sqlite3_bind_text(st, 3, o->time_limit, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 4, o->throttle);
    sqlite3_bind_double(st, 5, now_wall());
    if (db_step_done(db, st) != 0 || db_commit(db) != 0) goto fail;
    return 0;
fail:
    db_rollback(db);
    return -1;
}

static char *col_dup(sqlite3_stmt *st, int i)
{
    return sqlite3_column_type(st, i) == SQLITE_NULL ? NULL
                                                     : xstrdup((const char *)sqlite3_column_text(st, i));
}

int slurm_settings_load(struct db *db, struct slurm_opts *o)
{
    if (!has_tables(db)) return 0;
    sqlite3_stmt *st = db_stmt(db, "SELECT partition, account, time_limit, throttle FROM slurm_config");
    if (!st) return -1;
    int rc = 0;
    if (sqlite3_step(st) == SQLITE_ROW) {
        o->partition = col_dup(st, 0);
        o->account = col_dup(st, 1);
        o->time_limit = col_dup(st, 2);
        o->throttle = sqlite3_column_int(st, 3);
        rc = 1;
    }
    sqlite3_reset(st);
    return rc;
}

void slurm_settings_free(struct slurm_opts *o)
{
    free((char *)o->partition);
    free((char *)o->account);
    free((char *)o->time_limit);
    o->partition = o->account = o->time_limit = NULL;
}

/* ---- paths and records ---- */

/* the task's own end record (.slurm): 0 with *status when present */
static int read_task_record(const char *run_dir, long long attempt_id, int *status)
{
    char *p = shim_file(run_dir, attempt_id, "slurm"), *text = NULL;
    size_t len;
    int rc = -1;
    if (read_file(p, &text, &len) == 0 && !strncmp(text, "status ", 7)) {
        *status = atoi(text + 7);
        rc = 0;
    }
    free(text);
    free(p);
    return rc;
}

static int has_file(const char *run_dir, long long attempt_id, const char *suffix)
{
    char *p = shim_file(run_dir, attempt_id, suffix);
    struct stat sb;
    int rc = stat(p, &sb) == 0;
    free(p);
    return rc;
}

/* ---- the live table ---- */

static void task_free(struct task *t)
{
    free(t->run_dir);
    free(t->hash);
}

/* every active attempt in scope (ours or left by any runner), with its array when it has one */
static int load_live(struct srun *s)
{
    sqlite3_stmt *st = db_stmt(
        s->db, "SELECT a.id, a.job_id, a.attempt_no, j.run_dir, j.hash, t.array_id, t.task_index, "
               "t.scancelled, sa.slurm_job_id, sa.submitted_at, a.state FROM attempts a "
               "JOIN jobs j ON j.id = a.job_id LEFT JOIN slurm_tasks t ON t.attempt_id = a.id "
               "LEFT JOIN slurm_arrays sa ON sa.id = t.array_id WHERE a.state IN ('launching', 'running') "
               "AND (?1 = 0 OR a.job_id IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1)) "
               "ORDER BY a.id");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, s->o->campaign_id);
    struct task *old = s->t; /* the counters of the previous polls are carried over by attempt */
    int nold = s->nt;
    s->t = NULL;
    s->nt = s->cap = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (s->nt == s->cap) {
            s->cap = s->cap ? 2 * s->cap : 64;
            s->t = xreallocarray(s->t, (size_t)s->cap, sizeof *s->t);
        }
        struct task *t = &s->t[s->nt++];
        memset(t, 0, sizeof *t);
        t->attempt_id = sqlite3_column_int64(st, 0);
        t->job_id = sqlite3_column_int64(st, 1);
        t->attempt_no = sqlite3_column_int(st, 2);
        t->run_dir = jobs_run_dir_abs(s->db, (const char *)sqlite3_column_text(st, 3));
        t->hash = xstrdup((const char *)sqlite3_column_text(st, 4));
        t->array_id = sqlite3_column_int64(st, 5); /* 0: not a SLURM attempt */
        t->task_index = sqlite3_column_int(st, 6);
        t->scancelled = sqlite3_column_int(st, 7);
        t->slurm_job_id = sqlite3_column_int64(st, 8);
        t->submitted_at = sqlite3_column_double(st, 9);
        t->running_recorded = !strcmp((const char *)sqlite3_column_text(st, 10), "running");
        for (int i = 0; i < nold; i++)
            if (old[i].attempt_id == t->attempt_id) {
                t->absent = old[i].absent;
                t->timed_out = old[i].timed_out;
                t->sched = old[i].sched;
            }
    }
    sqlite3_reset(st);
    for (int i = 0; i < nold; i++)
        task_free(&old[i]);
    free(old);
    return 0;
}

/* ---- recording ends (inside the caller's transaction) ---- */

static int set_attempt(struct srun *s, struct task *t, const char *state, const struct shim_exit *ex,
                       const char *reason, const char *tail)
{
    sqlite3_stmt *st =
        db_stmt(s->db, "UPDATE attempts SET state = ?, ended_at = ?, exit_code = ?, term_signal = ?, "
                       "reason = ?, wall_s = ?, user_s = ?, sys_s = ?, maxrss_kb = ?, stderr_tail = ? "
                       "WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_text(st, 1, state, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, ex && ex->ended_at > 0 ? ex->ended_at : now_wall());
    if (ex && ex->exited) sqlite3_bind_int(st, 3, ex->code);
    if (ex && !ex->exited) sqlite3_bind_int(st, 4, ex->signal);
    sqlite3_bind_text(st, 5, reason, -1, SQLITE_TRANSIENT);
    if (ex) {
        sqlite3_bind_double(st, 6, ex->wall_s);
        sqlite3_bind_double(st, 7, ex->user_s);
        sqlite3_bind_double(st, 8, ex->sys_s);
        sqlite3_bind_int64(st, 9, ex->maxrss_kb);
    }
    if (tail && *tail) sqlite3_bind_text(st, 10, tail, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 11, t->attempt_id);
    return db_step_done(s->db, st);
}

static int job_info(struct srun *s, long long job_id, int *failures, int *max_attempts, int *cancelled)
{
    sqlite3_stmt *st = db_stmt(s->db, "SELECT failures, max_attempts, state FROM jobs WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, job_id);
    if (sqlite3_step(st) != SQLITE_ROW) {
        sqlite3_reset(st);
        return db_fail(s->db, "job %lld vanished", job_id);
    }
    *failures = sqlite3_column_int(st, 0);
    *max_attempts = sqlite3_column_int(st, 1);
    *cancelled = !strcmp((const char *)sqlite3_column_text(st, 2), "cancelled");
    sqlite3_reset(st);
    return 0;
}

/* summary.yaml and the profiles, as the local backend: 0 ingested, 1 missing or garbage (nothing stored, the
 * summary set aside), -1 db error */
static int ingest(struct srun *s, struct task *t, char **cause)
{
    return ingest_run(s->db, t->job_id, t->attempt_id, t->run_dir, NULL, cause);
}

static char *last_line_of(const char *text)
{
    if (!text) return xstrdup("");
    const char *end = text + strlen(text);
    while (end > text && (end[-1] == '\n' || end[-1] == ' '))
        end--;
    const char *b = end;
    while (b > text && b[-1] != '\n')
        b--;
    return xstrndup(b, (size_t)(end - b));
}

/* record the end of t: have_ex (the shim's exit record), else task_status from the .slurm record
 * (have_status), else lost. 0, or -1 on a database error. */
static int record_end(struct srun *s, struct task *t, int have_ex, const struct shim_exit *ex,
                      int have_status, int task_status)
{
    int failures = 0, max_att = 1, cancelled = 0, count = 0, rc = -1;
    if (job_info(s, t->job_id, &failures, &max_att, &cancelled) != 0) return -1;
    char *err = shim_file(t->run_dir, t->attempt_id, "err");
    char *tail = read_file_tail(err, 2000);
    char *last = last_line_of(tail);
    char *reason = NULL, *message = NULL, *cause = NULL;
    const char *astate = NULL;
    char label[32];
    snprintf(label, sizeof label, "%.8s", t->hash);
    free(err);
    int walltime = has_file(t->run_dir, t->attempt_id, "walltime") || t->timed_out;
    if (!have_ex) {
        if (have_status && (task_status == SHIM_EXIT_BUSY || task_status == SHIM_EXIT_SETUP)) {
            reason =
                xasprintf("the task could not start the shim (status %d): %s", task_status,
                          task_status == SHIM_EXIT_BUSY ? "run directory held by another process" : last);
            if (set_attempt(s, t, "launch_failed", NULL, reason, tail) != 0) goto done;
            message = xasprintf("not started: %s", reason);
            if (jobs_end_running(s->db, t->job_id, cancelled ? "cancelled" : "pending", 0, message,
                                 now_wall() + 10) != 0)
                goto done;
            say(s, "%s: could not start on the cluster: %s", label, reason);
            rc = 0;
            goto done;
        }
        if (ingest_summary_exists(t->run_dir)) { /* finished, record lost: the summary is what counts */
            int ig = ingest(s, t, &cause);
            if (ig < 0) goto done;
            if (ig == 0) {
                if (set_attempt(s, t, "done", NULL, "finished (summary.yaml) without an exit record", tail) ||
                    jobs_end_running(s->db, t->job_id, "done", 0, NULL, 0))
                    goto done;
                s->n_done++;
                rc = 0;
                goto done;
            }
        }
        reason = xstrdup(cancelled ? "cancelled before it ran" : "the task ended without an exit record");
        if (set_attempt(s, t, cancelled ? "cancelled" : "lost", NULL, reason, tail) ||
            jobs_end_running(s->db, t->job_id, "pending", 0, "resuming: the previous attempt was lost", 0))
            goto done;
        if (!cancelled) say(s, "%s: attempt %d lost on the cluster; will resume", label, t->attempt_no);
        rc = 0;
        goto done;
    }
    if (ex->exited && ex->code == 0) {
        int ig = ingest(s, t, &cause);
        if (ig < 0) goto done;
        if (ig == 0) {
            if (set_attempt(s, t, cancelled ? "cancelled" : "done", ex, "finished", tail) ||
                jobs_end_running(s->db, t->job_id, "done", 0, NULL, 0))
                goto done;
            s->n_done++;
            if (!s->o->quiet)
                say(s, "%s: done in %.1f s (slurm %lld_%d)", label, ex->wall_s, t->slurm_job_id,
                    t->task_index);
            rc = 0;
            goto done;
        }
        reason = xasprintf("exit 0 but %s", cause);
        astate = "crashed";
        count = 1;
    } else if (cancelled) {
        if (set_attempt(s, t, "cancelled", ex, "cancelled by sweep cancel (scancel)", tail) != 0) goto done;
        say(s, "%s: cancelled", label);
        rc = 0;
        goto done;
    } else {
        const enum end_cause why = walltime ? END_WALLTIME : END_NONE;
        const int sig = ex->exited ? 0 : ex->signal;
        const struct attempt_end e =
            jobs_classify_end(ex->exited, ex->code, sig, last, why, 0, 0, " (scancel?)");
        reason = e.reason, astate = e.state, count = e.count;
        if (e.fatal) {
            if (set_attempt(s, t, "failed", ex, reason, tail) ||
                jobs_end_running(s->db, t->job_id, "failed", 0, reason, 0))
                goto done;
            s->n_failed++;
            say(s, "%s: failed: %s", label, reason);
            rc = 0;
            goto done;
        }
    }
    const char *jstate = jobs_resumable_end(count, failures, max_att, reason, &message);
    if (!strcmp(jstate, "failed")) {
        s->n_failed++;
        say(s, "%s: failed: %s", label, message);
    } else {
        say(s, "%s: %s; will resume (attempt %d)", label, reason, t->attempt_no);
    }
    if (set_attempt(s, t, astate, ex, reason, tail) ||
        jobs_end_running(s->db, t->job_id, jstate, count, message, 0))
        goto done;
    rc = 0;
done:
    free(tail);
    free(last);
    free(reason);
    free(message);
    free(cause);
    return rc;
}

/* ---- polling ---- */

static int state_code(const char *st)
{
    if (!strcmp(st, "PENDING") || !strcmp(st, "REQUEUED") || !strcmp(st, "CONFIGURING") ||
        !strcmp(st, "SUSPENDED") || !strcmp(st, "REQUEUE_HOLD") || !strcmp(st, "RESV_DEL_HOLD"))
        return T_QUEUED;
    if (!strcmp(st, "RUNNING") || !strcmp(st, "COMPLETING") || !strcmp(st, "STAGE_OUT") ||
        !strcmp(st, "SIGNALING") || !strcmp(st, "RESIZING"))
        return T_RUNNING;
    if (!strcmp(st, "TIMEOUT") || !strcmp(st, "DEADLINE")) return T_TIMEOUT;
    return T_ENDED;
}

/* one squeue call for the live arrays: sets t->sched. -1 when squeue failed (nothing is concluded). */
static int poll_scheduler(struct srun *s)
{
    struct sbuf names = {0};
    sqlite3_stmt *st = db_stmt(s->db, "SELECT DISTINCT sa.name FROM slurm_arrays sa JOIN slurm_tasks t ON "
                                      "t.array_id = sa.id JOIN attempts a ON a.id = t.attempt_id WHERE "
                                      "a.state IN ('launching', 'running')");
    if (!st) return -1;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (names.len) sbuf_addc(&names, ',');
        sbuf_add(&names, (const char *)sqlite3_column_text(st, 0));
    }
    sqlite3_reset(st);
    for (int i = 0; i < s->nt; i++)
        s->t[i].sched = T_UNKNOWN;
    if (!names.len) {
        sbuf_free(&names);
        return 0;
    }
    char *nameopt = xasprintf("--name=%s", names.s);
    char *argv[] = {"squeue", "-h", "-r", "-t", "all", nameopt, "-o", "%F|%K|%T", NULL};
    char *out = NULL, *cause = NULL;
    int rc = tool(argv, &out, &cause);
    free(nameopt);
    sbuf_free(&names);
    if (rc != 0) {
        say(s, "squeue failed (%s); relying on the run directories", cause);
        free(cause);
        return -1;
    }
    for (char *save = NULL, *ln = strtok_r(out, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
        long long jid = atoll(ln);
        char *p = strchr(ln, '|');
        if (!p) continue;
        int idx = atoi(p + 1);
        char *q = strchr(p + 1, '|');
        if (!q) continue;
        int code = state_code(q + 1);
        for (int i = 0; i < s->nt; i++) {
            struct task *t = &s->t[i];
            if (t->array_id && t->slurm_job_id == jid && t->task_index == idx) {
                t->sched = code;
                if (code == T_TIMEOUT) t->timed_out = 1;
            }
        }
    }
    free(out);
    return 0;
}

/* ---- submission ---- */

static char *array_name(struct srun *s, long long array_row)
{
    char *key = xasprintf("%s\n%lld\n%.0f", db_path(s->db), array_row, now_wall());
    char hex[65];
    sha256_hex(key, strlen(key), hex);
    free(key);
    return xasprintf("sweep-%.12s", hex);
}

struct argv_ctx {
    struct sbuf *b;
    int has_seed;
};

static void add_param(void *vctx, const char *name, const char *text)
{
    struct argv_ctx *c = vctx;
    sbuf_addc(c->b, ' ');
    char *opt = xasprintf("--%s", name);
    sbuf_add_shell_word(c->b, opt);
    free(opt);
    sbuf_addc(c->b, ' ');
    sbuf_add_shell_word(c->b, text);
    if (!strcmp(name, "seed")) c->has_seed = 1;
}

/* the dem command of the local backend (runner.c claim_jobs), shell-quoted */
static char *dem_command(struct srun *s, const char *scene, const char *params, int has_seed, long long seed,
                         const char *run_dir, int threads, int *resumed)
{
    struct sbuf b = {0};
    sbuf_add_shell_word(&b, s->o->dem);
    char *ck = path_join(run_dir, "checkpoint.h5");
    struct stat sb;
    *resumed = stat(ck, &sb) == 0;
    free(ck);
    if (*resumed) { /* the thread count is this attempt's allocation, not the first attempt's */
        sbuf_add(&b, " resume ");
        sbuf_add_shell_word(&b, run_dir);
        sbuf_addf(&b, " --threads %d", threads);
        return sbuf_take(&b);
    }
    sbuf_addc(&b, ' ');
    sbuf_add_shell_word(&b, scene);
    sbuf_add(&b, " --out ");
    sbuf_add_shell_word(&b, run_dir);
    struct argv_ctx c = {&b, 0};
    if (canon_params_each(params, add_param, &c) != 0) {
        sbuf_free(&b);
        return NULL;
    }
    if (!c.has_seed && has_seed) sbuf_addf(&b, " --seed %lld", seed);
    sbuf_addf(&b, " --threads %d", threads);
    return sbuf_take(&b);
}

/* claim up to max pending jobs into one new array (inside a transaction). *array_row 0: nothing pending */
static int claim_array(struct srun *s, int max, long long *array_row, char **manifest_text, int *ntasks,
                       int *cpus)
{
    struct db *db = s->db;
    double now = now_wall();
    *array_row = 0;
    *ntasks = 0;
    *cpus = 1;
    *manifest_text = NULL;
    sqlite3_stmt *st =
        db_stmt(db, "SELECT id, hash, scene, params, seed, run_dir, attempts, threads FROM jobs "
                    "WHERE state = 'pending' AND (not_before IS NULL OR not_before <= ?1) AND (?2 = 0 OR id "
                    "IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?2)) ORDER BY id LIMIT ?3");
    if (!st) return -1;
    sqlite3_bind_double(st, 1, now);
    sqlite3_bind_int64(st, 2, s->o->campaign_id);
    sqlite3_bind_int(st, 3, max);
    struct row {
        long long id, seed;
        int has_seed, attempts, threads;
        char *hash, *scene, *params, *run_dir;
    } *rows = NULL;
    int n = 0, rc = -1;
    while (sqlite3_step(st) == SQLITE_ROW) {
        rows = xreallocarray(rows, (size_t)n + 1, sizeof *rows);
        struct row *r = &rows[n++];
        r->id = sqlite3_column_int64(st, 0);
        r->hash = xstrdup((const char *)sqlite3_column_text(st, 1));
        r->scene = xstrdup((const char *)sqlite3_column_text(st, 2));
        r->params = xstrdup((const char *)sqlite3_column_text(st, 3));
        r->has_seed = sqlite3_column_type(st, 4) != SQLITE_NULL;
        r->seed = sqlite3_column_int64(st, 4);
        r->run_dir = jobs_run_dir_abs(db, (const char *)sqlite3_column_text(st, 5));
        r->attempts = sqlite3_column_int(st, 6);
        r->threads = sqlite3_column_type(st, 7) == SQLITE_NULL ? s->o->threads : sqlite3_column_int(st, 7);
    }
    sqlite3_reset(st);
    if (n == 0) {
        free(rows);
        return 0;
    }
    st = db_stmt(db, "INSERT INTO slurm_arrays(name, n_tasks, manifest, runner_id, state, created_at) "
                     "VALUES ('?', ?, '', ?, 'submitting', ?)");
    if (!st) goto out;
    sqlite3_bind_int(st, 1, n);
    sqlite3_bind_int64(st, 2, s->o->runner_id);
    sqlite3_bind_double(st, 3, now);
    if (db_step_done(db, st) != 0) goto out;
    long long aid = sqlite3_last_insert_rowid(db_sql(db));
    char *name = array_name(s, aid);
    char *manifest = xasprintf("%s/.slurm/%s.manifest", s->runs_dir, name);
    st = db_stmt(db, "UPDATE slurm_arrays SET name = ?, manifest = ? WHERE id = ?");
    if (!st) {
        free(name);
        free(manifest);
        goto out;
    }
    sqlite3_bind_text(st, 1, name, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, manifest, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 3, aid);
    free(name);
    free(manifest);
    if (db_step_done(db, st) != 0) goto out;
    char host[256];
    proc_hostname(host);
    struct sbuf m = {0};
    for (int i = 0; i < n; i++) {
        struct row *r = &rows[i];
        int resumed = 0;
        char *cmd =
            dem_command(s, r->scene, r->params, r->has_seed, r->seed, r->run_dir, r->threads, &resumed);
        if (!cmd || strpbrk(r->run_dir, "\t\n")) {
            free(cmd);
            sbuf_free(&m);
            db_fail(db, "job %lld: malformed parameters or a run directory with a tab or newline", r->id);
            goto out;
        }
        if (r->threads > *cpus) *cpus = r->threads;
        sqlite3_stmt *u =
            db_stmt(db, "UPDATE jobs SET state = 'running', attempts = attempts + 1, not_before = "
                        "NULL, message = 'queued on SLURM', started_at = coalesce(started_at, ?1), "
                        "state_changed_at = ?1 WHERE id = ?2 AND state = 'pending'");
        int bad = !u;
        if (u) {
            sqlite3_bind_double(u, 1, now);
            sqlite3_bind_int64(u, 2, r->id);
            bad = db_step_done(db, u) != 0;
        }
        if (!bad &&
            (u = db_stmt(db,
                         "INSERT INTO attempts(job_id, attempt_no, runner_id, state, resumed, host, "
                         "command_line, dem_version, started_at) VALUES (?,?,?,'launching',?,?,?,?,?)"))) {
            sqlite3_bind_int64(u, 1, r->id);
            sqlite3_bind_int(u, 2, r->attempts + 1);
            sqlite3_bind_int64(u, 3, s->o->runner_id);
            sqlite3_bind_int(u, 4, resumed);
            sqlite3_bind_text(u, 5, host, -1, SQLITE_TRANSIENT);
            sqlite3_bind_text(u, 6, cmd, -1, SQLITE_TRANSIENT);
            sqlite3_bind_text(u, 7, s->o->dem_version, -1, SQLITE_TRANSIENT);
            sqlite3_bind_double(u, 8, now);
            bad = db_step_done(db, u) != 0;
        } else
            bad = 1;
        long long attempt = sqlite3_last_insert_rowid(db_sql(db));
        if (!bad &&
            (u = db_stmt(db, "INSERT INTO slurm_tasks(attempt_id, array_id, task_index) VALUES (?,?,?)"))) {
            sqlite3_bind_int64(u, 1, attempt);
            sqlite3_bind_int64(u, 2, aid);
            sqlite3_bind_int(u, 3, i);
            bad = db_step_done(db, u) != 0;
        } else
            bad = 1;
        if (bad) {
            free(cmd);
            sbuf_free(&m);
            goto out;
        }
        sbuf_addf(&m, "%lld\t%s\t%d\t%s\n", attempt, r->run_dir, r->threads, cmd);
        free(cmd);
    }
    *array_row = aid;
    *ntasks = n;
    *manifest_text = sbuf_take(&m);
    rc = 0;
out:
    for (int i = 0; i < n; i++) {
        free(rows[i].hash);
        free(rows[i].scene);
        free(rows[i].params);
        free(rows[i].run_dir);
    }
    free(rows);
    return rc;
}

/* the manifest of an array, rebuilt from the database (after a crash between claim and sbatch) */
static char *manifest_from_db(struct srun *s, long long aid)
{
    sqlite3_stmt *st =
        db_stmt(s->db, "SELECT t.attempt_id, j.run_dir, coalesce(j.threads, ?2), a.command_line "
                       "FROM slurm_tasks t JOIN attempts a ON a.id = t.attempt_id JOIN jobs j "
                       "ON j.id = a.job_id WHERE t.array_id = ?1 ORDER BY t.task_index");
    if (!st) return NULL;
    sqlite3_bind_int64(st, 1, aid);
    sqlite3_bind_int(st, 2, s->o->threads);
    struct sbuf m = {0};
    while (sqlite3_step(st) == SQLITE_ROW) {
        char *rd = jobs_run_dir_abs(s->db, (const char *)sqlite3_column_text(st, 1));
        sbuf_addf(&m, "%lld\t%s\t%d\t%s\n", (long long)sqlite3_column_int64(st, 0), rd,
                  sqlite3_column_int(st, 2), (const char *)sqlite3_column_text(st, 3));
        free(rd);
    }
    sqlite3_reset(st);
    return sbuf_take(&m);
}

/* squeue --name: the SLURM job id of the array called name, 0 when the scheduler does not know it */
static long long find_by_name(const char *name, int *failed)
{
    char *nameopt = xasprintf("--name=%s", name), *out = NULL, *cause = NULL;
    char *argv[] = {"squeue", "-h", "-t", "all", nameopt, "-o", "%F", NULL};
    long long id = 0;
    *failed = tool(argv, &out, &cause) != 0;
    if (!*failed) id = atoll(out);
    free(out);
    free(cause);
    free(nameopt);
    return id;
}

/* write the files of array aid and sbatch it; records the id (own transaction). 0 submitted, -1 failed */
static int submit(struct srun *s, long long aid, const char *manifest_text, int ntasks, int cpus)
{
    struct db *db = s->db;
    char *name = NULL, *manifest = NULL, *script = NULL, *outpat = NULL, *cause = NULL, *out = NULL;
    int rc = -1;
    sqlite3_stmt *st = db_stmt(db, "SELECT name, manifest FROM slurm_arrays WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, aid);
    if (sqlite3_step(st) == SQLITE_ROW) {
        name = xstrdup((const char *)sqlite3_column_text(st, 0));
        manifest = xstrdup((const char *)sqlite3_column_text(st, 1));
    }
    sqlite3_reset(st);
    if (!name) return -1;
    char *dir = path_dirname(manifest);
    script = xasprintf("%s/task.sh", dir);
    outpat = xasprintf("%s/%s-%%a.out", dir, name);
    long long jid = 0;
    if (mkdir_p(dir) != 0 || write_file_atomic(manifest, manifest_text, strlen(manifest_text)) != 0 ||
        write_file_atomic(script, batch_script, sizeof batch_script - 1) != 0 || chmod(script, 0755) != 0) {
        cause = xasprintf("cannot write the manifest or batch script in %s: %s", dir, strerror(errno));
    } else {
        char arr[64], cpt[32], sig[48];
        if (s->o->throttle > 0)
            snprintf(arr, sizeof arr, "--array=0-%d%%%d", ntasks - 1, s->o->throttle);
        else
            snprintf(arr, sizeof arr, "--array=0-%d", ntasks - 1);
        snprintf(cpt, sizeof cpt, "--cpus-per-task=%d", cpus);
        /* the warning before the time limit: SWEEP_SLURM_SIGNAL_S, else a tenth of the limit within
         * [60, 600] s (SLURM delivers it up to ~30 s late: keep it well inside a short limit) */
        double lim = slurm_seconds(s->o->time_limit), lead = lim > 0 ? lim / 10 : 300;
        if (lead < 60) lead = 60;
        if (lead > 600) lead = 600;
        if (lim > 0 && lead > lim / 2) lead = lim / 2;
        const char *e = getenv("SWEEP_SLURM_SIGNAL_S");
        if (e && atoi(e) > 0) lead = atoi(e);
        snprintf(sig, sizeof sig, "--signal=B:USR1@%d", (int)lead);
        char *jn = xasprintf("--job-name=%s", name), *op = xasprintf("--output=%s", outpat);
        char *cd = xasprintf("--chdir=%s", dir);
        char *part = s->o->partition ? xasprintf("--partition=%s", s->o->partition) : NULL;
        char *acc = s->o->account ? xasprintf("--account=%s", s->o->account) : NULL;
        char *tim = s->o->time_limit ? xasprintf("--time=%s", s->o->time_limit) : NULL;
        char *argv[20];
        int k = 0;
        argv[k++] = "sbatch";
        argv[k++] = "--parsable";
        argv[k++] = "--no-requeue";
        argv[k++] = jn;
        argv[k++] = arr;
        argv[k++] = cpt;
        argv[k++] = "--ntasks=1";
        argv[k++] = sig;
        argv[k++] = op;
        argv[k++] = cd;
        if (part) argv[k++] = part;
        if (acc) argv[k++] = acc;
        if (tim) argv[k++] = tim;
        argv[k++] = script;
        argv[k++] = manifest;
        argv[k++] = (char *)s->o->self_exe;
        argv[k] = NULL;
        if (tool(argv, &out, &cause) == 0) jid = atoll(out);
        if (jid > 0 && getenv("SWEEP_SLURM_CRASH_AFTER_SBATCH")) _exit(98); /* tests: die before recording */
        if (jid <= 0) { /* did it go through anyway (a timeout, a garbled reply)? */
            int failed;
            jid = find_by_name(name, &failed);
        }
        free(jn);
        free(op);
        free(cd);
        free(part);
        free(acc);
        free(tim);
    }
    free(dir);
    if (db_begin(db) != 0) goto done;
    if (jid > 0) {
        st = db_stmt(db, "UPDATE slurm_arrays SET slurm_job_id = ?, state = 'submitted', submitted_at = ? "
                         "WHERE id = ?");
        if (!st) goto rollback;
        sqlite3_bind_int64(st, 1, jid);
        sqlite3_bind_double(st, 2, now_wall());
        sqlite3_bind_int64(st, 3, aid);
        if (db_step_done(db, st) != 0) goto rollback;
        if (!s->o->quiet)
            say(s, "submitted array %lld (%s): %d task(s)%s", jid, name, ntasks,
                s->o->throttle > 0 ? ", throttled" : "");
        rc = 0;
    } else {
        say(s, "sbatch failed: %s", cause ? cause : "no job id");
        st = db_stmt(db, "UPDATE slurm_arrays SET state = 'failed', message = ? WHERE id = ?");
        if (!st) goto rollback;
        sqlite3_bind_text(st, 1, cause ? cause : "no job id", -1, SQLITE_TRANSIENT);
        sqlite3_bind_int64(st, 2, aid);
        if (db_step_done(db, st) != 0) goto rollback;
        const char *sql[] = {
            "UPDATE attempts SET state = 'launch_failed', ended_at = ?1, reason = 'sbatch failed' WHERE id "
            "IN "
            "(SELECT attempt_id FROM slurm_tasks WHERE array_id = ?2) AND state = 'launching'",
            "UPDATE jobs SET state = 'pending', message = 'not started: sbatch failed', state_changed_at = "
            "?1 "
            "WHERE state = 'running' AND id IN (SELECT a.job_id FROM attempts a JOIN slurm_tasks t ON "
            "t.attempt_id = a.id WHERE t.array_id = ?2)"};
        for (int i = 0; i < 2; i++) {
            st = db_stmt(db, sql[i]);
            if (!st) goto rollback;
            sqlite3_bind_double(st, 1, now_wall());
            sqlite3_bind_int64(st, 2, aid);
            if (db_step_done(db, st) != 0) goto rollback;
        }
        s->blocked = 1;
        free(s->blocked_why);
        s->blocked_why = xasprintf("sbatch failed: %s", cause ? cause : "no job id");
    }
    if (db_commit(db) != 0) goto rollback;
    goto done;
rollback:
    db_rollback(db);
done:
    free(name);
    free(manifest);
    free(script);
    free(outpat);
    free(cause);
    free(out);
    return rc;
}

/* arrays left 'submitting' by a dead runner: find them by name, else by their tasks' files, else submit */
static int reconcile_arrays(struct srun *s)
{
    sqlite3_stmt *st =
        db_stmt(s->db, "SELECT id, name, n_tasks FROM slurm_arrays WHERE state = 'submitting'");
    if (!st) return -1;
    long long *ids = NULL;
    int n = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        ids = xreallocarray(ids, (size_t)n + 1, sizeof *ids);
        ids[n++] = sqlite3_column_int64(st, 0);
    }
    sqlite3_reset(st);
    int rc = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        char *name = NULL;
        int ntasks = 0;
        st = db_stmt(s->db, "SELECT name, n_tasks FROM slurm_arrays WHERE id = ?");
        if (!st) {
            rc = -1;
            break;
        }
        sqlite3_bind_int64(st, 1, ids[i]);
        if (sqlite3_step(st) == SQLITE_ROW) {
            name = xstrdup((const char *)sqlite3_column_text(st, 0));
            ntasks = sqlite3_column_int(st, 1);
        }
        sqlite3_reset(st);
        if (!name) continue;
        int failed = 0;
        long long jid = find_by_name(name, &failed);
        int seen = 0; /* any task left a file: it was submitted (the scheduler may have forgotten it) */
        if (!jid) {
            for (int k = 0; k < s->nt && !seen; k++)
                if (s->t[k].array_id == ids[i])
                    seen = has_file(s->t[k].run_dir, s->t[k].attempt_id, "start") ||
                           has_file(s->t[k].run_dir, s->t[k].attempt_id, "slurm");
        }
        if (failed && !jid) {
            say(s, "cannot ask squeue about array %s; not resubmitting it now", name);
            rc = -1;
        } else if (jid || seen) {
            if (db_begin(s->db) != 0 ||
                !(st = db_stmt(s->db, "UPDATE slurm_arrays SET state = 'submitted', slurm_job_id = ?, "
                                      "submitted_at = coalesce(submitted_at, ?) WHERE id = ?"))) {
                db_rollback(s->db);
                rc = -1;
            } else {
                if (jid) sqlite3_bind_int64(st, 1, jid);
                sqlite3_bind_double(st, 2, now_wall());
                sqlite3_bind_int64(st, 3, ids[i]);
                if (db_step_done(s->db, st) != 0 || db_commit(s->db) != 0) {
                    db_rollback(s->db);
                    rc = -1;
                } else
                    say(s, "array %s was submitted before the previous runner died (job %lld); adopted", name,
                        jid);
            }
        } else {
            char *m = manifest_from_db(s, ids[i]);
            say(s, "array %s was never submitted; submitting it now", name);
            if (m) submit(s, ids[i], m, ntasks, s->o->threads);
            free(m);
        }
        free(name);
    }
    free(ids);
    return rc;
}

/* ---- the loop ---- */

static int scope_active(struct srun *s, long long *pending, long long *running)
{
    sqlite3_stmt *st =
        db_stmt(s->db, "SELECT sum(state = 'pending'), sum(state = 'running') FROM jobs WHERE ?1 = 0 "
                       "OR id IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1)");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, s->o->campaign_id);
    *pending = *running = 0;
    if (sqlite3_step(st) == SQLITE_ROW) {
        *pending = sqlite3_column_int64(st, 0);
        *running = sqlite3_column_int64(st, 1);
    }
    sqlite3_reset(st);
    return 0;
}

static void scancel_task(struct srun *s, struct task *t)
{
    if (!t->slurm_job_id) return;
    char id[64], *cause = NULL;
    snprintf(id, sizeof id, "%lld_%d", t->slurm_job_id, t->task_index);
    char *argv[] = {"scancel", id, NULL};
    if (tool(argv, NULL, &cause) != 0) say(s, "scancel %s: %s", id, cause);
    free(cause);
}

/* one poll: end records, scheduler, cancellations, then one transaction recording everything */
static int poll_once(struct srun *s)
{
    struct db *db = s->db;
    if (load_live(s) != 0) return -1;
    int sq = poll_scheduler(s);
    /* cancellations asked with `sweep cancel` while we run */
    sqlite3_stmt *st = db_stmt(db, "SELECT state FROM jobs WHERE id = ?");
    if (!st) return -1;
    for (int i = 0; i < s->nt; i++) {
        struct task *t = &s->t[i];
        if (!t->array_id || t->scancelled) continue;
        sqlite3_bind_int64(st, 1, t->job_id);
        int c =
            sqlite3_step(st) == SQLITE_ROW && !strcmp((const char *)sqlite3_column_text(st, 0), "cancelled");
        sqlite3_reset(st);
        if (c) {
            scancel_task(s, t);
            t->scancelled = 2; /* recorded below */
        }
    }
    if (db_begin(db) != 0) return -1;
    for (int i = 0; i < s->nt; i++) {
        struct task *t = &s->t[i];
        struct shim_exit ex;
        int status = 0;
        int have_ex = shim_read_exit(t->run_dir, t->attempt_id, &ex) == 0;
        int have_rec = read_task_record(t->run_dir, t->attempt_id, &status) == 0;
        int ended = have_ex || have_rec;
        if (!ended && t->array_id) {
            /* no end record: only a scheduler that no longer knows the task, three polls in a row, ends it */
            int absent_now =
                sq == 0 && (t->sched == T_UNKNOWN || t->sched == T_ENDED || t->sched == T_TIMEOUT);
            if (absent_now && t->sched == T_UNKNOWN && now_wall() - t->submitted_at < 10) absent_now = 0;
            t->absent = absent_now ? t->absent + 1 : 0;
            ended = t->absent >= 3;
        } else if (!ended && !t->array_id) {
            ended = !shim_dir_busy(t->run_dir); /* a local attempt left behind: gone when its lock is free */
        }
        if (t->scancelled == 2) {
            sqlite3_stmt *u = db_stmt(db, "UPDATE slurm_tasks SET scancelled = 1 WHERE attempt_id = ?");
            if (!u) goto fail;
            sqlite3_bind_int64(u, 1, t->attempt_id);
            if (db_step_done(db, u) != 0) goto fail;
            t->scancelled = 1;
        }
        if (ended) {
            if (record_end(s, t, have_ex, &ex, have_rec, status) != 0) goto fail;
            continue;
        }
        if (!t->running_recorded && (t->sched == T_RUNNING || has_file(t->run_dir, t->attempt_id, "start"))) {
            struct shim_start ss;
            int have_ss = shim_read_start(t->run_dir, t->attempt_id, &ss) == 0;
            sqlite3_stmt *u =
                db_stmt(db, "UPDATE attempts SET state = 'running', pid = ?, pgid = ?, host = "
                            "coalesce(?, host), started_at = coalesce(?, started_at) WHERE id = ? "
                            "AND state = 'launching'");
            if (!u) goto fail;
            if (have_ss) {
                sqlite3_bind_int(u, 1, ss.pid);
                sqlite3_bind_int(u, 2, ss.pgid);
                sqlite3_bind_text(u, 3, ss.host, -1, SQLITE_TRANSIENT);
                sqlite3_bind_double(u, 4, ss.started_at);
            }
            sqlite3_bind_int64(u, 5, t->attempt_id);
            if (db_step_done(db, u) != 0) goto fail;
        }
    }
    int lost = db_heartbeat(db, s->o->runner_id);
    if (lost < 0) goto fail;
    if (lost) s->lease_lost = 1;
    if (db_commit(db) != 0) goto fail;
    return 0;
fail:
    db_rollback(db);
    return -1;
}

int slurm_run(struct db *db, const struct slurm_opts *o)
{
    struct srun s = {0};
    s.db = db;
    s.o = o;
    slurm_stop_sig = 0;
    struct sigaction sa = {0}, old_int, old_term, old_hup;
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGHUP, &sa, &old_hup);
    int status = RUN_OK;
    double poll_s = 10;
    const char *e = getenv("SWEEP_SLURM_POLL_S");
    if (e && atof(e) > 0) poll_s = atof(e);
    if (poll_s < 0.2) poll_s = 0.2;
    char *stem = jobs_run_dir(db_path(db), "0000000000000000");
    char *rel = path_dirname(stem);
    s.runs_dir = jobs_run_dir_abs(db, rel);
    free(rel);
    free(stem);
    if (ensure_tables(db) != 0 || load_live(&s) != 0) {
        say(&s, "slurm: %s", db_errmsg(db));
        status = RUN_DB_ERROR;
        goto out;
    }
    s.max_array = max_array_size();
    if (reconcile_arrays(&s) != 0) {
        say(&s, "slurm: cannot reconcile the arrays of the previous runner: %s", db_errmsg(db));
        status = RUN_DB_ERROR;
        goto out;
    }
    if (!o->quiet)
        say(&s, "slurm backend: MaxArraySize %d, throttle %d, poll every %.1f s", s.max_array, o->throttle,
            poll_s);
    double db_fail_since = 0;
    for (;;) {
        if (slurm_stop_sig) {
            say(&s, "%s: leaving the submitted arrays on the cluster; `sweep resume` adopts them",
                strsignal(slurm_stop_sig));
            status = RUN_INTERRUPTED;
            break;
        }
        if (poll_once(&s) != 0) {
            if (!db_fail_since) {
                db_fail_since = now_wall();
                say(&s, "cannot write the database (%s); tasks keep running, retrying", db_errmsg(db));
            } else if (now_wall() - db_fail_since > 60) {
                status = RUN_DB_ERROR;
                break;
            }
        } else {
            db_fail_since = 0;
            if (s.lease_lost) {
                say(&s, "lost the lease on %s to another runner; stopping", db_path(db));
                status = RUN_FAILED;
                break;
            }
            if (load_live(&s) != 0) goto dberr;
            int live = 0;
            for (int i = 0; i < s.nt; i++)
                live += s.t[i].array_id != 0;
            /* submit: everything pending, in chunks of MaxArraySize; with a throttle, one array at a time */
            while (!s.blocked && !slurm_stop_sig && !(o->throttle > 0 && live > 0)) {
                long long aid = 0;
                char *m = NULL;
                int ntasks = 0, cpus = 1;
                if (db_begin(db) != 0) goto dberr;
                if (claim_array(&s, s.max_array, &aid, &m, &ntasks, &cpus) != 0 || db_commit(db) != 0) {
                    db_rollback(db);
                    free(m);
                    goto dberr;
                }
                if (!aid) break;
                if (getenv("SWEEP_SLURM_CRASH_BEFORE_SBATCH"))
                    _exit(99); /* tests: die between claim and sbatch */
                submit(&s, aid, m, ntasks, cpus);
                free(m);
                live += ntasks;
            }
            long long pending = 0, running = 0;
            if (scope_active(&s, &pending, &running) != 0) goto dberr;
            if (load_live(&s) != 0) goto dberr;
            if (s.nt == 0 && running == 0 && (pending == 0 || s.blocked)) break;
        }
        /* sleep one poll interval, waking for signals */
        for (double t0 = now_mono(); now_mono() - t0 < poll_s && !slurm_stop_sig;)
            usleep(50000);
    }
    if (status == RUN_OK) {
        long long n_failed = 0;
        sqlite3_stmt *st =
            db_stmt(db, "SELECT count(*) FROM jobs WHERE state = 'failed' AND (?1 = 0 OR id IN "
                        "(SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1))");
        if (st) {
            sqlite3_bind_int64(st, 1, o->campaign_id);
            if (sqlite3_step(st) == SQLITE_ROW) n_failed = sqlite3_column_int64(st, 0);
            sqlite3_reset(st);
        }
        if (s.blocked) {
            say(&s, "stopped submitting: %s", s.blocked_why);
            status = RUN_FAILED;
        } else if (n_failed > 0)
            status = RUN_FAILED;
    }
    goto out;
dberr:
    say(&s, "slurm: database error: %s", db_errmsg(db));
    status = RUN_DB_ERROR;
out:
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    sigaction(SIGHUP, &old_hup, NULL);
    for (int i = 0; i < s.nt; i++)
        task_free(&s.t[i]);
    free(s.t);
    free(s.runs_dir);
    free(s.blocked_why);
    return status;
}

/* ---- cancel and status ---- */

int slurm_cancel_jobs(struct db *db, FILE *out, char **cause)
{
    if (!has_tables(db)) return 0;
    sqlite3_stmt *st =
        db_stmt(db, "SELECT t.attempt_id, sa.slurm_job_id, t.task_index FROM slurm_tasks t "
                    "JOIN slurm_arrays sa ON sa.id = t.array_id JOIN attempts a ON a.id = "
                    "t.attempt_id JOIN jobs j ON j.id = a.job_id WHERE j.state = 'cancelled' AND "
                    "t.scancelled = 0 AND sa.slurm_job_id IS NOT NULL AND a.state IN "
                    "('launching', 'running', 'cancelled')");
    if (!st) return set_cause(cause, "%s", db_errmsg(db));
    struct sbuf ids = {0};
    int n = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (ids.len) sbuf_addc(&ids, ' ');
        sbuf_addf(&ids, "%lld_%d", (long long)sqlite3_column_int64(st, 1), sqlite3_column_int(st, 2));
        n++;
    }
    sqlite3_reset(st);
    if (!n) {
        sbuf_free(&ids);
        return 0;
    }
    char **argv = xcalloc((size_t)n + 2, sizeof *argv);
    argv[0] = "scancel";
    char *save = NULL;
    int k = 1;
    for (char *w = strtok_r(ids.s, " ", &save); w; w = strtok_r(NULL, " ", &save))
        argv[k++] = w;
    char *c = NULL;
    int rc = tool(argv, NULL, &c);
    free(argv);
    sbuf_free(&ids);
    if (rc != 0) {
        fprintf(out, "sweep cancel: %s\n", c);
        free(c);
    }
    fprintf(out, "scancel'ed %d SLURM array task(s)\n", n);
    if (db_begin(db) != 0) return set_cause(cause, "%s", db_errmsg(db));
    if (db_exec(db,
                "UPDATE slurm_tasks SET scancelled = 1 WHERE scancelled = 0 AND attempt_id IN (SELECT a.id "
                "FROM attempts a JOIN jobs j ON j.id = a.job_id WHERE j.state = 'cancelled')") != 0 ||
        db_commit(db) != 0) {
        db_rollback(db);
        return set_cause(cause, "%s", db_errmsg(db));
    }
    return 0;
}

int slurm_status(struct db *db, FILE *out)
{
    if (!has_tables(db)) return 0;
    sqlite3_stmt *st = db_stmt(
        db,
        "SELECT sa.name, coalesce(sa.slurm_job_id, '?'), sa.state, sa.n_tasks, "
        "sum(a.state = 'launching'), sum(a.state = 'running'), sum(a.state NOT IN ('launching', 'running')) "
        "FROM slurm_arrays sa LEFT JOIN slurm_tasks t ON t.array_id = sa.id LEFT JOIN attempts a ON "
        "a.id = t.attempt_id GROUP BY sa.id ORDER BY sa.id DESC LIMIT 10");
    if (!st) return -1;
    int first = 1;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (first) fprintf(out, "SLURM arrays (latest first):\n");
        first = 0;
        fprintf(out, "  %s job %s %s: %d task(s): %d queued, %d running, %d ended\n",
                sqlite3_column_text(st, 0), sqlite3_column_text(st, 1), sqlite3_column_text(st, 2),
                sqlite3_column_int(st, 3), sqlite3_column_int(st, 4), sqlite3_column_int(st, 5),
                sqlite3_column_int(st, 6));
    }
    sqlite3_reset(st);
    return 0;
}
