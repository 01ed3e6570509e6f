/* jobs.c: see jobs.h. */
#include "jobs.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sha256.h"
#include "xalloc.h"

static const char *const state_names[JS_NSTATES] = {"pending", "running", "done", "failed", "cancelled"};

const char *job_state_name(int s)
{
    return s >= 0 && s < JS_NSTATES ? state_names[s] : "?";
}

int job_state_parse(const char *s)
{
    for (int i = 0; i < JS_NSTATES; i++)
        if (s && !strcmp(s, state_names[i])) return i;
    return -1;
}

int nc_eff(const char *model, double Nc, double kn, double Q, double *v)
{
    if (!model || !(kn > 0) || !(Q > 0) || !(Nc >= 0)) return 0;
    if (!strcmp(model, "hooke_jkr")) {
        *v = Nc * sqrt(Nc / kn) / pow(Q, 0.25);
        return 1;
    }
    if (!strcmp(model, "hertz_dmt")) {
        *v = Nc * cbrt(Nc / kn) / pow(Q, 0.75);
        return 1;
    }
    return 0;
}

char *jobs_run_dir(const char *db_path, const char *hash)
{
    const char *base = strrchr(db_path, '/');
    base = base ? base + 1 : db_path;
    size_t n = strlen(base);
    if (n > 3 && !strcmp(base + n - 3, ".db")) n -= 3;
    return xasprintf("%.*s.runs/%.16s", (int)n, base, hash);
}

char *jobs_run_dir_abs(struct db *db, const char *rel)
{
    if (rel[0] == '/') return xstrdup(rel);
    char *joined = path_join(db_dir(db), rel);
    if (joined[0] == '/') return joined;
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) return joined;
    char *a = path_join(cwd, joined);
    free(joined);
    return a;
}

int jobs_end_running(struct db *db, long long job_id, const char *to, int count_failure, const char *message,
                     double not_before)
{
    sqlite3_stmt *st = db_stmt(db, "UPDATE jobs SET state = ?1, failures = failures + ?2, message = ?3, "
                                   "state_changed_at = ?4, not_before = ?5, "
                                   "ended_at = CASE WHEN ?1 IN ('done', 'failed') THEN ?4 ELSE ended_at END "
                                   "WHERE id = ?6 AND state = 'running'");
    if (!st) return -1;
    sqlite3_bind_text(st, 1, to, -1, SQLITE_STATIC);
    sqlite3_bind_int(st, 2, count_failure);
    if (message) sqlite3_bind_text(st, 3, message, -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 4, now_wall());
    if (not_before > 0) sqlite3_bind_double(st, 5, not_before);
    sqlite3_bind_int64(st, 6, job_id);
    return db_step_done(db, st);
}

const char *jobs_resumable_end(int count, int failures, int max_attempts, const char *reason, char **message)
{
    if (count && failures + 1 >= max_attempts) {
        *message = xasprintf("gave up after %d failed attempt(s): %s", failures + 1, reason);
        return "failed";
    }
    *message = xasprintf("will resume from its checkpoint: %s", reason);
    return "pending";
}

struct attempt_end jobs_classify_end(int have_code, int code, int sig, const char *last, enum end_cause cause,
                                     double limit_s, int killed, const char *hint)
{
    struct attempt_end e = {.state = "crashed", .count = 1};
    const char *sep = *last ? ": " : "";
    if (have_code && (code == 2 || code == 3)) {
        const char *what = code == 2 ? "bad input" : "numerical instability";
        e.reason = xasprintf("%s (exit %d)%s%s", what, code, sep, last);
        e.state = "failed", e.count = 0, e.fatal = 1;
        return e;
    }
    if (have_code && code == 75) { /* stopped with a checkpoint */
        switch (cause) {
        case END_SHUTDOWN:
            e.reason = xstrdup("stopped with a checkpoint (exit 75) when sweep was interrupted");
            e.state = "interrupted", e.count = 0;
            break;
        case END_WIDEN:
            e.reason = xstrdup("stopped with a checkpoint (exit 75) to resume on the idle cores "
                               "(the last job)");
            e.state = "interrupted", e.count = 0;
            break;
        case END_TIMEOUT:
            e.reason = xasprintf("passed its wall-clock limit of %.0f s; stopped with a checkpoint", limit_s);
            e.state = "timeout";
            break;
        case END_WALLTIME:
            e.reason = xstrdup("stopped before its SLURM time limit, with a checkpoint (exit 75)");
            e.state = "timeout";
            break;
        default:
            e.reason =
                xasprintf("stopped by a signal from outside sweep%s, with a checkpoint (exit 75)", hint);
            e.state = "stopped";
        }
        return e;
    }
    char what[96];
    if (have_code)
        snprintf(what, sizeof what, "exit %d", code);
    else if (sig)
        snprintf(what, sizeof what, "signal %d (%s)", sig, strsignal(sig));
    else
        snprintf(what, sizeof what, "ended without an exit record");
    if (cause == END_TIMEOUT) {
        e.reason = xasprintf("passed its wall-clock limit of %.0f s; %s", limit_s, what);
        e.state = "timeout";
    } else if (cause == END_WALLTIME) {
        e.reason = xasprintf("passed its SLURM time limit; %s", what);
        e.state = "timeout";
    } else if (cause == END_SHUTDOWN) {
        e.reason = xasprintf("killed while sweep was interrupted (%s)", what);
        e.state = "interrupted", e.count = 0;
    } else if (cause == END_WIDEN && killed) { /* did not checkpoint within its grace */
        e.reason = xasprintf("killed after its grace period when stopped to widen (%s)", what);
        e.state = "interrupted", e.count = 0;
    } else {
        e.reason = xasprintf("crashed: %s%s%s", what, sep, last);
    }
    return e;
}

/* column of jobs for each parameter of a scene (NULL for `threads`), creating missing ones */
struct scene_ins {
    const struct demdesc *desc;
    char **col;
    char **coltype; /* recorded type of the column: double, int, choice, string */
    sqlite3_stmt *ins;
};

struct apply_ctx {
    struct db *db;
    struct campaign *c;
    struct scene_ins *sc;
    int nsc;
    long long campaign_id;
    struct jobs_counts *counts;
    double now;
    int failed;
};

static int column_exists(struct db *db, const char *name)
{
    sqlite3_stmt *st =
        db_stmt(db, "SELECT 1 FROM pragma_table_info('jobs') WHERE lower(name) = lower(?) "
                    "UNION ALL SELECT 1 FROM param_columns WHERE lower(column_name) = lower(?)");
    if (!st) return -1;
    sqlite3_bind_text(st, 1, name, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, name, -1, SQLITE_TRANSIENT);
    int rc = sqlite3_step(st);
    sqlite3_reset(st);
    return rc == SQLITE_ROW;
}

static int ensure_columns(struct db *db, struct scene_ins *si)
{
    const struct demdesc *d = si->desc;
    si->col = xcalloc((size_t)d->n, sizeof *si->col);
    si->coltype = xcalloc((size_t)d->n, sizeof *si->coltype);
    for (int i = 0; i < d->n; i++) {
        const struct dparam *p = &d->p[i];
        if (!strcmp(p->name, "threads")) continue;
        sqlite3_stmt *st = db_stmt(db, "SELECT column_name, type FROM param_columns WHERE param = ?");
        if (!st) return -1;
        sqlite3_bind_text(st, 1, p->name, -1, SQLITE_TRANSIENT);
        if (sqlite3_step(st) == SQLITE_ROW) {
            si->col[i] = xstrdup((const char *)sqlite3_column_text(st, 0));
            si->coltype[i] = xstrdup((const char *)sqlite3_column_text(st, 1));
            sqlite3_reset(st);
            continue;
        }
        sqlite3_reset(st);
        /* a new column: the sanitised name, or p_NAME[_k] when that clashes with a column of jobs */
        char *name = xstrdup(p->column);
        if (name[0] >= '0' && name[0] <= '9') {
            char *t = xasprintf("p_%s", name);
            free(name);
            name = t;
        }
        for (int k = 1; column_exists(db, name) == 1; k++) {
            free(name);
            name = k == 1 ? xasprintf("p_%s", p->column) : xasprintf("p_%s_%d", p->column, k);
        }
        const char *sqltype = p->type == PT_DOUBLE ? "REAL" : p->type == PT_INT ? "INTEGER" : "TEXT";
        char *sql = xasprintf("ALTER TABLE jobs ADD COLUMN \"%s\" %s", name, sqltype);
        int rc = db_exec(db, sql);
        free(sql);
        if (rc != 0) {
            free(name);
            return -1;
        }
        st = db_stmt(db, "INSERT INTO param_columns(param, column_name, type) VALUES (?, ?, ?)");
        if (!st) {
            free(name);
            return -1;
        }
        sqlite3_bind_text(st, 1, p->name, -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(st, 2, name, -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(st, 3, ptype_name(p->type), -1, SQLITE_STATIC);
        if (db_step_done(db, st) != 0) {
            free(name);
            return -1;
        }
        si->col[i] = name;
        si->coltype[i] = xstrdup(ptype_name(p->type));
    }
    struct sbuf sql = {0};
    sbuf_add(&sql,
             "INSERT INTO jobs(hash, scene, replica, params, Nc_eff, max_attempts, time_limit_s, grace_s, "
             "threads, run_dir, created_at, state_changed_at");
    int nb = 12;
    for (int i = 0; i < d->n; i++)
        if (si->col[i]) sbuf_addf(&sql, ", \"%s\"", si->col[i]), nb++;
    sbuf_add(&sql, ") VALUES (?");
    for (int i = 1; i < nb; i++)
        sbuf_add(&sql, ", ?");
    sbuf_add(&sql, ") ON CONFLICT(hash) DO NOTHING");
    int rc = sqlite3_prepare_v3(db_sql(db), sbuf_str(&sql), -1, SQLITE_PREPARE_PERSISTENT, &si->ins, NULL);
    sbuf_free(&sql);
    if (rc != SQLITE_OK) return db_fail(db, "cannot prepare the job insert: %s", sqlite3_errmsg(db_sql(db)));
    return 0;
}

static void scene_ins_free(struct scene_ins *si)
{
    if (si->col)
        for (int i = 0; i < si->desc->n; i++) {
            free(si->col[i]);
            free(si->coltype[i]);
        }
    free(si->col);
    free(si->coltype);
    sqlite3_finalize(si->ins);
}

static double value_num(const struct dparam *p, const struct pval *v)
{
    return p->type == PT_DOUBLE ? v->d : (double)v->i;
}

static int apply_one(void *vctx, const struct cjob *job)
{
    struct apply_ctx *a = vctx;
    struct db *db = a->db;
    struct scene_ins *si = NULL;
    for (int k = 0; k < a->nsc; k++)
        if (a->sc[k].desc == job->desc) si = &a->sc[k];
    if (!si) return db_fail(db, "internal error: scene %s has no insert statement", job->scene);
    const struct demdesc *d = job->desc;
    sqlite3_stmt *st = si->ins;
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
    char *run_dir = jobs_run_dir(db_path(db), job->hash);
    double ncv = 0;
    int im = demdesc_find(d, "model"), in = demdesc_find(d, "Nc"), ik = demdesc_find(d, "kn"),
        iq = demdesc_find(d, "Q");
    int have_nce =
        im >= 0 && in >= 0 && ik >= 0 && iq >= 0 &&
        nc_eff(job->values[im].s, value_num(&d->p[in], &job->values[in]),
               value_num(&d->p[ik], &job->values[ik]), value_num(&d->p[iq], &job->values[iq]), &ncv);
    /* SQLITE_STATIC: every bound string outlives the sqlite3_step below */
    sqlite3_bind_text(st, 1, job->hash, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, job->scene, -1, SQLITE_STATIC);
    sqlite3_bind_int(st, 3, job->replica);
    sqlite3_bind_text(st, 4, job->identity, -1, SQLITE_STATIC);
    if (have_nce) sqlite3_bind_double(st, 5, ncv);
    sqlite3_bind_int(st, 6, campaign_max_attempts(a->c));
    if (campaign_time_limit(a->c) > 0) sqlite3_bind_double(st, 7, campaign_time_limit(a->c));
    sqlite3_bind_double(st, 8, campaign_grace(a->c));
    if (campaign_threads(a->c) > 0) sqlite3_bind_int(st, 9, campaign_threads(a->c));
    sqlite3_bind_text(st, 10, run_dir, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 11, a->now);
    sqlite3_bind_double(st, 12, a->now);
    int b = 13;
    for (int i = 0; i < d->n; i++) {
        if (!si->col[i]) continue;
        const struct dparam *p = &d->p[i];
        const struct pval *v = &job->values[i];
        const char *ct = si->coltype[i];
        if (!strcmp(ct, "double"))
            sqlite3_bind_double(st, b, value_num(p, v));
        else if (!strcmp(ct, "int"))
            sqlite3_bind_int64(st, b, p->type == PT_INT ? v->i : (long long)llround(value_num(p, v)));
        else
            sqlite3_bind_text(st, b, job->texts[i], -1, SQLITE_STATIC);
        b++;
    }
    int step = sqlite3_step(st);
    sqlite3_reset(st);
    free(run_dir);
    if (step != SQLITE_DONE)
        return db_fail(db, "cannot insert job %.12s: %s", job->hash, sqlite3_errmsg(db_sql(db)));
    long long id;
    a->counts->n_jobs++;
    if (sqlite3_changes(db_sql(db)) == 1) {
        id = sqlite3_last_insert_rowid(db_sql(db));
        a->counts->n_new++;
    } else {
        sqlite3_stmt *q = db_stmt(db, "SELECT id, state FROM jobs WHERE hash = ?");
        if (!q) return -1;
        sqlite3_bind_text(q, 1, job->hash, -1, SQLITE_TRANSIENT);
        if (sqlite3_step(q) != SQLITE_ROW) {
            sqlite3_reset(q);
            return db_fail(db, "job %.12s vanished during insertion", job->hash);
        }
        id = sqlite3_column_int64(q, 0);
        int s = job_state_parse((const char *)sqlite3_column_text(q, 1));
        if (s >= 0) a->counts->by_state[s]++;
        sqlite3_reset(q);
    }
    sqlite3_stmt *m =
        db_stmt(db, "INSERT OR IGNORE INTO campaign_jobs(campaign_id, job_id, position) VALUES (?,?,?)");
    if (!m) return -1;
    sqlite3_bind_int64(m, 1, a->campaign_id);
    sqlite3_bind_int64(m, 2, id);
    sqlite3_bind_int64(m, 3, (sqlite3_int64)job->index);
    return db_step_done(db, m);
}

/* scene tables of a campaign, in order: walk one expansion step per scene is overkill, so collect them
 * from the jobs as they come (a scene's first job creates its statement) */
static int apply_first(void *vctx, const struct cjob *job)
{
    struct apply_ctx *a = vctx;
    int found = 0;
    for (int k = 0; k < a->nsc; k++)
        if (a->sc[k].desc == job->desc) found = 1;
    if (!found) {
        a->sc = xreallocarray(a->sc, (size_t)a->nsc + 1, sizeof *a->sc);
        memset(&a->sc[a->nsc], 0, sizeof *a->sc);
        a->sc[a->nsc].desc = job->desc;
        a->nsc++;
        if (ensure_columns(a->db, &a->sc[a->nsc - 1]) != 0) return -1;
    }
    return apply_one(vctx, job);
}

int jobs_apply(struct db *db, struct campaign *c, const struct jobs_prov *prov, struct jobs_counts *counts)
{
    struct apply_ctx a = {db, c, NULL, 0, 0, counts, now_wall(), 0};
    char *axes = campaign_axes_json(c);
    memset(counts, 0, sizeof *counts);
    /* a large campaign touches every page of the hash index in random order: keep them all in memory for the
     * transaction (a limit, allocated on demand), instead of spilling to the WAL and reading back */
    db_exec(db, "PRAGMA cache_size = -262144");
    if (db_begin(db) != 0) {
        free(axes);
        return -1;
    }
    sqlite3_stmt *st = db_stmt(db, "INSERT INTO campaigns(name, created_at) VALUES (?, ?) "
                                   "ON CONFLICT(name) DO UPDATE SET name = excluded.name RETURNING id");
    if (!st) goto fail;
    sqlite3_bind_text(st, 1, campaign_name(c), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 2, a.now);
    if (sqlite3_step(st) != SQLITE_ROW) {
        db_fail(db, "cannot register campaign %s: %s", campaign_name(c), sqlite3_errmsg(db_sql(db)));
        sqlite3_reset(st);
        goto fail;
    }
    a.campaign_id = counts->campaign_id = sqlite3_column_int64(st, 0);
    sqlite3_reset(st);
    if (campaign_expand(c, apply_first, &a, NULL) != 0) goto fail;
    st = db_stmt(db, "UPDATE jobs SET max_attempts = ?, time_limit_s = ?, grace_s = ?, threads = ? "
                     "WHERE id IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?) "
                     "AND state IN ('pending', 'failed', 'cancelled')");
    if (!st) goto fail;
    sqlite3_bind_int(st, 1, campaign_max_attempts(c));
    if (campaign_time_limit(c) > 0) sqlite3_bind_double(st, 2, campaign_time_limit(c));
    sqlite3_bind_double(st, 3, campaign_grace(c));
    if (campaign_threads(c) > 0) sqlite3_bind_int(st, 4, campaign_threads(c));
    sqlite3_bind_int64(st, 5, a.campaign_id);
    if (db_step_done(db, st) != 0) goto fail;
    char sha[65];
    sha256_hex(campaign_text(c), strlen(campaign_text(c)), sha);
    st = db_stmt(
        db, "INSERT INTO campaign_revisions(campaign_id, file, yaml_text, yaml_sha256, axes, command_line, "
            "sweep_version, dem_path, dem_version, dem_sha256, n_jobs, n_new, applied_at, last_run_at) "
            "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?) ON CONFLICT(campaign_id, yaml_sha256) DO UPDATE SET "
            "last_run_at = excluded.last_run_at, command_line = excluded.command_line, "
            "dem_path = excluded.dem_path, dem_version = excluded.dem_version, "
            "dem_sha256 = excluded.dem_sha256, file = excluded.file");
    if (!st) goto fail;
    sqlite3_bind_int64(st, 1, a.campaign_id);
    sqlite3_bind_text(st, 2, campaign_file(c), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 3, campaign_text(c), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 4, sha, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 5, axes, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 6, prov->command_line, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 7, COHESIM_VERSION " (git " COHESIM_GIT ")", -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 8, prov->dem_path, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 9, prov->dem_version, -1, SQLITE_TRANSIENT);
    if (prov->dem_sha256) sqlite3_bind_text(st, 10, prov->dem_sha256, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 11, (sqlite3_int64)counts->n_jobs);
    sqlite3_bind_int64(st, 12, (sqlite3_int64)counts->n_new);
    sqlite3_bind_double(st, 13, a.now);
    sqlite3_bind_double(st, 14, a.now);
    if (db_step_done(db, st) != 0) goto fail;
    if (db_commit(db) != 0) goto fail;
    db_exec(db, "PRAGMA cache_size = -16384");
    for (int k = 0; k < a.nsc; k++)
        scene_ins_free(&a.sc[k]);
    free(a.sc);
    free(axes);
    return 0;
fail:
    db_rollback(db);
    db_exec(db, "PRAGMA cache_size = -16384");
    for (int k = 0; k < a.nsc; k++)
        scene_ins_free(&a.sc[k]);
    free(a.sc);
    free(axes);
    return -1;
}

struct plan_ctx {
    struct db *db;
    struct campaign *c;
    int verbose;
    FILE *out;
    struct jobs_counts *counts;
};

static int plan_one(void *vctx, const struct cjob *job)
{
    struct plan_ctx *p = vctx;
    int state = -1;
    p->counts->n_jobs++;
    if (p->db) {
        sqlite3_stmt *q = db_stmt(p->db, "SELECT state FROM jobs WHERE hash = ?");
        if (!q) return -1;
        sqlite3_bind_text(q, 1, job->hash, -1, SQLITE_TRANSIENT);
        if (sqlite3_step(q) == SQLITE_ROW) state = job_state_parse((const char *)sqlite3_column_text(q, 0));
        sqlite3_reset(q);
    }
    if (state < 0)
        p->counts->n_new++;
    else
        p->counts->by_state[state]++;
    if (p->verbose) {
        fprintf(p->out, "  %-9s %.12s  %s", state < 0 ? "new" : job_state_name(state), job->hash, job->scene);
        for (int a = 0; a < campaign_naxes(p->c); a++) {
            int i = demdesc_find(job->desc, campaign_axis(p->c, a));
            if (i >= 0) fprintf(p->out, " %s=%s", job->desc->p[i].name, job->texts[i]);
        }
        if (job->replica) fprintf(p->out, " replica=%d", job->replica);
        fprintf(p->out, "\n");
    }
    return 0;
}

int jobs_plan(struct db *db, struct campaign *c, int verbose, FILE *out, struct jobs_counts *counts)
{
    struct plan_ctx p = {db, c, verbose, out, counts};
    memset(counts, 0, sizeof *counts);
    if (db && db_exec(db, "BEGIN") != 0) return -1; /* one read snapshot */
    int rc = campaign_expand(c, plan_one, &p, NULL);
    if (db) db_exec(db, "COMMIT");
    return rc;
}
