/* eta.c: see eta.h. */
#include "eta.h"

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "jobs.h"
#include "xalloc.h"

void format_duration(double s, char *buf, size_t n)
{
    if (s < 0 || !isfinite(s))
        snprintf(buf, n, "?");
    else if (s < 60)
        snprintf(buf, n, "%.0fs", s);
    else if (s < 3600)
        snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else
        snprintf(buf, n, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

double eta_schedule(const double *running, int nr, const double *pending, int np, int slots)
{
    if (slots < 1) slots = 1;
    double *free_at = xcalloc((size_t)slots, sizeof *free_at); /* when each slot is next free */
    double end = 0;
    for (int q = 0; q < nr + np; q++) {
        int s = 0; /* the slot that frees first */
        for (int k = 1; k < slots; k++)
            if (free_at[k] < free_at[s]) s = k;
        free_at[s] += q < nr ? running[q] : pending[q - nr];
        if (free_at[s] > end) end = free_at[s];
    }
    free(free_at);
    return end;
}

/* one finished job: its scene, contact model ("" when not set), k_n and pile height H (NaN when not set),
 * total wall time */
struct done_job {
    char *scene, *model;
    double kn, H, wall;
    double rate; /* wall seconds per unit of simulated time (its results' sim_time), NaN when unknown */
};

static const char *text_or_empty(sqlite3_stmt *st, int col)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    return t ? (const char *)t : "";
}

/* column i of st as a number, NaN when NULL */
static double col_num(sqlite3_stmt *st, int i)
{
    return sqlite3_column_type(st, i) == SQLITE_NULL ? NAN : sqlite3_column_double(st, i);
}

/* 1 when the jobs table has the column (parameter columns come with the campaigns), 0 if not, -1: error */
static int jobs_has_column(struct db *db, const char *name)
{
    sqlite3_stmt *st = db_stmt(db, "SELECT count(*) FROM pragma_table_info('jobs') WHERE name = ?");
    if (!st) return -1;
    sqlite3_bind_text(st, 1, name, -1, SQLITE_TRANSIENT);
    const int has = sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0);
    sqlite3_reset(st);
    return has;
}

static int same_kn(double a, double b)
{
    return (isnan(a) && isnan(b)) || (!isnan(a) && !isnan(b) && fabs(a - b) <= 1e-9 * fabs(b));
}

/* one set of done jobs in predict: the sum, count and largest of their (scaled) wall times, and the sum and
 * count of their (scaled) rates */
struct tier {
    double sum, max, rate_sum;
    int n, n_rate;
};

static void tier_add(struct tier *t, double wall, double rate)
{
    t->sum += wall, t->n++, t->max = fmax(t->max, wall);
    if (!isnan(rate)) t->rate_sum += rate, t->n_rate++;
}

/* The predicted wall time of a job of scene, model, kn and pile height H from the done jobs d[0..nd) (eta.h):
 * those of its scene, model and k_n; else of its scene and model, scaled by (k_n/k_n')^1/2 (k_n of another
 * model is another quantity: Hertz-DMT's has other units); else of its scene; else all. Each done job's wall
 * time is first scaled by H/H' when both have a height (the grains, and so the cost of a step, grow with
 * it). The mean of that set, and in *longest its largest value (the same scaling). *own = 1 when it comes
 * from the first. *to_tmax: the time to run to t-max tmax at the mean rate of the same set (wall seconds per
 * simulated time, the same scalings), never below the mean; the mean when tmax or the rates are unknown.
 * nd > 0. */
static double predict(const struct done_job *d, int nd, const char *scene, const char *model, double kn,
                      double H, double tmax, int *own, double *longest, double *to_tmax)
{
    struct tier own_t = {0}, scaled = {0}, same_scene = {0}, all = {0};
    for (int k = 0; k < nd; k++) {
        const double f = H > 0 && d[k].H > 0 ? H / d[k].H : 1.0, wall = d[k].wall * f, rate = d[k].rate * f;
        tier_add(&all, wall, rate);
        if (strcmp(d[k].scene, scene) != 0) continue;
        tier_add(&same_scene, wall, rate);
        if (strcmp(d[k].model, model) != 0) continue;
        if (same_kn(d[k].kn, kn)) tier_add(&own_t, wall, rate);
        if (!isnan(kn) && !isnan(d[k].kn) && d[k].kn > 0) {
            const double g = sqrt(kn / d[k].kn);
            tier_add(&scaled, wall * g, rate * g);
        }
    }
    *own = own_t.n > 0;
    const struct tier *t = own_t.n ? &own_t : scaled.n ? &scaled : same_scene.n ? &same_scene : &all;
    const double mean = t->sum / t->n;
    *longest = t->max;
    *to_tmax = tmax > 0 && t->n_rate ? fmax(mean, t->rate_sum / t->n_rate * tmax) : mean;
    return mean;
}

/* The value of "KEY: value" in the run directory's params file (dem's record of its parameters), or NaN. */
static double param_value(const char *run_dir, const char *key)
{
    char *path = xasprintf("%s/params", run_dir);
    FILE *f = fopen(path, "r");
    free(path);
    double v = NAN;
    if (!f) return v;
    char line[512];
    const size_t kl = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, kl) && line[kl] == ':') v = strtod(line + kl + 1, NULL);
    fclose(f);
    return v;
}

/* The text after prefix in line, or NULL when line does not hold it. */
static const char *after(const char *line, const char *prefix)
{
    const char *p = strstr(line, prefix);
    return p ? p + strlen(prefix) : NULL;
}

/* The wall time a running attempt still needs to reach its t-max (params', or the one its "resumed at" line
 * names), from its own progress in its run directory's log: the simulated time t0 at which the attempt began
 * (its "resumed at t = " line, or 0 after a fresh start's "dem ..." header), that of its last checkpoint t1
 * (written at the log's mtime), and the
 * attempt's start (wall time started_at): (t-max - t1) / rate - (now - mtime), rate = (t1 - t0) / (mtime -
 * started_at). An upper bound: a run may end before t-max (steady, arrested, at rest). -1 when the log does
 * not tell (no checkpoint yet in this attempt, no t-max). */
static double progress_left(const char *run_dir, double started_at, double now)
{
    double tmax = param_value(run_dir, "t-max");
    char *path = xasprintf("%s/log", run_dir);
    struct stat sb;
    FILE *f = stat(path, &sb) == 0 ? fopen(path, "r") : NULL;
    free(path);
    if (!f) return -1;
    double t0 = NAN, t1 = NAN;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        const char *r = after(line, "resumed at t = "), *c = after(line, "checkpoint at t = ");
        if (!strncmp(line, "dem ", 4)) t0 = 0, t1 = NAN; /* a fresh start */
        else if (r) {
            t0 = strtod(r, NULL), t1 = NAN;
            const char *m = after(r, "t-max "); /* a resume may extend t-max (dem resume --t-max) */
            if (m) tmax = strtod(m, NULL);
        } else if (c)
            t1 = strtod(c, NULL);
    }
    fclose(f);
    if (!isfinite(tmax)) return -1;
    const double mtime = (double)sb.st_mtim.tv_sec + 1e-9 * (double)sb.st_mtim.tv_nsec;
    const double wall = mtime - started_at;
    if (!(t1 > t0) || !(wall > 0)) return -1;
    const double left = (tmax - t1) / ((t1 - t0) / wall) - (now - mtime);
    return left > 0 ? left : 0;
}

int eta_estimate(struct db *db, long long campaign_id, int slots, double now, struct eta *out)
{
    memset(out, 0, sizeof *out);
    out->seconds = out->seconds_max = -1;
    const int has_h = jobs_has_column(db, "H"), has_t = jobs_has_column(db, "t_max");
    if (has_h < 0 || has_t < 0) return -1;
    /* (literals: db_stmt caches by the text's address) */
#define DONE_SQL(H)                                                                                          \
    "SELECT j.scene, j.kn, t.total, j.model, " H ", r.sim_time FROM jobs j JOIN (SELECT job_id, "        \
    "sum(wall_s) AS total FROM attempts WHERE state <> 'lost' AND wall_s IS NOT NULL GROUP BY "         \
    "job_id) t ON t.job_id = j.id LEFT JOIN results r ON r.job_id = j.id WHERE j.state = 'done'"
#define LEFT_SQL(H, T)                                                                                       \
    "SELECT j.scene, j.kn, j.state, j.model, (SELECT coalesce(sum(a.wall_s), 0) FROM attempts a WHERE "      \
    "a.job_id = j.id AND a.state NOT IN ('lost', 'running', 'launching') AND a.wall_s IS NOT NULL), "        \
    "(SELECT max(a.started_at) FROM attempts a WHERE a.job_id = j.id AND a.state IN ('running', "            \
    "'launching')), j.run_dir, " H ", " T " FROM jobs j WHERE j.state IN ('pending', 'running') AND "        \
    "(?1 = 0 OR j.id IN (SELECT job_id FROM campaign_jobs WHERE campaign_id = ?1)) ORDER BY j.id"
    sqlite3_stmt *st = db_stmt(db, has_h ? DONE_SQL("j.\"H\"") : DONE_SQL("NULL"));
    if (!st) return -1;
    struct done_job *d = NULL;
    double *running = NULL, *pending = NULL, *running_max = NULL, *pending_max = NULL;
    int nd = 0, cap = 0, rc = -1, nr = 0, np = 0, cr = 0, cp = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (nd == cap) d = xrealloc(d, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *d);
        d[nd].scene = xstrdup((const char *)sqlite3_column_text(st, 0));
        d[nd].kn = col_num(st, 1);
        d[nd].wall = sqlite3_column_double(st, 2);
        d[nd].model = xstrdup(text_or_empty(st, 3));
        d[nd].H = col_num(st, 4);
        const double sim = col_num(st, 5);
        d[nd].rate = sim > 0 ? d[nd].wall / sim : NAN;
        nd++;
    }
    sqlite3_reset(st);
    const char *left_sql = has_h ? (has_t ? LEFT_SQL("j.\"H\"", "j.t_max") : LEFT_SQL("j.\"H\"", "NULL"))
                                 : (has_t ? LEFT_SQL("NULL", "j.t_max") : LEFT_SQL("NULL", "NULL"));
    st = db_stmt(db, left_sql);
    if (!st) goto done;
    sqlite3_bind_int64(st, 1, campaign_id);
    while (sqlite3_step(st) == SQLITE_ROW) {
        out->left++;
        if (nd == 0) continue;
        const char *scene = (const char *)sqlite3_column_text(st, 0);
        const double kn = col_num(st, 1);
        int own = 0;
        double longest = 0;
        const double h = col_num(st, 7);
        const double tmax = col_num(st, 8);
        double upper = 0;
        const double p = predict(d, nd, scene, text_or_empty(st, 3), kn, h, tmax, &own, &longest, &upper);
        out->same_class += own;
        if (strcmp((const char *)sqlite3_column_text(st, 2), "running") == 0) {
            double ran = sqlite3_column_double(st, 4), prog = -1;
            if (sqlite3_column_type(st, 5) != SQLITE_NULL) {
                const double started = sqlite3_column_double(st, 5), since = now - started;
                ran += since > 0 ? since : 0;
                if (sqlite3_column_type(st, 6) != SQLITE_NULL) {
                    char *dir = jobs_run_dir_abs(db, (const char *)sqlite3_column_text(st, 6));
                    prog = progress_left(dir, started, now);
                    free(dir);
                }
            }
            if (nr == cr) {
                cr = cr ? 2 * cr : 16;
                running = xrealloc(running, (size_t)cr * sizeof *running);
                running_max = xrealloc(running_max, (size_t)cr * sizeof *running_max);
            }
            /* past the mean: the longest of its kind (a run to t-max) bounds it; past that, a tenth */
            double left = p - ran;
            if (left < 0.1 * p) left = longest - ran;
            left = left > 0.1 * p ? left : 0.1 * p;
            /* its own progress to t-max bounds it; past the mean of its class, it is the better guess */
            if (prog >= 0) left = ran > p ? prog : fmin(left, prog);
            /* at most: its own pace to t-max, else the class's rate to t-max, less what it has run */
            running_max[nr] = fmax(left, prog >= 0 ? prog : upper - ran);
            running[nr++] = left;
        } else {
            if (np == cp) {
                cp = cp ? 2 * cp : 64;
                pending = xrealloc(pending, (size_t)cp * sizeof *pending);
                pending_max = xrealloc(pending_max, (size_t)cp * sizeof *pending_max);
            }
            pending_max[np] = upper;
            pending[np++] = p;
        }
    }
    sqlite3_reset(st);
    out->basis = nd;
    if (nd > 0) out->seconds = out->left ? eta_schedule(running, nr, pending, np, slots) : 0;
    if (nd > 0) out->seconds_max = out->left ? eta_schedule(running_max, nr, pending_max, np, slots) : 0;
    rc = 0;
done:
    free(running);
    free(pending);
    free(running_max);
    free(pending_max);
    for (int k = 0; k < nd; k++) free(d[k].scene), free(d[k].model);
    free(d);
    return rc;
}
