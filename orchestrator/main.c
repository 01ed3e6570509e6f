/* main.c: the `sweep` command line. Each command opens what it needs in dependency order (solver path,
 * campaign, database, lease, runner) and releases it in reverse. Exit status:
 *   0 every job of the run is done / the command worked;  1 some jobs failed or could not start;
 *   2 usage error or invalid campaign (nothing written);  3 database error (locked, full, wrong schema);
 *   4 the database is being run by another live sweep;    75 interrupted by a signal (`sweep resume`). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aggregate.h"
#include "campaign.h"
#include "cores.h"
#include "db.h"
#include "demdesc.h"
#include "jobs.h"
#include "proc.h"
#include "render.h"
#include "report.h"
#include "runner.h"
#include "sha256.h"
#include "shim.h"
#include "slurm.h"
#include "spawner.h"
#include "xalloc.h"

enum { EX_OK = 0, EX_FAILED = 1, EX_USAGE = 2, EX_DB = 3, EX_OWNED = 4, EX_INTERRUPTED = 75 };

static const char usage_text[] =
    "usage: sweep COMMAND [options]\n"
    "  sweep run CAMPAIGN.yaml [--db FILE] [-j N] [--dem PATH]   add the campaign's jobs and run them\n"
    "  sweep plan CAMPAIGN.yaml [--db FILE] [-v] [--dem PATH]    what run would add, what is done/running\n"
    "  sweep add CAMPAIGN.yaml [--db FILE] [--dem PATH]          add the jobs only (a running resume picks "
    "them up)\n"
    "  sweep resume [--db FILE] [-j N] [--dem PATH] [--campaign NAME]   continue after any interruption\n"
    "  sweep status [--db FILE] [-v]                             counts, progress per axis, running, ETA\n"
    "  sweep cancel [--db FILE] (--all | JOB...)                 JOB: id or hash prefix\n"
    "  sweep retry [--db FILE] (--failed | --cancelled | JOB...)  back to pending\n"
    "  sweep aggregate [--db FILE] [--campaign NAME]             fits and derived tables (docs/analysis.md)\n"
    "  sweep report [--db FILE] [--out DIR]                      report.md and plots of the analysis\n"
    "  sweep query [--db FILE] [--header] SQL                    read-only SQL, rows as sqlite3 prints them\n"
    "  sweep render TEMPLATE [--db FILE] [--out FILE]            a Markdown template with {{= SQL}} and\n"
    "                                                            {{table SQL}} filled in (docs/results.md)\n"
    "  sweep cores                                               the cores this process may use, and why\n"
    "  sweep schema [VERSION]                                    print the embedded SQL schema\n"
    "  sweep --version | --help\n"
    "SLURM (docs/slurm.md): run/resume --backend slurm [--partition P] [--account A] [--throttle N] [--time T]\n"
    "options: --db FILE (default: $SWEEP_DB or ./campaign.db), -j N (default: the cores this process may "
    "use),\n"
    "  --dem PATH (default: $COHESIM_DEM, else the dem next to this sweep binary), -q/--quiet, "
    "--no-progress,\n"
    "  --no-widen (run/resume: never restart the last running job from its checkpoint on the idle cores)\n";

struct opts {
    const char *cmd;
    const char *db;
    const char *dem;
    const char *campaign_name;
    const char *out;
    const char *backend, *partition, *account, *time_limit; /* --backend slurm and its options */
    int throttle;
    int jobs;
    int verbose, quiet, no_progress, no_widen;
    int all, failed, cancelled, header;
    char **args;
    int nargs;
};

static int usage(const char *msg)
{
    if (msg) fprintf(stderr, "sweep: %s\n", msg);
    fputs(usage_text, stderr);
    return EX_USAGE;
}

static int parse(int argc, char **argv, struct opts *o)
{
    memset(o, 0, sizeof *o);
    o->args = xcalloc((size_t)argc + 1, sizeof *o->args);
    if (argc < 2) return -1;
    o->cmd = argv[1];
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *val = NULL;
#define TAKE(name)                                                                                           \
    (!strncmp(a, name "=", strlen(name) + 1)                                                                 \
         ? (val = a + strlen(name) + 1, 1)                                                                   \
         : (!strcmp(a, name) && i + 1 < argc ? (val = argv[++i], 1) : 0))
        if (TAKE("--db"))
            o->db = val;
        else if (TAKE("--dem"))
            o->dem = val;
        else if (TAKE("--campaign"))
            o->campaign_name = val;
        else if (TAKE("--out"))
            o->out = val;
        else if (TAKE("--backend"))
            o->backend = val;
        else if (TAKE("--partition"))
            o->partition = val;
        else if (TAKE("--account"))
            o->account = val;
        else if (TAKE("--time"))
            o->time_limit = val;
        else if (TAKE("--throttle")) {
            o->throttle = atoi(val);
            if (o->throttle < 1) {
                fprintf(stderr, "sweep: --throttle %s: expected a whole number of tasks >= 1\n", val);
                return -1;
            }
        }
        else if (TAKE("-j") || TAKE("--jobs")) {
            char *end;
            long n = strtol(val, &end, 10);
            if (*end || n < 1 || n > 100000) {
                fprintf(stderr, "sweep: -j %s: expected a whole number of processes >= 1\n", val);
                return -1;
            }
            o->jobs = (int)n;
        } else if (!strncmp(a, "-j", 2) && a[2]) {
            o->jobs = atoi(a + 2);
            if (o->jobs < 1) return -1;
        } else if (!strcmp(a, "-v") || !strcmp(a, "--verbose"))
            o->verbose = 1;
        else if (!strcmp(a, "-q") || !strcmp(a, "--quiet"))
            o->quiet = 1;
        else if (!strcmp(a, "--no-progress"))
            o->no_progress = 1;
        else if (!strcmp(a, "--no-widen"))
            o->no_widen = 1;
        else if (!strcmp(a, "--header"))
            o->header = 1;
        else if (!strcmp(a, "--all"))
            o->all = 1;
        else if (!strcmp(a, "--failed"))
            o->failed = 1;
        else if (!strcmp(a, "--cancelled"))
            o->cancelled = 1;
        else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "sweep: unknown option %s\n", a);
            return -1;
        } else
            o->args[o->nargs++] = argv[i];
#undef TAKE
    }
    return 0;
}

static char *command_line(int argc, char **argv)
{
    struct sbuf b = {0};
    for (int i = 0; i < argc; i++) {
        if (i) sbuf_addc(&b, ' ');
        sbuf_add_shell_word(&b, argv[i]);
    }
    return sbuf_take(&b);
}

static const char *db_path_of(const struct opts *o)
{
    if (o->db) return o->db;
    const char *e = getenv("SWEEP_DB");
    return e && *e ? e : "campaign.db";
}

/* --dem, $COHESIM_DEM, the dem the database's campaigns last ran with (resume), or dem in the directory of
 * this binary; absolute and executable */
static char *find_dem(const struct opts *o, const char *recorded, char **cause)
{
    char *cand = NULL;
    const char *from;
    if (o->dem) {
        cand = xstrdup(o->dem);
        from = "--dem";
    } else if (getenv("COHESIM_DEM") && *getenv("COHESIM_DEM")) {
        cand = xstrdup(getenv("COHESIM_DEM"));
        from = "COHESIM_DEM";
    } else if (recorded && access(recorded, X_OK) == 0) {
        cand = xstrdup(recorded);
        from = "the database (the dem its campaign last ran with)";
    } else {
        char *self = proc_self_exe();
        if (!self) {
            set_cause(cause, "cannot locate this sweep binary to find dem next to it; use --dem PATH");
            return NULL;
        }
        char *dir = path_dirname(self);
        cand = path_join(dir, "dem");
        free(dir);
        free(self);
        from = "the directory of sweep";
    }
    char real[PATH_MAX];
    if (!realpath(cand, real) || access(real, X_OK) != 0) {
        set_cause(cause, "no executable dem at %s (from %s): %s; build it (make) or give --dem PATH", cand,
                  from, strerror(errno));
        free(cand);
        return NULL;
    }
    free(cand);
    return xstrdup(real);
}

/* describe provider for campaigns: runs `dem SCENE --describe` once per scene */
struct describer {
    const char *dem;
    struct demdesc **d;
    int n;
};

static const struct demdesc *describe(void *ctx, const char *scene, char **cause)
{
    struct describer *ds = ctx;
    for (int i = 0; i < ds->n; i++)
        if (!strcmp(ds->d[i]->scene, scene)) return ds->d[i];
    struct demdesc *d = NULL;
    if (demdesc_load(ds->dem, scene, &d, cause) != 0) return NULL;
    if (strcmp(d->scene, scene) != 0) {
        set_cause(cause, "dem %s --describe describes scene '%s'", scene, d->scene);
        demdesc_destroy(d);
        return NULL;
    }
    ds->d = xreallocarray(ds->d, (size_t)ds->n + 1, sizeof *ds->d);
    ds->d[ds->n++] = d;
    return d;
}

static void describer_free(struct describer *ds)
{
    for (int i = 0; i < ds->n; i++)
        demdesc_destroy(ds->d[i]);
    free(ds->d);
}

static void print_counts(const char *what, const struct jobs_counts *c)
{
    printf("%s: %zu jobs: %zu new, %zu done, %zu running, %zu pending, %zu failed, %zu cancelled\n", what,
           c->n_jobs, c->n_new, c->by_state[JS_DONE], c->by_state[JS_RUNNING], c->by_state[JS_PENDING],
           c->by_state[JS_FAILED], c->by_state[JS_CANCELLED]);
}

static int cmd_plan(struct opts *o)
{
    if (o->nargs != 1) return usage("plan needs one campaign file");
    char *cause = NULL, *errors = NULL;
    struct describer ds = {0};
    struct campaign *c = NULL;
    struct db *db = NULL;
    int rc = EX_USAGE;
    ds.dem = find_dem(o, NULL, &cause);
    if (!ds.dem) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    if (campaign_load(o->args[0], describe, &ds, &c, &errors) != 0) {
        fputs(errors, stderr);
        goto done;
    }
    const char *path = db_path_of(o);
    struct stat st;
    if (stat(path, &st) == 0 && db_open(path, DB_READONLY, &db, &cause) != 0) {
        fprintf(stderr, "sweep: %s\n", cause);
        rc = EX_DB;
        goto done;
    }
    struct jobs_counts counts;
    if (o->verbose)
        printf("campaign %s (%s), database %s%s\n", campaign_name(c), o->args[0], path,
               db ? "" : " (does not exist yet)");
    if (jobs_plan(db, c, o->verbose, stdout, &counts) != 0) {
        fprintf(stderr, "sweep: %s\n", db_errmsg(db));
        rc = EX_DB;
        goto done;
    }
    char what[300];
    snprintf(what, sizeof what, "plan for campaign %s", campaign_name(c));
    print_counts(what, &counts);
    printf("would add %zu job(s); %zu already done; %zu running; %zu to run again or continue\n",
           counts.n_new, counts.by_state[JS_DONE], counts.by_state[JS_RUNNING], counts.by_state[JS_PENDING]);
    rc = EX_OK;
done:
    db_close(db);
    campaign_destroy(c);
    describer_free(&ds);
    free((char *)ds.dem);
    free(cause);
    free(errors);
    return rc;
}

/* sweep add: validate and insert, run nothing (a short write transaction, like cancel and retry) */
static int cmd_add(struct opts *o, int argc, char **argv)
{
    if (o->nargs != 1) return usage("add needs one campaign file");
    char *cause = NULL, *errors = NULL, *cmdline = command_line(argc, argv), *version = NULL;
    struct describer ds = {0};
    struct campaign *c = NULL;
    struct db *db = NULL;
    int rc = EX_USAGE;
    double t0 = now_mono();
    ds.dem = find_dem(o, NULL, &cause);
    if (!ds.dem || !(version = dem_version_line(ds.dem, &cause))) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    if (campaign_load(o->args[0], describe, &ds, &c, &errors) != 0) {
        fputs(errors, stderr);
        goto done;
    }
    double t1 = now_mono();
    rc = EX_DB;
    if (db_open(db_path_of(o), DB_CREATE, &db, &cause) != 0) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    char sha[65] = "";
    int have_sha = sha256_file_hex(ds.dem, sha) == 0;
    struct jobs_prov prov = {cmdline, ds.dem, version, have_sha ? sha : NULL};
    struct jobs_counts counts;
    double t2 = now_mono();
    if (jobs_apply(db, c, &prov, &counts) != 0) {
        fprintf(stderr, "sweep: cannot add the campaign's jobs: %s\n", db_errmsg(db));
        goto done;
    }
    double t3 = now_mono();
    char what[300];
    snprintf(what, sizeof what, "campaign %s", campaign_name(c));
    print_counts(what, &counts);
    if (o->verbose)
        printf("timing: parse and validate %.3f s (dem --describe included), expand and insert %.3f s, total "
               "%.3f s\n",
               t1 - t0, t3 - t2, t3 - t0);
    rc = EX_OK;
done:
    db_close(db);
    campaign_destroy(c);
    describer_free(&ds);
    free((char *)ds.dem);
    free(version);
    free(cause);
    free(errors);
    free(cmdline);
    return rc;
}

/* the dem path the database's (or one campaign's) latest revision recorded; NULL when none */
static char *recorded_dem(const char *path, const char *campaign)
{
    struct db *db = NULL;
    char *cause = NULL, *dem = NULL;
    struct stat sb;
    if (stat(path, &sb) != 0 || db_open(path, DB_READONLY, &db, &cause) != 0) {
        free(cause);
        return NULL;
    }
    sqlite3_stmt *st = db_stmt(db, "SELECT r.dem_path FROM campaign_revisions r JOIN campaigns c ON c.id = "
                                   "r.campaign_id WHERE ?1 IS NULL OR c.name = ?1 ORDER BY r.last_run_at DESC LIMIT 1");
    if (st) {
        if (campaign) sqlite3_bind_text(st, 1, campaign, -1, SQLITE_TRANSIENT);
        if (sqlite3_step(st) == SQLITE_ROW) dem = xstrdup((const char *)sqlite3_column_text(st, 0));
        sqlite3_reset(st);
    }
    db_close(db);
    return dem;
}

/* run and resume share everything after the campaign is applied */
/* sweep render TEMPLATE: the template filled in from a read-only connection, to stdout or (--out FILE)
 * atomically to a file. A bad template is bad input (exit 2: line and reason); nothing is written then. */
static int render_common(const struct opts *o, const char *template_path)
{
    char *text = NULL, *doc = NULL, *cause = NULL;
    size_t len = 0;
    struct db *db = NULL;
    int rc = EX_OK;
    if (read_file(template_path, &text, &len) != 0) {
        fprintf(stderr, "sweep: render: cannot read template %s: %s\n", template_path, strerror(errno));
        return EX_USAGE;
    }
    if (strlen(text) != len) {
        fprintf(stderr, "sweep: render: template %s contains a NUL byte\n", template_path);
        rc = EX_USAGE;
    } else if (db_open(db_path_of(o), DB_READONLY, &db, &cause) != 0) {
        fprintf(stderr, "sweep: %s\n", cause);
        rc = EX_DB;
    } else if (render_template(db, template_path, text, &doc, &cause) != 0) {
        fprintf(stderr, "sweep: render: %s\n", cause);
        rc = EX_USAGE;
    } else if (o->out ? write_file_atomic(o->out, doc, strlen(doc)) != 0
                      : (fputs(doc, stdout) == EOF || fflush(stdout) != 0)) {
        fprintf(stderr, "sweep: render: cannot write %s: %s\n", o->out ? o->out : "standard output",
                strerror(errno));
        rc = EX_FAILED;
    }
    db_close(db);
    free(doc);
    free(text);
    free(cause);
    return rc;
}

static int run_common(struct opts *o, int argc, char **argv, const char *campaign_file)
{
    char *cause = NULL, *errors = NULL, *cmdline = command_line(argc, argv), *version = NULL, *self = NULL;
    struct describer ds = {0};
    struct campaign *c = NULL;
    struct db *db = NULL;
    long long runner_id = 0;
    int rc = EX_USAGE, have_lease = 0;
    /* first, while this process is small and has no database open: the helper that forks the shims */
    struct spawner *sp = getenv("SWEEP_NO_SPAWNER") ? NULL : spawner_start(&cause);
    free(cause);
    cause = NULL;
    char *recorded = campaign_file ? NULL : recorded_dem(db_path_of(o), o->campaign_name);
    ds.dem = find_dem(o, recorded, &cause);
    free(recorded);
    if (!ds.dem) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    version = dem_version_line(ds.dem, &cause);
    if (!version) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    self = proc_self_exe();
    if (!self) {
        fprintf(stderr, "sweep: cannot find its own executable (/proc/self/exe)\n");
        goto done;
    }
    if (campaign_file && campaign_load(campaign_file, describe, &ds, &c, &errors) != 0) {
        fputs(errors, stderr);
        goto done; /* nothing written: the database is not even opened */
    }
    struct cores_info ci;
    cores_detect("/sys/fs/cgroup", "/proc/self/cgroup", &ci);
    int slots = o->jobs > 0 ? o->jobs : ci.cores;
    const char *path = db_path_of(o);
    rc = EX_DB;
    struct stat sb;
    if (!campaign_file && stat(path, &sb) != 0) { /* resume never creates a database */
        fprintf(stderr,
                "sweep: no database %s to resume (%s); start one with `sweep run CAMPAIGN.yaml --db %s`\n",
                path, strerror(errno), path);
        goto done;
    }
    if (db_open(path, campaign_file ? DB_CREATE : 0, &db, &cause) != 0) {
        fprintf(stderr, "sweep: %s\n", cause);
        goto done;
    }
    struct db_owner owner;
    int took = 0;
    int lr = db_lease_acquire(db, slots, ci.cores, cmdline, &runner_id, &owner, &took);
    if (lr < 0) {
        fprintf(stderr, "sweep: %s\n", db_errmsg(db));
        goto done;
    }
    if (lr == 1) {
        fprintf(stderr,
                "sweep: %s is being run by pid %d on host %s (heartbeat %.0f s ago); refusing to run it "
                "twice. Use `sweep status --db %s` to watch it.\n",
                path, owner.pid, owner.host, owner.heartbeat_age, path);
        rc = EX_OWNED;
        goto done;
    }
    have_lease = 1;
    if (took)
        fprintf(stderr,
                "sweep: the previous runner (pid %d on %s, last heartbeat %.0f s ago) is gone; taking over\n",
                owner.pid, owner.host, owner.heartbeat_age);
    long long campaign_id = 0;
    if (c) {
        char sha[65] = "";
        int have_sha = sha256_file_hex(ds.dem, sha) == 0;
        struct jobs_prov prov = {cmdline, ds.dem, version, have_sha ? sha : NULL};
        struct jobs_counts counts;
        if (jobs_apply(db, c, &prov, &counts) != 0) {
            fprintf(stderr, "sweep: cannot add the campaign's jobs: %s\n", db_errmsg(db));
            goto done;
        }
        campaign_id = counts.campaign_id;
        char what[300];
        snprintf(what, sizeof what, "campaign %s", campaign_name(c));
        if (!o->quiet) print_counts(what, &counts);
    } else if (o->campaign_name) {
        sqlite3_stmt *st = db_stmt(db, "SELECT id FROM campaigns WHERE name = ?");
        if (st) {
            sqlite3_bind_text(st, 1, o->campaign_name, -1, SQLITE_TRANSIENT);
            if (sqlite3_step(st) == SQLITE_ROW) campaign_id = sqlite3_column_int64(st, 0);
            sqlite3_reset(st);
        }
        if (!campaign_id) {
            fprintf(stderr, "sweep: no campaign named %s in %s\n", o->campaign_name, path);
            rc = EX_USAGE;
            goto done;
        }
    }
    fflush(stdout);
    if (!o->quiet)
        fprintf(stderr, "sweep: %d slot(s) (%s%s), dem %s\n", slots, o->jobs ? "-j; " : "", ci.why, version);
    struct runner_opts ro = {ds.dem,   self,        version,   slots,
                             ci.cores, campaign_id, runner_id, !o->no_progress && !o->quiet && isatty(2),
                             o->quiet, o->no_widen, sp,        NULL};
    /* SLURM: asked for, or the database's last run used it (resume); --backend local overrides */
    struct slurm_opts so = {0};
    int use_slurm = o->backend && !strcmp(o->backend, "slurm");
    if (!o->backend || use_slurm) {
        int had = slurm_settings_load(db, &so);
        if (had < 0) {
            fprintf(stderr, "sweep: %s\n", db_errmsg(db));
            goto done;
        }
        use_slurm = use_slurm || had == 1;
    }
    int st;
    if (use_slurm) {
        if (o->partition) free((char *)so.partition), so.partition = xstrdup(o->partition);
        if (o->account) free((char *)so.account), so.account = xstrdup(o->account);
        if (o->time_limit) free((char *)so.time_limit), so.time_limit = xstrdup(o->time_limit);
        if (o->throttle) so.throttle = o->throttle;
        so.dem = ds.dem;
        so.self_exe = self;
        so.dem_version = version;
        so.threads = o->jobs > 0 && ci.cores / o->jobs > 1 ? ci.cores / o->jobs : 1;
        so.campaign_id = campaign_id;
        so.runner_id = runner_id;
        so.quiet = o->quiet;
        if (slurm_available(&cause) != 0 || slurm_settings_save(db, &so) != 0) {
            fprintf(stderr, "sweep: %s\n", cause ? cause : db_errmsg(db));
            slurm_settings_free(&so);
            rc = EX_USAGE;
            goto done;
        }
        st = slurm_run(db, &so);
        slurm_settings_free(&so);
    } else {
        slurm_settings_free(&so);
        st = runner_run(db, &ro);
    }
    rc = st == RUN_OK ? EX_OK : st == RUN_FAILED ? EX_FAILED : st == RUN_INTERRUPTED ? EX_INTERRUPTED : EX_DB;
    const char *reason = st == RUN_OK            ? "finished"
                         : st == RUN_FAILED      ? "finished with failures"
                         : st == RUN_INTERRUPTED ? "interrupted"
                                                 : "database error";
    if (db_lease_release(db, runner_id, reason) == 0) have_lease = 0;
    if (!o->quiet) {
        report_status(db, 0, stdout);
        if (st == RUN_INTERRUPTED) printf("interrupted: `sweep resume --db %s` continues\n", path);
    }
done:
    if (have_lease) db_lease_release(db, runner_id, "error");
    spawner_stop(sp);
    db_close(db);
    campaign_destroy(c);
    describer_free(&ds);
    free((char *)ds.dem);
    free(version);
    free(self);
    free(cause);
    free(errors);
    free(cmdline);
    return rc;
}

static int open_rw(struct opts *o, struct db **db)
{
    char *cause = NULL;
    if (db_open(db_path_of(o), 0, db, &cause) != 0) {
        fprintf(stderr, "sweep: %s\n", cause);
        free(cause);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "__shim")) return shim_main(argc, argv);
    if (argc >= 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version"))) {
        printf("sweep %s (git %s; %s; %s)\n", COHESIM_VERSION, COHESIM_GIT, COHESIM_CC, COHESIM_CFLAGS);
        return EX_OK;
    }
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help"))) {
        fputs(usage_text, stdout);
        return EX_OK;
    }
    struct opts o;
    if (parse(argc, argv, &o) != 0) {
        free(o.args);
        return usage(NULL);
    }
    int rc;
    char *cause = NULL;
    if (!strcmp(o.cmd, "run")) {
        rc = o.nargs == 1 ? run_common(&o, argc, argv, o.args[0]) : usage("run needs one campaign file");
    } else if (!strcmp(o.cmd, "resume")) {
        rc = o.nargs == 0 ? run_common(&o, argc, argv, NULL)
                          : usage("resume takes no campaign (it runs the database)");
    } else if (!strcmp(o.cmd, "plan")) {
        rc = cmd_plan(&o);
    } else if (!strcmp(o.cmd, "add")) {
        rc = cmd_add(&o, argc, argv);
    } else if (!strcmp(o.cmd, "status")) {
        struct db *db = NULL;
        if (db_open(db_path_of(&o), DB_READONLY, &db, &cause) != 0) {
            fprintf(stderr, "sweep: %s\n", cause);
            rc = EX_DB;
        } else {
            rc = report_status(db, o.verbose, stdout) == 0 && slurm_status(db, stdout) == 0 ? EX_OK : EX_DB;
        }
        db_close(db);
    } else if (!strcmp(o.cmd, "cancel")) {
        struct db *db = NULL;
        if (!o.all && o.nargs == 0)
            rc = usage("cancel needs --all or job ids / hash prefixes");
        else if (open_rw(&o, &db) != 0)
            rc = EX_DB;
        else if (report_cancel(db, o.all, o.args, o.nargs, stdout, &cause) != 0 ||
                 slurm_cancel_jobs(db, stdout, &cause) != 0) {
            fprintf(stderr, "sweep: %s\n", cause);
            rc = EX_DB;
        } else
            rc = EX_OK;
        db_close(db);
    } else if (!strcmp(o.cmd, "retry")) {
        struct db *db = NULL;
        if (!o.failed && !o.cancelled && o.nargs == 0)
            rc = usage("retry needs --failed, --cancelled or job ids / hash prefixes");
        else if (open_rw(&o, &db) != 0)
            rc = EX_DB;
        else if (report_retry(db, o.failed, o.cancelled, o.args, o.nargs, stdout, &cause) != 0) {
            fprintf(stderr, "sweep: %s\n", cause);
            rc = EX_DB;
        } else
            rc = EX_OK;
        db_close(db);
    } else if (!strcmp(o.cmd, "aggregate")) {
        struct db *db = NULL;
        struct aggregate_opts ao;
        struct aggregate_counts ac;
        aggregate_opts_default(&ao);
        ao.campaign = o.campaign_name;
        if (o.nargs) {
            rc = usage("aggregate takes no arguments");
        } else if (open_rw(&o, &db) != 0) {
            rc = EX_DB;
        } else if (aggregate_run(db, &ao, &ac, &cause) != 0) {
            fprintf(stderr, "sweep: aggregate: %s\n", cause);
            rc = EX_DB;
        } else {
            printf(
                "aggregated %zu jobs, %zu materials (%zu dynamic and %zu static fits ok), %zu with profiles "
                "(%zu without), %zu rheology samples in %zu bins, %zu exponent searches, %zu settled piles with %zu "
                "samples\n",
                ac.n_jobs, ac.n_materials, ac.n_dyn_ok, ac.n_stat_ok, ac.n_profiles, ac.n_profiles_missing,
                ac.n_samples, ac.n_bins, ac.n_searches, ac.n_piles, ac.n_pile_samples);
            rc = EX_OK;
        }
        db_close(db);
    } else if (!strcmp(o.cmd, "report")) {
        struct db *db = NULL;
        if (o.nargs) {
            rc = usage("report takes no arguments (use --out DIR)");
        } else if (db_open(db_path_of(&o), DB_READONLY, &db, &cause) != 0) {
            fprintf(stderr, "sweep: %s\n", cause);
            rc = EX_DB;
        } else if (aggregate_report(db, o.out ? o.out : "report", stdout, &cause) != 0) {
            fprintf(stderr, "sweep: report: %s\n", cause);
            rc = EX_DB;
        } else {
            rc = EX_OK;
        }
        db_close(db);
    } else if (!strcmp(o.cmd, "query")) {
        struct db *db = NULL;
        if (o.nargs != 1)
            rc = usage("query needs one SQL argument");
        else if (db_open(db_path_of(&o), DB_READONLY, &db, &cause) != 0) {
            fprintf(stderr, "sweep: %s\n", cause);
            rc = EX_DB;
        } else if (report_query(db, o.args[0], o.header, stdout, &cause) != 0) {
            fprintf(stderr, "sweep: query: %s\n", cause);
            rc = EX_DB;
        } else
            rc = EX_OK;
        db_close(db);
    } else if (!strcmp(o.cmd, "render")) {
        rc = o.nargs == 1 ? render_common(&o, o.args[0]) : usage("render needs one template file");
    } else if (!strcmp(o.cmd, "cores")) {
        struct cores_info ci;
        cores_detect("/sys/fs/cgroup", "/proc/self/cgroup", &ci);
        printf("%d\n%s\n", ci.cores, ci.why);
        rc = EX_OK;
    } else if (!strcmp(o.cmd, "schema")) {
        int from = 1, to = DB_SCHEMA_VERSION;
        if (o.nargs == 1) from = to = atoi(o.args[0]);
        rc = EX_OK;
        for (int v = from; v <= to; v++) {
            if (!db_schema_sql(v)) {
                fprintf(stderr, "sweep: no schema version %d (1..%d)\n", v, DB_SCHEMA_VERSION);
                rc = EX_USAGE;
                break;
            }
            fputs(db_schema_sql(v), stdout);
        }
    } else {
        fprintf(stderr, "sweep: unknown command '%s'\n", o.cmd);
        rc = usage(NULL);
    }
    free(cause);
    free(o.args);
    return rc;
}
