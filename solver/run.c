/* run.c: the run directory of one `dem` run (schema/dem-cli.md): params, log, summary.yaml last. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic.h"
#include "cg.h"
#include "checkpoint.h"
#include "h5io.h"
#include "scene.h"
#include "scene_flow.h"
#include "sim.h"
#include "summary.h"
#include "util.h"

#include <signal.h>
#include <stdarg.h>

/* The one piece of process-wide state: a signal arrived (SIGTERM/SIGINT). The handler only sets it; the
 * run loop sees it within CHUNK_STEPS steps, writes a checkpoint and exits with EXIT_STOPPED. */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
}

static void logf_(const char *dir, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Append one line to RUN_DIR/log (best effort: a log failure never stops a run). */
static void logf_(const char *dir, const char *fmt, ...)
{
    char *path = xasprintf("%s/log", dir);
    FILE *f = fopen(path, "a");
    free(path);
    if (!f) return;
    va_list ap;
    va_start(ap, fmt);
    vfprintf(f, fmt, ap);
    va_end(ap);
    fputc('\n', f);
    fclose(f);
}

/* The exit status of a failure to create or write a run-directory file, by its errno: the file system
 * is full or failing (EXIT_IO: worth retrying from the checkpoint), or the path cannot be used (a
 * permission, a file in the way, a read-only file system: EXIT_BADINPUT). */
static int io_status(int err)
{
    return err == ENOSPC || err == EDQUOT || err == EIO || err == EFBIG ? EXIT_IO : EXIT_BADINPUT;
}

/* mkdir -p: every missing component of dir is created. Returns 0, or the exit status of the failure
 * (io_status). */
static int make_dir(const char *dir, char **cause)
{
    char *path = xstrdup(dir);
    for (char *q = path + 1;; q++) {
        char c = *q;
        if (c != '/' && c != '\0') continue;
        *q = '\0';
        if (mkdir(path, 0777) != 0 && errno != EEXIST) {
            int e = errno;
            *cause = xasprintf("--out %s: cannot create directory %s: %s", dir, path, strerror(e));
            free(path);
            return io_status(e);
        }
        *q = c;
        if (c == '\0') break;
    }
    free(path);
    struct stat st;
    if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) return 0;
    *cause = xasprintf("--out %s: exists and is not a directory", dir);
    return EXIT_BADINPUT;
}

static int write_params(const struct params *p, const char *dir, char **cause)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    params_write(p, f);
    fclose(f);
    char *path = xasprintf("%s/params", dir);
    int rc = atomic_write_file(path, buf, n, cause);
    int err = errno;
    free(path);
    free(buf);
    errno = err;
    return rc;
}

/* summary.yaml: flat key: value (summary.h: libyaml emitter, atomic), written last: its presence means the
 * run finished. */
static int write_summary(const struct results *res, const char *dir, char **cause)
{
    summary *sm = summary_create();
    for (int k = 0; k < res->n; k++) {
        if (res->kv[k].is_text) summary_set_str(sm, res->kv[k].key, res->kv[k].text);
        else if (res->kv[k].value == floor(res->kv[k].value) && fabs(res->kv[k].value) < 1e15)
            summary_set_i64(sm, res->kv[k].key, (int64_t)res->kv[k].value); /* counts and 0/1 flags */
        else summary_set_f64(sm, res->kv[k].key, res->kv[k].value);
    }
    char *path = xasprintf("%s/summary.yaml", dir);
    int rc = summary_write(sm, path, cause);
    free(path);
    summary_destroy(sm);
    return rc;
}

struct pctx {
    h5io *h;
};

static void param_attr(void *ctx, const char *name, const char *unit, double value, const char *text)
{
    (void)unit;
    h5io *h = ((struct pctx *)ctx)->h;
    if (strcmp(name, "model") == 0 || strcmp(name, "prepare") == 0) /* the choices: their words */
        h5io_set_str(h, "/params", name, text);
    else if (strcmp(name, "seed") == 0 || strcmp(name, "threads") == 0)
        h5io_set_i64(h, "/params", name, (int64_t)strtoll(text, NULL, 10)); /* exact beyond 2^53 */
    else h5io_set_f64(h, "/params", name, value);
}

/* result.h5 (schema/result-h5.md): scalar results and parameters as attributes, depth profiles and time
 * series as datasets with units. */
static int write_result_h5(const char *dir, const struct params *p, const struct results *res,
                           const struct cg_profile *prof, const struct flow *f, char **cause)
{
    char *path = xasprintf("%s/result.h5", dir);
    h5io *h = h5io_create(path, "cohesim-result", 1, cause);
    free(path);
    if (!h) return -1;
    h5io_set_str(h, "/", "units", "length d, time (d/g)^1/2, force m g, mass m (mean grain mass), angles deg");
    h5io_set_str(h, "/", "dem_version", COHESIM_VERSION);
    h5io_set_str(h, "/", "dem_build", COHESIM_GIT " " COHESIM_CC " " COHESIM_CFLAGS);
    for (int k = 0; k < res->n; k++) {
        if (res->kv[k].is_text) h5io_set_str(h, "/", res->kv[k].key, res->kv[k].text);
        else h5io_set_f64(h, "/", res->kv[k].key, res->kv[k].value);
    }
    h5io_group(h, "/params", "every input parameter of the run (units: dem --help)");
    struct pctx pc = {h};
    params_visit(p, param_attr, &pc);
    if (prof) {
        h5io_group(h, "/profiles", "time-averaged depth profiles, coarse-grained (docs/coarse-graining.md)");
        h5io_set_i64(h, "/profiles", "snapshots", prof->snapshots);
        h5io_set_f64(h, "/profiles", "kernel_width", p->cg_width);
        h5io_set_str(h, "/profiles", "kernel", "gaussian, truncated at 3c");
        size_t nf = 0;
        const struct cg_field *fl = cg_fields(&nf);
        for (size_t k = 0; k < nf; k++) {
            char ds[96];
            snprintf(ds, sizeof ds, "/profiles/%s", fl[k].name);
            h5io_write_f64(h, ds, prof->nz, cg_field_data(prof, &fl[k]), fl[k].unit, fl[k].what);
        }
    }
    if (f && f->nts > 0) {
        static const char *names[FLOW_TS_COLS] = {"t", "theta", "ke_per_grain", "base_balance_x", "base_balance_z",
                                                  "mean_vx"};
        static const char *units[FLOW_TS_COLS] = {"(d/g)^1/2", "deg", "m g d", "-", "-", "(g d)^1/2"};
        static const char *what[FLOW_TS_COLS] = {"time of the sample", "inclination", "kinetic energy per mobile grain",
                                                 "base traction x / (M g sin theta)", "base traction z / (M g cos theta)",
                                                 "mass-averaged downslope velocity of the mobile grains"};
        h5io_group(h, "/timeseries", "one row per sample (every sample-every)");
        double *col = xmalloc((size_t)f->nts * sizeof *col);
        for (int c = 0; c < FLOW_TS_COLS; c++) {
            for (int64_t k = 0; k < f->nts; k++) col[k] = f->ts[FLOW_TS_COLS * k + c];
            char ds[64];
            snprintf(ds, sizeof ds, "/timeseries/%s", names[c]);
            h5io_write_f64(h, ds, (size_t)f->nts, col, units[c], what[c]);
        }
        free(col);
    }
    int rc = h5io_commit(h);
    if (rc) *cause = xasprintf("%s", h5io_errmsg(h));
    h5io_close(h);
    return rc ? -1 : 0;
}

static int finish(const char *dir, const struct params *p, struct results *res, const struct cg_profile *prof,
                  const struct flow *f, double wall_total, double psteps, double wall_here)
{
    char *cause = NULL;
    results_add(res, "wall_s", wall_total);
    results_add(res, "particle_steps_per_s", wall_here > 0 ? psteps / wall_here : 0);
    results_add_text(res, "dem_version", COHESIM_VERSION);
    if (write_result_h5(dir, p, res, prof, f, &cause) || write_summary(res, dir, &cause)) {
        fprintf(stderr, "dem: %s\n", cause);
        logf_(dir, "error: %s", cause);
        free(cause);
        return EXIT_IO; /* no summary.yaml: not finished; the final checkpoint lets a resume redo this */
    }
    logf_(dir, "finished: wall %.1f s", wall_total);
    return 0;
}

/* The run loop of a flow scene: advance, checkpoint on schedule and on signals, finish. */
static int run_flow(struct flow *f, const char *dir)
{
    struct sim *s = f->s;
    char *ckpt = xasprintf("%s/checkpoint.h5", dir), *cause = NULL;
    atomic_cleanup_stale(ckpt);
    f->stop = &stop_signal;
    if (flow_snapshots_open(f, dir, &cause)) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        free(ckpt);
        return EXIT_IO;
    }
    const double w0 = wall_seconds(), wall_before = f->st.wall_s;
    const int64_t step0 = s->step;
    int rc;
    for (;;) {
        double due = s->time + s->p.checkpoint_every, wall_due = wall_seconds() + s->p.checkpoint_wall;
        rc = flow_advance(f, due, wall_due);
        f->st.wall_s = wall_before + (wall_seconds() - w0);
        if (stop_signal) rc = EXIT_STOPPED;
        /* (when t-max falls in the chunk that made a checkpoint due, the final checkpoint is written at
         * the same step once more: it must, since the scene state, e.g. timed_out, changed since) */
        if (rc == 1 || rc == EXIT_STOPPED || rc == 0) {
            double c0 = wall_seconds();
            if (checkpoint_write(f, ckpt, &cause)) {
                fprintf(stderr, "dem: %s\n", cause);
                logf_(dir, "checkpoint failed: %s", cause);
                free(cause);
                free(ckpt);
                return EXIT_IO; /* previous checkpoint intact; the orchestrator retries from it */
            }
            logf_(dir, "checkpoint at t = %.6g (step %lld), %.3f s", s->time, (long long)s->step,
                  wall_seconds() - c0);
        }
        if (rc == 1) continue;
        break;
    }
    free(ckpt);
    if (rc == EXIT_STOPPED) {
        logf_(dir, "stopped by signal %d at step %lld; resumable", (int)stop_signal, (long long)s->step);
        fprintf(stderr, "dem: stopped by signal %d at t = %g; checkpoint written (dem resume %s)\n",
                (int)stop_signal, s->time, dir);
        return EXIT_STOPPED;
    }
    if (rc) {
        fprintf(stderr, "dem: %s\n", s->error ? s->error : "failed");
        logf_(dir, "error: %s", s->error ? s->error : "failed");
        return rc;
    }
    struct results res = {0};
    results_add_text(&res, "scene", params_scene_name(s->p.scene));
    results_add_text(&res, "model", params_model_name(s->p.model));
    struct cg_profile *prof = NULL;
    if (flow_results(f, &res, &prof, &cause)) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        cg_profile_destroy(prof);
        return EXIT_UNSTABLE;
    }
    double psteps = (double)s->nm * (double)(s->step - step0);
    rc = finish(dir, &s->p, &res, prof, f, f->st.wall_s, psteps, wall_seconds() - w0);
    cg_profile_destroy(prof);
    return rc;
}

int run_start(const struct params *p, const char *out_dir)
{
    char *cause = NULL;
    install_signals(); /* before anything slow: a signal while the scene is built is a stop, not a kill */
    int drc = make_dir(out_dir, &cause);
    if (drc == 0 && write_params(p, out_dir, &cause)) drc = io_status(errno);
    if (drc) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        return drc;
    }
    logf_(out_dir, "dem %s (git %s): %s run", COHESIM_VERSION, COHESIM_GIT, params_scene_name(p->scene));
    static const char *outputs[] = {"result.h5", "summary.yaml", "params"}; /* leftovers of a killed writer */
    for (size_t k = 0; k < sizeof outputs / sizeof outputs[0]; k++) {
        char *path = xasprintf("%s/%s", out_dir, outputs[k]);
        atomic_cleanup_stale(path);
        free(path);
    }
    if (p->scene != SCENE_COLLISION) {
        int rc = 0;
        struct flow *f = flow_create(p, &rc, &cause);
        if (!f) {
            fprintf(stderr, "dem: %s\n", cause);
            logf_(out_dir, "error: %s", cause);
            free(cause);
            return rc;
        }
        logf_(out_dir, "%d mobile + %d base grains, dt = %.6g", f->s->nm, f->s->n - f->s->nm, f->s->dt);
        rc = run_flow(f, out_dir);
        flow_destroy(f);
        return rc;
    }
    struct results res = {0};
    double t0 = wall_seconds();
    int rc = scene_collision_results(p, &res, &cause);
    if (rc) {
        fprintf(stderr, "dem: %s\n", cause ? cause : "failed");
        free(cause);
        return rc;
    }
    double wall = wall_seconds() - t0;
    return finish(out_dir, p, &res, NULL, NULL, wall, results_get(&res, "n_grains") * results_get(&res, "steps"),
                  wall);
}

int run_resume(const char *out_dir, int argc, char **argv)
{
    install_signals(); /* a signal while the checkpoint is read is a stop, not a kill */
    char *ckpt = xasprintf("%s/checkpoint.h5", out_dir), *cause = NULL;
    struct flow *f = checkpoint_read(ckpt, &cause);
    free(ckpt);
    if (!f) {
        fprintf(stderr, "dem: resume: checkpoint unusable: %s\n", cause);
        free(cause);
        return EXIT_BADINPUT;
    }
    /* Only --t-max (how long: physics unchanged until then) and --threads (a resource: the forces of any thread
     * count agree to rounding, tests/solver/test_contact.c, so a resume on another count continues the same
     * physics but is bit-identical only on the same count) may change on resume, each at most once. */
    static const char *const resumable[] = {"t-max", "threads"};
    const char *given[2] = {NULL, NULL};
    for (int k = 0; k < argc; k++) {
        const char *a = argv[k], *val = NULL;
        int which = -1;
        for (int w = 0; w < 2 && which < 0; w++) {
            size_t n = strlen(resumable[w]);
            if (strncmp(a, "--", 2) || strncmp(a + 2, resumable[w], n)) continue;
            if (a[2 + n] == '=') val = a + 3 + n, which = w;
            else if (a[2 + n] == '\0' && k + 1 < argc) val = argv[++k], which = w;
        }
        int rc = EXIT_BADINPUT;
        if (which < 0) cause = xasprintf("resume accepts only --t-max T and --threads N, not '%s'", a);
        else if (given[which])
            cause = xasprintf("--%s given twice ('%s', then '%s'); give it once", resumable[which], given[which], val);
        else rc = params_set(&f->s->p, resumable[which], val, &cause);
        if (which >= 0) given[which] = val;
        if (rc) {
            fprintf(stderr, "dem: %s\n", cause);
            free(cause);
            flow_destroy(f);
            return EXIT_BADINPUT;
        }
    }
    logf_(out_dir, "resumed at t = %.6g (step %lld), t-max %g, threads %lld", f->s->time, (long long)f->s->step,
          f->s->p.t_max, (long long)f->s->p.threads);
    int rc = run_flow(f, out_dir);
    flow_destroy(f);
    return rc;
}
