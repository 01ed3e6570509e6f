/* runner.c: see runner.h.
 *
 * Invariants:
 *  - live[] holds every attempt this process is responsible for: spawned children, adopted groups, and
 *    launch failures waiting to be recorded. An entry leaves live[] only in the commit that records its
 *    end, so a failed commit loses nothing (the entry is recorded again next tick).
 *  - Nothing is launched while outcomes are unrecorded because the database refused a write.
 *  - A job is launched only after the commit that marks it running, and only into a run directory whose
 *    lock nobody holds.
 * The signal handlers only write to a self-pipe and bump counters (file-scope because a handler has no
 * other way to reach the loop). */
#include "runner.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <dirent.h>

#include "campaign.h"
#include "demdesc.h"
#include "eta.h"
#include "ingest.h"
#include "jobclock.h"
#include "jobs.h"
#include "proc.h"
#include "shim.h"
#include "xalloc.h"

/* STOP_WIDEN: the tail of a sweep (widen_tail): stopped with a checkpoint to resume on more threads */
enum stop_why { STOP_NONE, STOP_SHUTDOWN, STOP_TIMEOUT, STOP_CANCEL, STOP_WIDEN };

/* A lone job is widened only after it has run this long on its thread count (seconds of job clock): a job
 * about to end is not worth the restart. $SWEEP_WIDEN_MIN_S overrides it (tests). */
#define WIDEN_MIN_S 60.0

/* jobs.not_before is wall time (stored, read by later runs); sweep never backs off for longer than this, so
 * a not_before further ahead is the trace of a backward jump of the wall clock, and is ignored */
#define BACKOFF_MAX_S 60.0

struct live {
    long long job_id, attempt_id;
    int attempt_no;
    pid_t pid, pgid; /* shim pid = process group; 0 when never spawned */
    int adopted;     /* inherited from a dead runner (or its spawner died): not reaped here, polled */
    int via_spawner; /* a child of the spawner: its end arrives as a spawner record */
    int reconciled;  /* found at startup: an exit 75 was not requested by us but is not counted */
    int threads;
    int auto_threads;      /* its thread count is sweep's choice (jobs.threads NULL), so it may be widened */
    double started_wall;   /* wall time it started: records and messages only */
    struct jobclock clock; /* how long it has run, for the wall-clock limit (jobclock.h: immune to jumps) */
    double time_limit, grace;
    int stop;      /* enum stop_why */
    int term_sent; /* SIGTERM sent, at the monotonic time term_sent_at (grace counts from it) */
    double term_sent_at;
    int killed;   /* SIGKILL sent */
    int finished; /* the group has ended (reaped, exit file seen, or lock free) */
    int have_wstatus;
    int wstatus;        /* the shim's status when reaped */
    int pid_recorded;   /* the attempt row says 'running' with pid */
    char *launch_error; /* spawn failed: why */
    int launch_busy;    /* spawn found the directory locked */
    char *run_dir;      /* absolute */
    char *label;
    char *log; /* the line to print once the outcome is committed */
};

struct claim {
    long long job_id, attempt_id;
    int attempt_no;
    char *run_dir, *label;
    char **argv; /* the dem command */
    int threads, auto_threads;
    double time_limit, grace;
};

struct runner {
    struct db *db;
    const struct runner_opts *o;
    const struct jobclock_src *clk; /* o->clock, or the system's */
    struct live *live;
    int nlive, cap;
    int stopping;
    double db_fail_since; /* 0: the last transaction worked */
    int launch_blocked;
    char *blocked_why;
    int lease_lost;
    /* intervals of this process are monotonic: a jump of the wall clock must not stop the heartbeat (a
     * backward jump) or make the database look unwritable for too long (a forward one) */
    double db_fail_mono; /* monotonic time of the first failed transaction, for SWEEP_DB_GIVEUP_S */
    double last_heartbeat, last_cancel_check, last_progress, last_report; /* monotonic */
    char **axes;
    int naxes;
    int interrupted;
    size_t n_done_run, n_failed_run;
    char *dem_version; /* of the dem binary as it is on disk now (o->dem_version at start) */
    struct stat dem_st; /* that binary's identity when dem_version was read; dem_st_ok: stat worked */
    int dem_st_ok;
    double next_wake;  /* earliest not_before of a pending job (wall time, as stored) */
    double idle_until; /* nothing was pending at the last claim: do not look again before this (monotonic) */
    int progress_shown;
    long long pending_in_scope; /* pending jobs of this runner's scope at the last claim (-1: not known) */
    double widen_min_s;         /* WIDEN_MIN_S, or $SWEEP_WIDEN_MIN_S */
    long long widen_job;        /* the job widen_tail stopped (0: none), to be resumed on all the cores */
};

static int sig_pipe[2] = {-1, -1};
static volatile sig_atomic_t sig_stops, sig_last;

static void on_signal(int sig)
{
    int e = errno;
    if (sig != SIGCHLD) {
        sig_stops++;
        sig_last = sig;
    }
    if (sig_pipe[1] >= 0) {
        char c = (char)sig;
        ssize_t w = write(sig_pipe[1], &c, 1);
        (void)w;
    }
    errno = e;
}

static void install_signals(void)
{
    if (sig_pipe[0] < 0 && pipe2(sig_pipe, O_CLOEXEC | O_NONBLOCK) != 0) sig_pipe[0] = sig_pipe[1] = -1;
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGCHLD, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    struct sigaction ign = {0};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ign, NULL);
}

static void restore_signals(void)
{
    struct sigaction dfl = {0};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGCHLD, &dfl, NULL);
    sigaction(SIGINT, &dfl, NULL);
    sigaction(SIGTERM, &dfl, NULL);
    sigaction(SIGHUP, &dfl, NULL);
}

/* ---- output ---- */

static void clear_progress(struct runner *r)
{
    if (r->o->progress && r->progress_shown) {
        fprintf(stderr, "\r\033[K");
        r->progress_shown = 0;
    }
}

__attribute__((format(printf, 2, 3))) static void say(struct runner *r, const char *fmt, ...)
{
    clear_progress(r);
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "sweep: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

/* counts of the jobs in scope, by state */
static int scope_counts(struct runner *r, long long n[JS_NSTATES])
{
    memset(n, 0, sizeof(long long) * JS_NSTATES);
    sqlite3_stmt *st =
        db_stmt(r->db, "SELECT state, count(*) FROM jobs WHERE ?1 = 0 OR id IN "
                       "(SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1) GROUP BY state");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, r->o->campaign_id);
    while (sqlite3_step(st) == SQLITE_ROW) {
        int s = job_state_parse((const char *)sqlite3_column_text(st, 0));
        if (s >= 0) n[s] = sqlite3_column_int64(st, 1);
    }
    sqlite3_reset(st);
    return 0;
}

static void show_progress(struct runner *r, int force)
{
    double now = now_mono();
    if (!force && now - r->last_progress < (r->o->progress ? 0.5 : 30)) return;
    r->last_progress = now;
    long long n[JS_NSTATES];
    if (scope_counts(r, n) != 0) return;
    long long total = 0;
    for (int i = 0; i < JS_NSTATES; i++)
        total += n[i];
    long long finished = n[JS_DONE] + n[JS_FAILED] + n[JS_CANCELLED];
    struct eta e;
    if (eta_estimate(r->db, r->o->campaign_id, r->o->slots, now_wall(), &e) != 0)
        e.seconds = e.seconds_max = -1;
    char es[32], em[32];
    format_duration(e.seconds, es, sizeof es);
    format_duration(e.seconds_max, em, sizeof em);
    if (r->o->progress) {
        int width = 30;
        int fill = total ? (int)(width * finished / total) : 0;
        char bar[64];
        for (int i = 0; i < width; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[width] = '\0';
        fprintf(stderr, "\r\033[K[%s] %lld/%lld done  %lld running  %lld pending  %lld failed  ETA %s "
                "(<= %s)", bar, n[JS_DONE], total, n[JS_RUNNING], n[JS_PENDING], n[JS_FAILED], es, em);
        fflush(stderr);
        r->progress_shown = 1;
    } else if (!r->o->quiet) {
        fprintf(stderr,
                "sweep: progress %lld/%lld done, %lld running, %lld pending, %lld failed, ETA %s "
                "(at most %s)\n",
                n[JS_DONE], total, n[JS_RUNNING], n[JS_PENDING], n[JS_FAILED], es, em);
    }
}

/* ---- labels and commands ---- */

struct label_ctx {
    struct runner *r;
    struct sbuf *b;
};

static void label_param(void *vctx, const char *name, const char *text)
{
    struct label_ctx *c = vctx;
    for (int i = 0; i < c->r->naxes; i++)
        if (!strcmp(c->r->axes[i], name)) sbuf_addf(c->b, " %s=%s", name, text);
}

static char *make_label(struct runner *r, const char *hash, const char *scene, const char *params)
{
    struct sbuf b = {0};
    sbuf_addf(&b, "%.8s %s", hash, scene);
    struct label_ctx c = {r, &b};
    canon_params_each(params, label_param, &c);
    return sbuf_take(&b);
}

struct argv_ctx {
    char ***argv;
    int *n;
    int has_seed;
};

static void argv_push(char ***argv, int *n, const char *s)
{
    *argv = xreallocarray(*argv, (size_t)*n + 2, sizeof **argv);
    (*argv)[(*n)++] = xstrdup(s);
    (*argv)[*n] = NULL;
}

static void argv_param(void *vctx, const char *name, const char *text)
{
    struct argv_ctx *c = vctx;
    char *opt = xasprintf("--%s", name);
    argv_push(c->argv, c->n, opt);
    argv_push(c->argv, c->n, text);
    free(opt);
    if (!strcmp(name, "seed")) c->has_seed = 1;
}

static void argv_free(char **argv)
{
    if (!argv) return;
    for (char **a = argv; *a; a++)
        free(*a);
    free(argv);
}

static char *argv_text(char **argv)
{
    struct sbuf b = {0};
    for (int i = 0; argv[i]; i++) {
        if (i) sbuf_addc(&b, ' ');
        sbuf_add_shell_word(&b, argv[i]);
    }
    return sbuf_take(&b);
}

static int file_exists(const char *dir, const char *name)
{
    char *p = path_join(dir, name);
    struct stat st;
    int rc = stat(p, &st) == 0;
    free(p);
    return rc;
}

/* ---- live table ---- */

static struct live *live_add(struct runner *r)
{
    if (r->nlive == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 16;
        r->live = xreallocarray(r->live, (size_t)r->cap, sizeof *r->live);
    }
    struct live *l = &r->live[r->nlive++];
    memset(l, 0, sizeof *l);
    return l;
}

static void live_free(struct live *l)
{
    free(l->launch_error);
    free(l->run_dir);
    free(l->label);
    free(l->log);
}

static int running_count(struct runner *r, int *threads)
{
    int n = 0, t = 0;
    for (int i = 0; i < r->nlive; i++)
        if (!r->live[i].finished) n++, t += r->live[i].threads;
    if (threads) *threads = t;
    return n;
}

static void signal_group(struct live *l, int sig)
{
    if (l->pgid > 1) killpg(l->pgid, sig);
}

/* The version of the dem an attempt launched now runs: the binary may have been replaced on disk since this
 * sweep started (a rebuild or a copy over it while a campaign runs): its identity (device, inode, size,
 * modification time) is compared at every launch, and --version asked again when it changed, so that each
 * attempt records the build it ran. */
static const char *current_dem_version(struct runner *r)
{
    struct stat st;
    if (stat(r->o->dem, &st) != 0) return r->dem_version;
    if (r->dem_st_ok && st.st_dev == r->dem_st.st_dev && st.st_ino == r->dem_st.st_ino &&
        st.st_size == r->dem_st.st_size && st.st_mtim.tv_sec == r->dem_st.st_mtim.tv_sec &&
        st.st_mtim.tv_nsec == r->dem_st.st_mtim.tv_nsec)
        return r->dem_version;
    r->dem_st = st;
    r->dem_st_ok = 1;
    char *cause = NULL, *v = dem_version_line(r->o->dem, &cause);
    if (!v) {
        say(r, "%s changed on disk and `--version` failed (%s): attempts keep recording %s", r->o->dem,
            cause ? cause : "?", r->dem_version);
        free(cause);
        return r->dem_version;
    }
    if (strcmp(v, r->dem_version) != 0) say(r, "%s changed on disk: now %s", r->o->dem, v);
    free(r->dem_version);
    r->dem_version = v;
    return r->dem_version;
}

/* ---- reconcile ---- */

static int reconcile(struct runner *r)
{
    struct db *db = r->db;
    sqlite3_stmt *st =
        db_stmt(db, "SELECT a.id, a.job_id, a.attempt_no, a.pid, a.pgid, a.started_at, j.run_dir, "
                    "j.time_limit_s, j.grace_s, j.threads, j.hash, j.scene, j.params "
                    "FROM attempts a JOIN jobs j ON j.id = a.job_id "
                    "WHERE a.state IN ('launching', 'running') ORDER BY a.id");
    if (!st) return -1;
    int n = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        struct live *l = live_add(r);
        l->attempt_id = sqlite3_column_int64(st, 0);
        l->job_id = sqlite3_column_int64(st, 1);
        l->attempt_no = sqlite3_column_int(st, 2);
        l->pid = sqlite3_column_int(st, 3);
        l->pgid = sqlite3_column_int(st, 4);
        l->started_wall = sqlite3_column_double(st, 5);
        l->run_dir = jobs_run_dir_abs(r->db, (const char *)sqlite3_column_text(st, 6));
        l->time_limit = sqlite3_column_double(st, 7);
        l->grace = sqlite3_column_double(st, 8);
        l->threads = sqlite3_column_type(st, 9) == SQLITE_NULL ? 1 : sqlite3_column_int(st, 9);
        l->label =
            make_label(r, (const char *)sqlite3_column_text(st, 10),
                       (const char *)sqlite3_column_text(st, 11), (const char *)sqlite3_column_text(st, 12));
        l->adopted = 1;
        l->reconciled = 1;
        struct shim_start ss;
        if (shim_read_start(l->run_dir, l->attempt_id, &ss) == 0) {
            l->pid = ss.pid;
            l->pgid = ss.pgid;
            if (ss.started_at > 0) l->started_wall = ss.started_at;
        }
        jobclock_adopted(&l->clock, l->started_wall, r->clk); /* the time already spent counts */
        if (l->started_wall <= 0) l->started_wall = now_wall();
        struct shim_exit ex;
        if (shim_read_exit(l->run_dir, l->attempt_id, &ex) == 0) {
            l->finished = 1; /* ended while nobody watched: its exit file says how */
        } else if (shim_dir_busy(l->run_dir)) {
            say(r, "adopting %s (attempt %d, pid %d still running)", l->label, l->attempt_no, l->pid);
        } else {
            l->finished = 1; /* gone without an exit record */
        }
        n++;
    }
    sqlite3_reset(st);
    /* a job marked running with no active attempt (cannot happen through this code) goes back to pending */
    if (db_begin(db) != 0) return -1;
    st = db_stmt(db, "UPDATE jobs SET state = 'pending', state_changed_at = ?, message = 'recovered: running "
                     "without an active attempt' WHERE state = 'running' AND id NOT IN "
                     "(SELECT job_id FROM attempts WHERE state IN ('launching', 'running'))");
    if (!st) {
        db_rollback(db);
        return -1;
    }
    sqlite3_bind_double(st, 1, now_wall());
    if (db_step_done(db, st) != 0 || db_commit(db) != 0) {
        db_rollback(db);
        return -1;
    }
    if (n) say(r, "reconciled %d attempt(s) left by a previous runner", n);
    return 0;
}

/* ---- recording an attempt's end (inside the tick's transaction) ---- */

static char *last_line(const char *text)
{
    if (!text) return xstrdup("");
    const char *end = text + strlen(text);
    while (end > text && (end[-1] == '\n' || end[-1] == ' ' || end[-1] == '\r'))
        end--;
    const char *start = end;
    while (start > text && start[-1] != '\n')
        start--;
    return xstrndup(start, (size_t)(end - start));
}

/* summary.yaml, then the profiles of result.h5, as ingest_run (0, 1: garbage or missing, nothing stored and
 * the summary set aside; -1). A result.h5 of another layout, or without profiles, is reported and leaves the
 * job without profiles (the summary is what makes it done); a damaged one makes the run garbage. */
static int ingest_all(struct runner *r, long long job_id, long long attempt_id, const char *run_dir,
                      const char *label, char **cause)
{
    char *pc = NULL;
    int rc = ingest_run(r->db, job_id, attempt_id, run_dir, &pc, cause);
    if (rc == 0 && pc && file_exists(run_dir, "result.h5"))
        say(r, "%s: profiles not ingested: %s", label, pc);
    free(pc);
    return rc;
}

/* The attempt's end. ended_at and wall_s: the shim's exit record's when ex is given; else ended_at > 0 and
 * wall_s >= 0 when the caller knows them (a lost attempt: its last sign of life), else now and the time
 * this process has seen it run. */
static int update_attempt_at(struct runner *r, struct live *l, const char *state, int have_code, int code,
                             int sig, const char *reason, const struct shim_exit *ex, const char *tail,
                             double ended_at, double wall_s)
{
    sqlite3_stmt *st =
        db_stmt(r->db, "UPDATE attempts SET state = ?, ended_at = ?, exit_code = ?, term_signal = ?, "
                       "reason = ?, wall_s = ?, user_s = ?, sys_s = ?, maxrss_kb = ?, "
                       "stderr_tail = ?, pid = coalesce(pid, ?), pgid = coalesce(pgid, ?) "
                       "WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_text(st, 1, state, -1, SQLITE_STATIC);
    double end = now_wall();
    if (ex && ex->ended_at > 0) end = ex->ended_at;
    else if (!ex && ended_at > 0) end = ended_at;
    sqlite3_bind_double(st, 2, end);
    if (have_code) sqlite3_bind_int(st, 3, code);
    if (sig) sqlite3_bind_int(st, 4, sig);
    sqlite3_bind_text(st, 5, reason, -1, SQLITE_TRANSIENT);
    if (ex) {
        sqlite3_bind_double(st, 6, ex->wall_s);
        sqlite3_bind_double(st, 7, ex->user_s);
        sqlite3_bind_double(st, 8, ex->sys_s);
        sqlite3_bind_int64(st, 9, ex->maxrss_kb);
    } else if (wall_s >= 0) {
        sqlite3_bind_double(st, 6, wall_s);
    } else if (l->pid > 0) {
        sqlite3_bind_double(st, 6, jobclock_elapsed(&l->clock, r->clk));
    }
    if (tail && *tail) sqlite3_bind_text(st, 10, tail, -1, SQLITE_TRANSIENT);
    if (l->pid > 0) sqlite3_bind_int(st, 11, l->pid);
    if (l->pgid > 0) sqlite3_bind_int(st, 12, l->pgid);
    sqlite3_bind_int64(st, 13, l->attempt_id);
    return db_step_done(r->db, st);
}

static int update_attempt(struct runner *r, struct live *l, const char *state, int have_code, int code,
                          int sig, const char *reason, const struct shim_exit *ex, const char *tail)
{
    return update_attempt_at(r, l, state, have_code, code, sig, reason, ex, tail, -1, -1);
}

/* Newest modification time (wall seconds) of the regular files of dir whose names start with prefix
 * (NULL: all), or lo when none is newer. */
static double newest_mtime(const char *dir, const char *prefix, double lo)
{
    DIR *d = opendir(dir);
    if (!d) return lo;
    const size_t np = prefix ? strlen(prefix) : 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (prefix && strncmp(e->d_name, prefix, np) != 0) continue;
        char *p = path_join(dir, e->d_name);
        struct stat st;
        if (stat(p, &st) == 0 && S_ISREG(st.st_mode)) {
            const double t = (double)st.st_mtim.tv_sec + 1e-9 * (double)st.st_mtim.tv_nsec;
            if (t > lo) lo = t;
        }
        free(p);
    }
    closedir(d);
    return lo;
}

/* A lost attempt (its processes vanished without an exit record, as with a reboot or a wiped machine) ended
 * at an unknown time between its last sign of life and now. Its record takes the last sign of life: the
 * newest file dem wrote in the run directory (checkpoint, result, log) or the shim wrote for this attempt
 * (its start record and dem's captured output), never before the start nor after now. So wall_s is a lower
 * bound of the time it ran, not the time until somebody noticed (which once recorded 188 h for a job of
 * less than one). user_s and sys_s stay unknown (NULL). */
static int record_lost(struct runner *r, struct live *l, const char *tail)
{
    const double now = now_wall(), start = l->started_wall > 0 && l->started_wall < now ? l->started_wall : now;
    char *files = shim_file(l->run_dir, l->attempt_id, ""); /* the shim's files of it: this, then a suffix */
    char *slash = strrchr(files, '/');
    *slash = '\0';
    double seen = newest_mtime(l->run_dir, NULL, start);
    seen = newest_mtime(files, slash + 1, seen);
    free(files);
    if (seen > now) seen = now;
    char *reason = xasprintf("its processes vanished without an exit record; last sign of life (newest file "
                             "of the attempt) %.0f s after its start, noticed %.0f s after that",
                             seen - start, now - seen);
    const int rc = update_attempt_at(r, l, "lost", 0, 0, 0, reason, NULL, tail, seen, seen - start);
    free(reason);
    return rc;
}

static int job_failures(struct runner *r, long long job_id, int *failures, int *max_attempts)
{
    sqlite3_stmt *st = db_stmt(r->db, "SELECT failures, max_attempts FROM jobs WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, job_id);
    if (sqlite3_step(st) != SQLITE_ROW) {
        sqlite3_reset(st);
        return db_fail(r->db, "job %lld vanished", job_id);
    }
    *failures = sqlite3_column_int(st, 0);
    *max_attempts = sqlite3_column_int(st, 1);
    sqlite3_reset(st);
    return 0;
}

/* Classifies and records one ended attempt. Returns -1 on database errors (the caller rolls back). */
static int record_end(struct runner *r, struct live *l)
{
    struct shim_exit ex;
    int have_ex = l->run_dir && l->pid > 0 && shim_read_exit(l->run_dir, l->attempt_id, &ex) == 0;
    if (!have_ex && l->run_dir && l->adopted) have_ex = shim_read_exit(l->run_dir, l->attempt_id, &ex) == 0;
    char *err_path = l->run_dir ? shim_file(l->run_dir, l->attempt_id, "err") : NULL;
    char *tail = err_path ? read_file_tail(err_path, 2000) : NULL;
    char *last = last_line(tail);
    char *reason = NULL, *message = NULL;
    const char *astate, *jstate;
    int count = 0, have_code = 0, code = 0, sig = 0, rc = -1, failures = 0, max_att = 1;
    double not_before = 0;
    free(err_path);
    if (have_ex) {
        if (ex.exited)
            have_code = 1, code = ex.code;
        else
            sig = ex.signal;
    } else if (l->have_wstatus) {
        if (WIFEXITED(l->wstatus))
            have_code = 1, code = WEXITSTATUS(l->wstatus);
        else if (WIFSIGNALED(l->wstatus))
            sig = WTERMSIG(l->wstatus);
    }
    if (l->launch_error || (!have_ex && have_code && (code == SHIM_EXIT_SETUP || code == SHIM_EXIT_BUSY))) {
        /* never ran: environmental, not the job's fault */
        int busy = l->launch_busy || (!l->launch_error && code == SHIM_EXIT_BUSY);
        reason = l->launch_error ? xstrdup(l->launch_error)
                 : busy          ? xstrdup("run directory is held by another process")
                                 : xasprintf("the shim could not set up the run directory: %s", last);
        astate = "launch_failed";
        jstate = "pending";
        if (busy) not_before = now_wall() + 10;
        message = xasprintf("not started: %s", reason);
        if (!busy && !r->launch_blocked) {
            r->launch_blocked = 1;
            free(r->blocked_why);
            r->blocked_why = xstrdup(reason);
        }
        have_code = 0;
        l->log = xasprintf("%s: could not start: %s", l->label, reason);
        if (update_attempt(r, l, astate, 0, 0, 0, reason, NULL, tail) != 0) goto done;
        if (jobs_end_running(r->db, l->job_id, jstate, 0, message, not_before) != 0) goto done;
        rc = 0;
        goto done;
    }
    if (!have_ex && !l->have_wstatus) { /* adopted or reconciled, gone without an exit record */
        int fin = l->run_dir && ingest_summary_exists(l->run_dir);
        if (fin) {
            char *cause = NULL;
            int ig = ingest_all(r, l->job_id, l->attempt_id, l->run_dir, l->label, &cause);
            if (ig == 1) { /* it wrote garbage: a failure that counts, as after an exit 0 */
                reason = xasprintf("finished while unsupervised, but %s", cause);
                free(cause);
                astate = "crashed";
                count = 1;
                goto resumable;
            }
            free(cause);
            if (ig < 0) goto done;
            if (ig == 0) {
                if (update_attempt(r, l, "done", 0, 0, 0, "finished (summary.yaml) while unsupervised", NULL,
                                   tail) ||
                    jobs_end_running(r->db, l->job_id, "done", 0, NULL, 0))
                    goto done;
                r->n_done_run++;
                l->log = xasprintf("%s: done (found finished)", l->label);
                rc = 0;
                goto done;
            }
        }
        if (l->stop != STOP_NONE) { /* adopted and stopped by us: its group died of our signal before the
                                     * shim could write an exit record; classified below as the stop says */
            if (l->killed) sig = SIGKILL;
        } else {
            if (record_lost(r, l, tail) ||
                jobs_end_running(r->db, l->job_id, "pending", 0, "resuming: the previous attempt was lost",
                                 0))
                goto done;
            l->log =
                xasprintf("%s: attempt %d lost; will resume from its checkpoint", l->label, l->attempt_no);
            rc = 0;
            goto done;
        }
    }
    if (l->stop == STOP_CANCEL) {
        if (have_code && code == 0) { /* finished anyway: keep the result */
            char *cause = NULL;
            int ig = ingest_all(r, l->job_id, l->attempt_id, l->run_dir, l->label, &cause);
            free(cause);
            if (ig < 0) goto done;
        }
        if (update_attempt(r, l, "cancelled", have_code, code, sig, "cancelled by sweep cancel",
                           have_ex ? &ex : NULL, tail))
            goto done;
        l->log = xasprintf("%s: cancelled", l->label);
        rc = 0;
        goto done;
    }
    if (have_code && code == 0) {
        char *cause = NULL;
        int ig = ingest_all(r, l->job_id, l->attempt_id, l->run_dir, l->label, &cause);
        if (ig < 0) {
            free(cause);
            goto done;
        }
        if (ig == 0) {
            free(cause);
            if (update_attempt(r, l, "done", 1, 0, 0, "finished", have_ex ? &ex : NULL, tail) ||
                jobs_end_running(r->db, l->job_id, "done", 0, NULL, 0))
                goto done;
            r->n_done_run++;
            l->log = xasprintf("%s: done in %.1f s", l->label,
                               have_ex ? ex.wall_s : jobclock_elapsed(&l->clock, r->clk));
            rc = 0;
            goto done;
        }
        reason = xasprintf("exit 0 but %s", cause);
        free(cause);
        astate = "crashed";
        count = 1;
    } else {
        enum end_cause cause = l->stop == STOP_SHUTDOWN ? END_SHUTDOWN
                               : l->stop == STOP_WIDEN  ? END_WIDEN
                               : l->stop == STOP_TIMEOUT ? END_TIMEOUT
                                                         : END_NONE;
        if (have_code && code == 75 && l->reconciled) cause = END_SHUTDOWN; /* found stopped after our stop */
        const struct attempt_end e =
            jobs_classify_end(have_code, code, sig, last, cause, l->time_limit, l->killed, "");
        reason = e.reason, astate = e.state, count = e.count;
        if (e.fatal) {
            if (update_attempt(r, l, "failed", 1, code, 0, reason, have_ex ? &ex : NULL, tail) ||
                jobs_end_running(r->db, l->job_id, "failed", 0, reason, 0))
                goto done;
            r->n_failed_run++;
            l->log = xasprintf("%s: failed: %s", l->label, reason);
            rc = 0;
            goto done;
        }
    }
resumable: /* a resumable end: back to pending unless the failures are used up */
    if (job_failures(r, l->job_id, &failures, &max_att) != 0) goto done;
    jstate = jobs_resumable_end(count, failures, max_att, reason, &message);
    if (!strcmp(jstate, "failed")) {
        r->n_failed_run++;
        l->log = xasprintf("%s: failed: %s", l->label, message);
    } else {
        l->log = xasprintf("%s: %s; will resume (attempt %d)", l->label, reason, l->attempt_no);
    }
    if (update_attempt(r, l, astate, have_code, code, sig, reason, have_ex ? &ex : NULL, tail) ||
        jobs_end_running(r->db, l->job_id, jstate, count, message, 0))
        goto done;
    rc = 0;
done:
    free(tail);
    free(last);
    free(reason);
    free(message);
    return rc;
}

/* ---- claiming ---- */

static void claim_free(struct claim *c)
{
    free(c->run_dir);
    free(c->label);
    argv_free(c->argv);
}

/* Claims up to `want` pending jobs (inside the transaction). Jobs found finished are ingested on the spot. */
static int claim_jobs(struct runner *r, int want, int threads_free, int idle, struct claim **out, int *nout)
{
    struct db *db = r->db;
    double now = now_wall();
    *out = NULL;
    *nout = 0;
    if (want <= 0) return 0;
    sqlite3_stmt *st = db_stmt(
        db,
        "SELECT id, hash, scene, params, seed, run_dir, attempts, threads, time_limit_s, "
        "grace_s FROM jobs WHERE state = 'pending' AND (not_before IS NULL OR "
        "not_before <= ?1 OR not_before > ?1 + ?4) AND (?2 = 0 OR id IN (SELECT job_id FROM campaign_jobs "
        "WHERE campaign_id = ?2)) ORDER BY id LIMIT ?3");
    if (!st) return -1;
    sqlite3_bind_double(st, 1, now);
    sqlite3_bind_int64(st, 2, r->o->campaign_id);
    sqlite3_bind_int(st, 3, want + 8);
    sqlite3_bind_double(st, 4, BACKOFF_MAX_S);
    struct claim *cl = xcalloc((size_t)want + 8, sizeof *cl);
    int n = 0, rows = 0;
    int auto_threads = r->o->cores / (r->o->slots > 0 ? r->o->slots : 1);
    if (auto_threads < 1) auto_threads = 1;
    while (n < want && sqlite3_step(st) == SQLITE_ROW) {
        rows++;
        struct claim *c = &cl[n];
        memset(c, 0, sizeof *c);
        c->job_id = sqlite3_column_int64(st, 0);
        const char *hash = (const char *)sqlite3_column_text(st, 1);
        const char *scene = (const char *)sqlite3_column_text(st, 2);
        const char *params = (const char *)sqlite3_column_text(st, 3);
        int has_seed_col = sqlite3_column_type(st, 4) != SQLITE_NULL;
        long long seed = sqlite3_column_int64(st, 4);
        c->run_dir = jobs_run_dir_abs(r->db, (const char *)sqlite3_column_text(st, 5));
        c->attempt_no = sqlite3_column_int(st, 6) + 1;
        c->auto_threads = sqlite3_column_type(st, 7) == SQLITE_NULL;
        c->threads = c->auto_threads ? auto_threads : sqlite3_column_int(st, 7);
        if (c->job_id == r->widen_job) { /* stopped by widen_tail to come back on more cores */
            if (c->auto_threads && r->o->cores > c->threads) c->threads = r->o->cores;
            r->widen_job = 0;
        }
        c->time_limit = sqlite3_column_double(st, 8);
        c->grace = sqlite3_column_double(st, 9);
        c->label = make_label(r, hash, scene, params);
        if (c->threads > threads_free && !(idle && n == 0)) { /* does not fit beside the others; a job
                                                                   wider than the machine runs alone */
            claim_free(c);
            break;
        }
        threads_free -= c->threads;
        if (shim_dir_busy(c->run_dir)) { /* an orphan we know nothing of still runs there: wait for it */
            say(r, "%s: run directory is busy (held by another process); will retry", c->label);
            sqlite3_stmt *u = db_stmt(db, "UPDATE jobs SET not_before = ? WHERE id = ?");
            if (!u) goto fail;
            sqlite3_bind_double(u, 1, now + 10);
            sqlite3_bind_int64(u, 2, c->job_id);
            if (db_step_done(db, u) != 0) goto fail;
            claim_free(c);
            continue;
        }
        int finished = ingest_summary_exists(c->run_dir);
        int resumed = !finished && file_exists(c->run_dir, "checkpoint.h5");
        int na = 0;
        argv_push(&c->argv, &na, r->o->dem);
        char threads_text[16];
        snprintf(threads_text, sizeof threads_text, "%d", c->threads);
        if (resumed) { /* the thread count is this attempt's slot, not the first attempt's (kept in the
                        * checkpoint): otherwise a job started alone on 2 threads resumes on 2 beside others */
            argv_push(&c->argv, &na, "resume");
            argv_push(&c->argv, &na, c->run_dir);
            argv_push(&c->argv, &na, "--threads");
            argv_push(&c->argv, &na, threads_text);
        } else {
            argv_push(&c->argv, &na, scene);
            argv_push(&c->argv, &na, "--out");
            argv_push(&c->argv, &na, c->run_dir);
            struct argv_ctx ac = {&c->argv, &na, 0};
            if (canon_params_each(params, argv_param, &ac) != 0) {
                db_fail(db, "job %lld has a malformed parameter set", c->job_id);
                claim_free(c);
                goto fail;
            }
            if (!ac.has_seed && has_seed_col) {
                char s[32];
                snprintf(s, sizeof s, "%lld", seed);
                argv_push(&c->argv, &na, "--seed");
                argv_push(&c->argv, &na, s);
            }
            argv_push(&c->argv, &na, "--threads");
            argv_push(&c->argv, &na, threads_text);
        }
        char *cmd = argv_text(c->argv);
        char host[256];
        proc_hostname(host);
        sqlite3_stmt *u =
            db_stmt(db, "UPDATE jobs SET state = 'running', attempts = attempts + 1, not_before = NULL, "
                        "message = NULL, started_at = coalesce(started_at, ?1), state_changed_at = ?1 "
                        "WHERE id = ?2 AND state = 'pending'");
        if (!u) {
            free(cmd);
            claim_free(c);
            goto fail;
        }
        sqlite3_bind_double(u, 1, now);
        sqlite3_bind_int64(u, 2, c->job_id);
        if (db_step_done(db, u) != 0) {
            free(cmd);
            claim_free(c);
            goto fail;
        }
        u = db_stmt(db,
                    "INSERT INTO attempts(job_id, attempt_no, runner_id, state, resumed, host, command_line, "
                    "dem_version, started_at) VALUES (?,?,?,?,?,?,?,?,?)");
        if (!u) {
            free(cmd);
            claim_free(c);
            goto fail;
        }
        sqlite3_bind_int64(u, 1, c->job_id);
        sqlite3_bind_int(u, 2, c->attempt_no);
        sqlite3_bind_int64(u, 3, r->o->runner_id);
        sqlite3_bind_text(u, 4, finished ? "running" : "launching", -1, SQLITE_STATIC);
        sqlite3_bind_int(u, 5, resumed);
        sqlite3_bind_text(u, 6, host, -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(u, 7, cmd, -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(u, 8, current_dem_version(r), -1, SQLITE_TRANSIENT);
        sqlite3_bind_double(u, 9, now);
        free(cmd);
        if (db_step_done(db, u) != 0) {
            claim_free(c);
            goto fail;
        }
        c->attempt_id = sqlite3_last_insert_rowid(db_sql(db));
        if (finished) { /* finished while nobody recorded it: ingest, never rerun */
            char *cause = NULL;
            int ig = ingest_all(r, c->job_id, c->attempt_id, c->run_dir, c->label, &cause);
            if (ig < 0) {
                free(cause);
                claim_free(c);
                goto fail;
            }
            struct live tmp = {0};
            tmp.job_id = c->job_id;
            tmp.attempt_id = c->attempt_id;
            if (ig == 0) {
                if (update_attempt(r, &tmp, "done", 0, 0, 0, "found finished in its run directory; ingested",
                                   NULL, NULL) ||
                    jobs_end_running(r->db, tmp.job_id, "done", 0, NULL, 0)) {
                    free(cause);
                    claim_free(c);
                    goto fail;
                }
                say(r, "%s: found finished in its run directory; ingested without running", c->label);
                r->n_done_run++;
            } else { /* missing or garbage summary (now set aside): a failure that counts, then run it
                      * again from its checkpoint if any (counted, so that a dem that always writes garbage
                      * ends failed after max_attempts instead of being claimed forever) */
                int failures = 0, max_att = 1;
                char *reason = xasprintf("found in its run directory, but %s", cause), *message = NULL;
                const char *jstate = NULL;
                int bad = job_failures(r, tmp.job_id, &failures, &max_att) != 0;
                if (!bad) jstate = jobs_resumable_end(1, failures, max_att, reason, &message);
                if (bad || update_attempt(r, &tmp, "crashed", 0, 0, 0, reason, NULL, NULL) ||
                    jobs_end_running(r->db, tmp.job_id, jstate, 1, message, 0)) {
                    free(reason);
                    free(message);
                    free(cause);
                    claim_free(c);
                    goto fail;
                }
                say(r, "%s: %s", c->label, message);
                if (!strcmp(jstate, "failed")) r->n_failed_run++;
                free(reason);
                free(message);
            }
            free(cause);
            claim_free(c);
            continue;
        }
        n++;
    }
    sqlite3_reset(st);
    (void)rows;
    *out = cl;
    *nout = n;
    return 0;
fail:
    sqlite3_reset(st);
    for (int i = 0; i < n; i++)
        claim_free(&cl[i]);
    free(cl);
    return -1;
}

/* ---- spawning ---- */

static void spawn(struct runner *r, struct claim *c)
{
    struct live *l = live_add(r);
    l->job_id = c->job_id;
    l->attempt_id = c->attempt_id;
    l->attempt_no = c->attempt_no;
    l->threads = c->threads;
    l->auto_threads = c->auto_threads;
    l->time_limit = c->time_limit;
    l->grace = c->grace;
    l->run_dir = xstrdup(c->run_dir);
    l->label = xstrdup(c->label);
    l->started_wall = now_wall();
    jobclock_launched(&l->clock, r->clk);
    char *sdir = xasprintf("%s/.sweep", c->run_dir);
    if (mkdir_p(sdir) != 0) {
        l->launch_error = xasprintf("cannot create run directory %s: %s", sdir, strerror(errno));
        l->finished = 1;
        free(sdir);
        return;
    }
    char *log = xasprintf("%s/shim.log", sdir);
    free(sdir);
    int lfd =
        open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666); /* also proves the directory writable */
    if (lfd < 0) {
        l->launch_error = xasprintf("cannot write in run directory %s: %s", c->run_dir, strerror(errno));
        l->finished = 1;
        free(log);
        return;
    }
    if (spawner_alive(r->o->spawner)) {
        close(lfd);
        char *lp = xasprintf("%s/.sweep/shim.log", c->run_dir), *cause = NULL;
        pid_t pid = 0;
        int rc =
            spawner_spawn(r->o->spawner, c->attempt_id, c->run_dir, lp, c->threads, c->argv, &pid, &cause);
        free(lp);
        if (rc == 0) {
            free(log);
            l->pid = l->pgid = pid;
            l->via_spawner = 1;
            if (!r->o->quiet && !r->o->progress)
                say(r, "%s: started (attempt %d%s)", l->label, l->attempt_no,
                    !strcmp(c->argv[1], "resume") ? ", resuming from its checkpoint" : "");
            return;
        }
        say(r, "the spawner failed (%s); starting jobs with fork and exec from now on", cause);
        free(cause);
        lfd = open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
        if (lfd < 0) {
            l->launch_error = xasprintf("cannot write in run directory %s: %s", c->run_dir, strerror(errno));
            l->finished = 1;
            free(log);
            return;
        }
    }
    free(log);
    int argc = 0;
    while (c->argv[argc])
        argc++;
    char **sargv = xcalloc((size_t)argc + 8, sizeof *sargv);
    char ids[32], th[16];
    snprintf(ids, sizeof ids, "%lld", c->attempt_id);
    snprintf(th, sizeof th, "%d", c->threads);
    sargv[0] = "sweep";
    sargv[1] = "__shim";
    sargv[2] = ids;
    sargv[3] = c->run_dir;
    sargv[4] = th;
    sargv[5] = "--";
    for (int i = 0; i < argc; i++)
        sargv[6 + i] = c->argv[i];
    pid_t pid = fork();
    if (pid == 0) {
        /* child: no SQLite, no stdio buffers; only async-signal-safe calls until exec */
        setsid();
        struct sigaction dfl = {0};
        dfl.sa_handler = SIG_DFL;
        sigaction(SIGCHLD, &dfl, NULL);
        sigaction(SIGINT, &dfl, NULL);
        sigaction(SIGTERM, &dfl, NULL);
        sigaction(SIGHUP, &dfl, NULL);
        sigaction(SIGPIPE, &dfl, NULL);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        dup2(lfd, 1);
        dup2(lfd, 2);
        proc_close_from(3);
        execv(r->o->self_exe, sargv);
        _exit(SHIM_EXIT_SETUP);
    }
    close(lfd);
    free(sargv);
    if (pid < 0) {
        l->launch_error = xasprintf("fork: %s", strerror(errno));
        l->finished = 1;
        return;
    }
    l->pid = l->pgid = pid;
    if (!r->o->quiet && !r->o->progress)
        say(r, "%s: started (attempt %d%s)", l->label, l->attempt_no,
            !strcmp(c->argv[1], "resume") ? ", resuming from its checkpoint" : "");
}

/* ---- the tick ---- */

static void reaped(struct runner *r, pid_t pid, int st, int from_spawner)
{
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (l->pid == pid && !l->adopted && !l->finished && l->via_spawner == from_spawner) {
            l->finished = 1;
            l->have_wstatus = 1;
            l->wstatus = st;
        }
    }
}

static void reap(struct runner *r)
{
    int st;
    pid_t pid;
    while ((pid = waitpid(-1, &st, WNOHANG)) > 0)
        reaped(r, pid, st, 0);
    if (r->o->spawner) {
        int k;
        while ((k = spawner_reap(r->o->spawner, &pid, &st)) == 1)
            reaped(r, pid, st, 1);
        if (k < 0) /* the spawner is gone: its shims live on; watch them through their run directories */
            for (int i = 0; i < r->nlive; i++)
                if (r->live[i].via_spawner && !r->live[i].finished) {
                    r->live[i].via_spawner = 0;
                    r->live[i].adopted = 1;
                }
    }
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (!l->adopted || l->finished) continue;
        struct shim_exit ex;
        if (shim_read_exit(l->run_dir, l->attempt_id, &ex) == 0 || !shim_dir_busy(l->run_dir))
            l->finished = 1;
    }
}

/* The tail of a sweep: one job still running, nothing left to claim in this runner's scope, and cores
 * idle. The job, if sweep chose its thread count and it has written a checkpoint (so it is resumable) and
 * run WIDEN_MIN_S on its count, is asked to checkpoint and stop (SIGTERM; dem exits 75), an interruption
 * that is not counted as a failure, and claim_jobs resumes it at once on all the cores (widen_job). Its
 * attempts record each thread count (command_line); a run is deterministic for a given sequence of thread
 * counts, equal to one on a single thread up to rounding (DESIGN.md). Off with --no-widen; only in this
 * local runner (a SLURM job keeps its allocation). */
static void widen_tail(struct runner *r, double now)
{
    if (r->o->no_widen || r->stopping || r->launch_blocked || r->lease_lost || r->pending_in_scope != 0)
        return;
    int threads_used, nrun = running_count(r, &threads_used);
    if (nrun != 1 || r->o->slots < 2 || threads_used >= r->o->cores) return;
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (l->finished) continue;
        if (!l->auto_threads || l->adopted || l->stop != STOP_NONE || l->term_sent || l->pgid <= 0 ||
            !l->pid_recorded || jobclock_elapsed(&l->clock, r->clk) < r->widen_min_s ||
            !file_exists(l->run_dir, "checkpoint.h5"))
            return;
        l->stop = STOP_WIDEN;
        r->widen_job = l->job_id;
        if (!r->o->quiet)
            say(r, "%s: the last job, on %d of %d cores: stopping it at a checkpoint to resume on all",
                l->label, l->threads, r->o->cores);
        signal_group(l, SIGTERM);
        l->term_sent = 1;
        l->term_sent_at = now;
        return;
    }
}

static void supervise(struct runner *r)
{
    double now = r->clk->mono(); /* SIGTERM times and the grace period: monotonic */
    if (sig_stops && !r->stopping) {
        r->stopping = 1;
        r->interrupted = 1;
        say(r, "%s: stopping; asking %d running job(s) to checkpoint", strsignal(sig_last),
            running_count(r, NULL));
        for (int i = 0; i < r->nlive; i++) {
            struct live *l = &r->live[i];
            if (l->finished) continue;
            if (l->stop == STOP_NONE) l->stop = STOP_SHUTDOWN;
            if (!l->term_sent) {
                signal_group(l, SIGTERM);
                l->term_sent = 1;
                l->term_sent_at = now;
            }
        }
    }
    if (sig_stops >= 2) { /* asked twice: do not wait for checkpoints */
        for (int i = 0; i < r->nlive; i++) {
            struct live *l = &r->live[i];
            if (!l->finished && !l->killed) {
                signal_group(l, SIGKILL);
                l->killed = 1;
            }
        }
    }
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (l->finished || l->pgid <= 0) continue;
        if (l->time_limit > 0 && l->stop == STOP_NONE &&
            jobclock_elapsed(&l->clock, r->clk) > l->time_limit) {
            l->stop = STOP_TIMEOUT;
            say(r, "%s: passed its wall-clock limit (%.0f s); stopping it", l->label, l->time_limit);
            signal_group(l, SIGTERM);
            l->term_sent = 1;
            l->term_sent_at = now;
        }
        if (l->term_sent && !l->killed && now - l->term_sent_at > l->grace) {
            signal_group(l, SIGKILL);
            l->killed = 1;
        }
    }
    widen_tail(r, now);
}

/* one write transaction: record ends and starts, heartbeat, cancellations, claims; then spawn */
static int tick(struct runner *r)
{
    struct db *db = r->db;
    double now = now_wall(), mono = r->clk->mono(); /* wall: compared with not_before as stored */
    int nfin = 0, nnew = 0;
    for (int i = 0; i < r->nlive; i++) {
        if (r->live[i].finished) nfin++;
        if (!r->live[i].pid_recorded && r->live[i].pid > 0 && !r->live[i].adopted) nnew++;
    }
    if (nfin) r->idle_until = 0; /* an end may put its job back to pending */
    int threads_used;
    int nrun = running_count(r, &threads_used);
    int capacity = r->o->cores > r->o->slots ? r->o->cores : r->o->slots;
    int can_launch =
        !r->stopping && !r->launch_blocked && !r->lease_lost && !(r->db_fail_since > 0 && nfin > 0);
    int want = can_launch ? r->o->slots - nrun : 0;
    if (want > 0 && ((r->next_wake > now && r->next_wake - now <= BACKOFF_MAX_S) || r->idle_until > mono))
        want = 0; /* nothing to claim yet */
    int hb_due = mono - r->last_heartbeat > 2;
    int cancel_due = nrun > 0 && mono - r->last_cancel_check > 1;
    if (!nfin && !nnew && want <= 0 && !hb_due && !cancel_due) return 0;
    if (r->db_fail_since > 0 && mono - r->db_fail_mono < 0.5) return 0; /* retry at most twice a second */
    if (db_begin(db) != 0) goto fail;
    for (int i = 0; i < r->nlive; i++)
        if (r->live[i].finished && record_end(r, &r->live[i]) != 0) goto fail;
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (l->pid_recorded || l->pid <= 0 || l->adopted || l->finished) continue;
        sqlite3_stmt *st =
            db_stmt(db, "UPDATE attempts SET state = 'running', pid = ?, pgid = ?, pid_start = ?, "
                        "boot_id = ? WHERE id = ? AND state = 'launching'");
        if (!st) goto fail;
        char boot[64];
        proc_boot_id(boot);
        sqlite3_bind_int(st, 1, l->pid);
        sqlite3_bind_int(st, 2, l->pgid);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)proc_start_time(l->pid));
        sqlite3_bind_text(st, 4, boot, -1, SQLITE_TRANSIENT);
        sqlite3_bind_int64(st, 5, l->attempt_id);
        if (db_step_done(db, st) != 0) goto fail;
    }
    if (hb_due) {
        int lost = db_heartbeat(db, r->o->runner_id);
        if (lost < 0) goto fail;
        if (lost && !r->lease_lost) {
            r->lease_lost = 1;
            say(r, "lost the lease on %s to another runner; launching nothing more", db_path(db));
        }
    }
    if (cancel_due) {
        sqlite3_stmt *st = db_stmt(db, "SELECT state FROM jobs WHERE id = ?");
        if (!st) goto fail;
        for (int i = 0; i < r->nlive; i++) {
            struct live *l = &r->live[i];
            if (l->finished || l->stop == STOP_CANCEL) continue;
            sqlite3_reset(st);
            sqlite3_bind_int64(st, 1, l->job_id);
            if (sqlite3_step(st) == SQLITE_ROW &&
                !strcmp((const char *)sqlite3_column_text(st, 0), "cancelled")) {
                l->stop = STOP_CANCEL;
                signal_group(l, SIGTERM);
                l->term_sent = 1;
                l->term_sent_at = mono;
                if (l->grace > 5) l->grace = 5;
            }
        }
        sqlite3_reset(st);
    }
    struct claim *cl = NULL;
    int ncl = 0;
    if (r->launch_blocked) want = 0; /* a launch failure just recorded stops launching */
    if (want > 0) {
        int tf = capacity - threads_used;
        if (claim_jobs(r, want, tf, nrun == 0, &cl, &ncl) != 0) goto fail;
        /* when nothing could be claimed, find out when something will be */
        sqlite3_stmt *st =
            db_stmt(db, "SELECT count(*), min(not_before) FROM jobs WHERE state = 'pending' AND "
                        "(?1 = 0 OR id IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1))");
        if (!st) goto fail_claims;
        sqlite3_bind_int64(st, 1, r->o->campaign_id);
        r->next_wake = 0;
        int have_count = sqlite3_step(st) == SQLITE_ROW;
        r->pending_in_scope = have_count ? sqlite3_column_int64(st, 0) : -1;
        if (have_count && ncl == 0) {
            if (sqlite3_column_int64(st, 0) == 0)
                r->idle_until = mono + 1; /* sweep cancel/retry from outside may add work: look again soon */
            else if (sqlite3_column_type(st, 1) != SQLITE_NULL)
                r->next_wake = sqlite3_column_double(st, 1);
        }
        sqlite3_reset(st);
    }
    if (db_commit(db) != 0) goto fail_claims;
    if (hb_due) r->last_heartbeat = mono;
    if (cancel_due) r->last_cancel_check = mono;
    if (r->db_fail_since > 0) say(r, "database writable again");
    r->db_fail_since = 0;
    /* committed: forget the recorded ends, mark the recorded starts, then launch */
    int k = 0;
    for (int i = 0; i < r->nlive; i++) {
        struct live *l = &r->live[i];
        if (l->finished) {
            if (l->log && !r->o->quiet) say(r, "%s", l->log);
            live_free(l);
            continue;
        }
        if (l->pid > 0 && !l->adopted) l->pid_recorded = 1;
        r->live[k++] = *l;
    }
    r->nlive = k;
    for (int i = 0; i < ncl; i++) {
        spawn(r, &cl[i]);
        claim_free(&cl[i]);
    }
    free(cl);
    return 0;
fail_claims:
    for (int i = 0; i < ncl; i++)
        claim_free(&cl[i]);
    free(cl);
fail:
    db_rollback(db);
    if (r->db_fail_since == 0) {
        r->db_fail_since = now;
        r->db_fail_mono = mono;
        say(r, "cannot write the database (%s); jobs keep running, retrying", db_errmsg(db));
    }
    return -1;
}

static void load_axes(struct runner *r)
{
    sqlite3_stmt *st = db_stmt(r->db, "SELECT DISTINCT value FROM campaign_revisions cr, json_each(cr.axes) "
                                      "WHERE ?1 = 0 OR cr.campaign_id = ?1");
    if (!st) return;
    sqlite3_bind_int64(st, 1, r->o->campaign_id);
    while (sqlite3_step(st) == SQLITE_ROW) {
        r->axes = xreallocarray(r->axes, (size_t)r->naxes + 1, sizeof *r->axes);
        r->axes[r->naxes++] = xstrdup((const char *)sqlite3_column_text(st, 0));
    }
    sqlite3_reset(st);
}

int runner_run(struct db *db, const struct runner_opts *o)
{
    struct runner r = {0};
    r.pending_in_scope = -1;
    r.db = db;
    r.o = o;
    r.clk = o->clock ? o->clock : &jobclock_system;
    r.dem_version = xstrdup(o->dem_version ? o->dem_version : "unknown");
    r.dem_st_ok = stat(o->dem, &r.dem_st) == 0;
    sig_stops = 0;
    install_signals();
    load_axes(&r);
    int status = RUN_OK;
    double giveup = 60;
    const char *g = getenv("SWEEP_DB_GIVEUP_S");
    if (g && *g) giveup = atof(g);
    const char *w = getenv("SWEEP_WIDEN_MIN_S"); /* tests: widen sooner */
    r.widen_min_s = w && *w ? atof(w) : WIDEN_MIN_S;
    if (reconcile(&r) != 0) {
        say(&r, "cannot reconcile: %s", db_errmsg(db));
        status = RUN_DB_ERROR;
        goto out;
    }
    for (;;) {
        reap(&r);
        supervise(&r);
        tick(&r);
        show_progress(&r, 0);
        int nrun = running_count(&r, NULL);
        if (r.nlive == 0) {
            if (r.stopping || r.launch_blocked || r.lease_lost) break;
            long long n[JS_NSTATES];
            if (r.db_fail_since == 0 && scope_counts(&r, n) == 0 && n[JS_PENDING] == 0 && n[JS_RUNNING] == 0)
                break;
        }
        if (nrun == 0 && r.db_fail_since > 0 && r.clk->mono() - r.db_fail_mono > giveup) {
            say(&r,
                "giving up: the database stayed unwritable for %.0f s (%s); `sweep resume` records what "
                "finished",
                giveup, db_errmsg(db));
            status = RUN_DB_ERROR;
            break;
        }
        int ms = 250;
        if (r.next_wake > 0 && nrun == 0) {
            double left = r.next_wake - now_wall(); /* (a wake far ahead, past a backward jump, is ignored) */
            if (left > 0 && left < 0.25) ms = (int)(left * 1000) + 1;
        }
        struct pollfd pfd[2] = {{sig_pipe[0], POLLIN, 0}, {-1, POLLIN, 0}};
        if (spawner_alive(o->spawner)) pfd[1].fd = spawner_fd(o->spawner);
        if (poll(pfd, 2, ms) > 0 && (pfd[0].revents & POLLIN)) {
            char buf[64];
            while (read(sig_pipe[0], buf, sizeof buf) > 0) {
            }
        }
    }
    show_progress(&r, 1);
    clear_progress(&r);
    if (status == RUN_OK) {
        long long n[JS_NSTATES];
        if (r.interrupted)
            status = RUN_INTERRUPTED;
        else if (r.launch_blocked) {
            say(&r, "stopped launching: %s", r.blocked_why ? r.blocked_why : "?");
            status = RUN_FAILED;
        } else if (r.lease_lost)
            status = RUN_FAILED;
        else if (scope_counts(&r, n) == 0 && n[JS_FAILED] > 0)
            status = RUN_FAILED;
    }
out:
    restore_signals();
    for (int i = 0; i < r.nlive; i++)
        live_free(&r.live[i]);
    free(r.live);
    for (int i = 0; i < r.naxes; i++)
        free(r.axes[i]);
    free(r.axes);
    free(r.blocked_why);
    free(r.dem_version);
    return status;
}
