/* run.c: the run directory of one `dem` run (schema/dem-cli.md): params, log, summary.yaml last. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic.h"
#include "scene.h"
#include "util.h"

/* mkdir -p: every missing component of dir is created. */
static int make_dir(const char *dir, char **cause)
{
    char *path = xstrdup(dir);
    for (char *q = path + 1;; q++) {
        char c = *q;
        if (c != '/' && c != '\0') continue;
        *q = '\0';
        if (mkdir(path, 0777) != 0 && errno != EEXIST) {
            *cause = xasprintf("--out %s: cannot create directory %s: %s", dir, path, strerror(errno));
            free(path);
            return -1;
        }
        *q = c;
        if (c == '\0') break;
    }
    free(path);
    struct stat st;
    if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) return 0;
    *cause = xasprintf("--out %s: exists and is not a directory", dir);
    return -1;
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
    free(path);
    free(buf);
    return rc;
}

/* summary.yaml: flat key: value, written atomically and last (its presence means the run finished). */
static int write_summary(const struct results *res, const char *dir, char **cause)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    fprintf(f, "# dem summary; units: length d, time (d/g)^1/2, force m g, angles deg\n");
    for (int k = 0; k < res->n; k++) {
        const struct result_kv *kv = &res->kv[k];
        if (kv->is_text) fprintf(f, "%s: %s\n", kv->key, kv->text);
        else if (isfinite(kv->value)) fprintf(f, "%s: %.17g\n", kv->key, kv->value);
        else fprintf(f, "%s: %s\n", kv->key, isnan(kv->value) ? ".nan" : (kv->value > 0 ? ".inf" : "-.inf"));
    }
    fclose(f);
    char *path = xasprintf("%s/summary.yaml", dir);
    int rc = atomic_write_file(path, buf, n, cause);
    free(path);
    free(buf);
    return rc;
}

int run_start(const struct params *p, const char *out_dir)
{
    char *cause = NULL;
    if (make_dir(out_dir, &cause) || write_params(p, out_dir, &cause)) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        return EXIT_BADINPUT;
    }
    struct results res = {0};
    double t0 = wall_seconds();
    int rc = scene_run(p, out_dir, &res, &cause);
    if (rc) {
        fprintf(stderr, "dem: %s\n", cause ? cause : "failed");
        free(cause);
        return rc;
    }
    double wall = wall_seconds() - t0;
    results_add(&res, "wall_s", wall);
    double ps = results_get(&res, "n_grains") * results_get(&res, "steps");
    results_add(&res, "particle_steps_per_s", wall > 0 ? ps / wall : 0);
    results_add_text(&res, "dem_version", COHESIM_VERSION);
    if (write_summary(&res, out_dir, &cause)) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        return 1;
    }
    return 0;
}

int run_resume(const char *out_dir, int argc, char **argv)
{
    (void)argc, (void)argv;
    fprintf(stderr, "dem: resume %s: no checkpoint support yet\n", out_dir);
    return EXIT_BADINPUT;
}

int scene_run(const struct params *p, const char *out_dir, struct results *res, char **cause)
{
    (void)out_dir;
    results_add_text(res, "scene", params_scene_name(p->scene));
    results_add_text(res, "model", params_model_name(p->model));
    if (p->scene == SCENE_COLLISION) {
        struct collision_out o;
        int rc = scene_collision(p, &o, cause);
        if (rc) return rc;
        results_add(res, "n_grains", 2);
        results_add(res, "steps", (double)o.steps);
        results_add(res, "sim_time", o.steps * o.dt);
        results_add(res, "dt", o.dt);
        results_add(res, "restitution", o.restitution);
        results_add(res, "contact_time", o.contact_time);
        results_add(res, "max_overlap", o.max_overlap);
        results_add(res, "stuck", o.stuck);
        results_add(res, "tangential_restitution", o.tangential_restitution);
        return 0;
    }
    *cause = xasprintf("scene %s is not implemented yet", params_scene_name(p->scene));
    return EXIT_BADINPUT;
}
