/* checkpoint.c: see checkpoint.h. */
#include "checkpoint.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cg.h"
#include "h5io.h"
#include "params.h"
#include "scene_flow.h"
#include "sim.h"
#include "util.h"

/* The per-grain float64 arrays, in file order, with their units. */
struct garr {
    const char *name, *units;
    size_t offset;
};
#define G(f, u) {#f, u, offsetof(struct sim, f)}
static const struct garr grain_arrays[] = {
    G(x, "d"),           G(y, "d"),           G(z, "d"),           G(vx, "(g d)^1/2"),  G(vy, "(g d)^1/2"),
    G(vz, "(g d)^1/2"),  G(wx, "(g/d)^1/2"),  G(wy, "(g/d)^1/2"),  G(wz, "(g/d)^1/2"),  G(fx, "m g"),
    G(fy, "m g"),        G(fz, "m g"),        G(tx, "m g d"),      G(ty, "m g d"),      G(tz, "m g d"),
    G(r, "d"),           G(m, "m"),           G(invm, "1/m"),      G(invI, "1/(m d^2)"),
};
#undef G
#define NGARR (sizeof grain_arrays / sizeof grain_arrays[0])

static double **garr_ptr(struct sim *s, const struct garr *g) { return (double **)((char *)s + g->offset); }

struct attr_ctx {
    h5io *h;
    const char *obj;
};

static void put_param(void *ctx, const char *name, const char *unit, double value, const char *text)
{
    (void)unit, (void)value;
    struct attr_ctx *c = ctx;
    h5io_set_str(c->h, c->obj, name, text);
}

static void put_scalar(void *ctx, const char *name, void *ptr, int is_double, int optional)
{
    struct attr_ctx *c = ctx;
    (void)optional;
    if (is_double) h5io_set_f64(c->h, c->obj, name, *(double *)ptr);
    else h5io_set_i64(c->h, c->obj, name, *(int64_t *)ptr);
}

static void write_cg(h5io *h, const char *path, struct cg *acc)
{
    size_t n = cg_state_size(acc);
    double *buf = xmalloc(n * sizeof *buf);
    cg_state_export(acc, buf, n);
    h5io_write_f64(h, path, n, buf, "-", "coarse-graining accumulator (cg_state_export)");
    free(buf);
}

int checkpoint_write(struct flow *f, const char *path, char **cause)
{
    struct sim *s = f->s;
    h5io *h = h5io_create(path, CHECKPOINT_LAYOUT, CHECKPOINT_VERSION, cause);
    if (!h) return -1;
    h5io_set_str(h, "/", "units", "length d, time (d/g)^1/2, force m g, mass m (mean grain mass)");
    h5io_set_str(h, "/", "dem_version", COHESIM_VERSION);
    h5io_set_str(h, "/", "dem_build", COHESIM_GIT " " COHESIM_CC " " COHESIM_CFLAGS);
    h5io_set_str(h, "/", "scene", params_scene_name(s->p.scene));
    h5io_set_f64(h, "/", "time", s->time);
    h5io_set_i64(h, "/", "step", s->step);
    h5io_set_f64(h, "/", "dt", s->dt);
    h5io_set_i64(h, "/", "n", s->n);
    h5io_set_i64(h, "/", "n_mobile", s->nm);
    h5io_set_i64(h, "/", "periodic", s->periodic);
    h5io_set_f64(h, "/", "Lx", s->Lx);
    h5io_set_f64(h, "/", "Ly", s->Ly);
    h5io_set_f64(h, "/", "ke_check", s->ke_check);
    h5io_set_i64(h, "/", "sort_every", s->sort_every);
    h5io_group(h, "/params", "every input parameter, as the exact text it was parsed from");
    struct attr_ctx pc = {h, "/params"};
    params_visit(&s->p, put_param, &pc);

    h5io_group(h, "/grains", "per-grain state; [0, n_mobile) mobile, the rest frozen base grains");
    for (size_t k = 0; k < NGARR; k++) {
        char p[64];
        snprintf(p, sizeof p, "/grains/%s", grain_arrays[k].name);
        h5io_write_f64(h, p, (size_t)s->n, *garr_ptr(s, &grain_arrays[k]), grain_arrays[k].units, NULL);
    }
    h5io_write_i64(h, "/grains/id", (size_t)s->n, s->id, "-", "grain identity (stable across re-sorting)");
    uint8_t *frozen = xmalloc((size_t)s->n);
    for (int i = 0; i < s->n; i++) frozen[i] = i >= s->nm;
    h5io_write_u8(h, "/grains/frozen", (size_t)s->n, frozen, "-", "1: frozen base grain");
    free(frozen);

    const struct neigh *nb = &s->nb;
    h5io_group(h, "/contacts", "Verlet list with the tangential-spring history (solver/neigh.h)");
    int64_t *e = xmalloc((size_t)(nb->nentries ? nb->nentries : 1) * sizeof *e);
    for (int64_t k = 0; k < nb->nentries; k++) e[k] = nb->entry[k];
    h5io_write_i64(h, "/contacts/entry", (size_t)nb->nentries, e, "-", "j | image << 28, sorted by j per i");
    free(e);
    h5io_write_i64(h, "/contacts/start", (size_t)s->nm + 1, nb->start, "-", "CSR offsets per mobile grain");
    h5io_write_f64_2d(h, "/contacts/spring", (size_t)nb->nentries, 3, (const double *)nb->hist, "d",
                      "accumulated tangential displacement s per list entry");
    h5io_write_f64(h, "/contacts/x0", (size_t)s->n, nb->x0, "d", "positions at the last list build");
    h5io_write_f64(h, "/contacts/y0", (size_t)s->n, nb->y0, "d", NULL);
    h5io_write_f64(h, "/contacts/z0", (size_t)s->n, nb->z0, "d", NULL);
    h5io_set_i64(h, "/contacts", "builds", nb->builds);
    h5io_set_f64(h, "/contacts", "skin", nb->skin);
    h5io_write_u64(h, "/rng", 4, s->rng.s, "-", "xoshiro256** state");

    h5io_group(h, "/scene", "state of the scene's protocol (solver/scene_flow.h)");
    struct attr_ctx sc = {h, "/scene"};
    flow_visit_scalars(f, put_scalar, &sc);
    h5io_write_f64_2d(h, "/scene/windows", (size_t)f->nwin, FLOW_WIN_COLS, f->win, "-",
                      "window means: KE per grain (m g d), base balance x, z, mean v_x ((g d)^1/2)");
    h5io_write_f64_2d(h, "/scene/series", (size_t)f->nts, FLOW_TS_COLS, f->ts, "-",
                      "per sample: t ((d/g)^1/2), theta (deg), KE per grain (m g d), base balance x, z, "
                      "mean v_x ((g d)^1/2)");
    if (f->cg) write_cg(h, "/scene/cg", f->cg);
    if (f->cg_last) write_cg(h, "/scene/cg_last", f->cg_last);
    if (h5io_commit(h)) {
        *cause = xasprintf("cannot write checkpoint: %s", h5io_errmsg(h));
        h5io_close(h);
        return -1;
    }
    h5io_close(h);
    return 0;
}

/* ---- reading ---- */

struct read_ctx {
    h5io *h;
    int failed;
};

/* An optional scalar absent from the file (written before it existed) keeps the value already in *ptr. */
static void get_scalar(void *ctx, const char *name, void *ptr, int is_double, int optional)
{
    struct read_ctx *c = ctx;
    if (c->failed) return;
    if (optional && !h5io_has_attr(c->h, "/scene", name)) return;
    int rc = is_double ? h5io_get_f64(c->h, "/scene", name, ptr) : h5io_get_i64(c->h, "/scene", name, ptr);
    if (rc) c->failed = 1;
}

static int read_cg(h5io *h, const char *path, struct cg *acc, char **cause)
{
    double *buf = NULL;
    size_t n = 0;
    if (h5io_read_f64(h, path, 0, &buf, &n)) {
        *cause = xstrdup(h5io_errmsg(h));
        return -1;
    }
    int rc = cg_state_import(acc, buf, n);
    free(buf);
    if (rc) *cause = xasprintf("%s: %s", path, cg_errmsg(acc));
    return rc ? -1 : 0;
}

struct flow *checkpoint_read(const char *path, char **cause)
{
    int hrc = 0;
    h5io *h = h5io_open(path, CHECKPOINT_LAYOUT, CHECKPOINT_VERSION, &hrc, cause);
    if (!h) return NULL;
    struct flow *f = NULL;
    char *scene_name = NULL;
    struct params p;
    int64_t n = 0, nm = 0, step = 0, periodic = 0, sort_every = 0, builds = 0;
    if (h5io_get_str(h, "/", "scene", &scene_name)) goto fail_h5;
    int scene = params_scene_from_name(scene_name);
    if (scene < 0) {
        *cause = xasprintf("%s: unknown scene '%s'", path, scene_name);
        goto fail;
    }
    params_defaults(&p, scene);
    {
        struct h5io_attr *attrs = NULL;
        size_t na = 0;
        if (h5io_attrs(h, "/params", &attrs, &na)) goto fail_h5;
        for (size_t k = 0; k < na; k++) {
            char *why = NULL;
            if (strcmp(attrs[k].name, "description") == 0) continue; /* h5io's group note */
            if (attrs[k].type != H5IO_STR || params_set(&p, attrs[k].name, attrs[k].str, &why)) {
                *cause = xasprintf("%s: /params: %s", path, why ? why : attrs[k].name);
                free(why);
                h5io_attrs_free(attrs, na);
                goto fail;
            }
        }
        h5io_attrs_free(attrs, na);
    }
    if (h5io_get_i64(h, "/", "n", &n) || h5io_get_i64(h, "/", "n_mobile", &nm) ||
        h5io_get_i64(h, "/", "step", &step) || h5io_get_i64(h, "/", "periodic", &periodic) ||
        h5io_get_i64(h, "/", "sort_every", &sort_every) || h5io_get_i64(h, "/contacts", "builds", &builds))
        goto fail_h5;
    if (n < 1 || nm < 1 || nm > n || n > (1 << 27)) {
        *cause = xasprintf("%s: inconsistent grain counts n = %lld, n_mobile = %lld", path, (long long)n,
                           (long long)nm);
        goto fail;
    }
    f = xcalloc(1, sizeof *f);
    struct sim *s = f->s = sim_create(&p);
    sim_reserve(s, (int)n);
    s->n = (int)n, s->nm = (int)nm, s->step = step, s->periodic = (int)periodic, s->sort_every = (int)sort_every;
    if (h5io_get_f64(h, "/", "time", &s->time) || h5io_get_f64(h, "/", "dt", &s->dt) ||
        h5io_get_f64(h, "/", "Lx", &s->Lx) || h5io_get_f64(h, "/", "Ly", &s->Ly) ||
        h5io_get_f64(h, "/", "ke_check", &s->ke_check))
        goto fail_h5;
    size_t dn = (size_t)n;
    for (size_t k = 0; k < NGARR; k++) {
        char pth[64];
        snprintf(pth, sizeof pth, "/grains/%s", grain_arrays[k].name);
        if (h5io_read_into(h, pth, H5IO_F64, 1, &dn, *garr_ptr(s, &grain_arrays[k]))) goto fail_h5;
    }
    if (h5io_read_into(h, "/grains/id", H5IO_I64, 1, &dn, s->id)) goto fail_h5;
    {
        uint8_t *frozen = xmalloc(dn);
        int bad = h5io_read_into(h, "/grains/frozen", H5IO_U8, 1, &dn, frozen);
        int64_t wrong = -1;
        for (int64_t i = 0; !bad && i < n && wrong < 0; i++)
            if (frozen[i] != (i >= nm)) wrong = i;
        free(frozen);
        if (bad) goto fail_h5;
        if (wrong >= 0) {
            *cause = xasprintf("%s: /grains/frozen[%lld] contradicts n_mobile = %lld", path, (long long)wrong,
                               (long long)nm);
            goto fail;
        }
    }
    sim_set_theta(s, 0); /* replaced from the scene state below */
    neigh_init(&s->nb, s->nm, s->cap, p.skin);
    struct neigh *nb = &s->nb;
    {
        int64_t *e = NULL;
        size_t ne = 0, dims[2] = {0, 3}, ds = (size_t)nm + 1;
        if (h5io_read_i64(h, "/contacts/entry", 0, &e, &ne)) goto fail_h5;
        nb->nentries = (int64_t)ne;
        nb->cap = ne ? (int64_t)ne : 1;
        nb->entry = xmalloc((size_t)nb->cap * sizeof *nb->entry);
        for (size_t k = 0; k < ne; k++) nb->entry[k] = (uint32_t)e[k];
        free(e);
        nb->hist = xmalloc((size_t)nb->cap * sizeof *nb->hist);
        dims[0] = ne;
        if (h5io_read_into(h, "/contacts/start", H5IO_I64, 1, &ds, nb->start) ||
            (ne && h5io_read_into(h, "/contacts/spring", H5IO_F64, 2, dims, nb->hist)) ||
            h5io_read_into(h, "/contacts/x0", H5IO_F64, 1, &dn, nb->x0) ||
            h5io_read_into(h, "/contacts/y0", H5IO_F64, 1, &dn, nb->y0) ||
            h5io_read_into(h, "/contacts/z0", H5IO_F64, 1, &dn, nb->z0))
            goto fail_h5;
        if (nb->start[0] != 0 || nb->start[nm] != (int64_t)ne) {
            *cause = xasprintf("%s: /contacts/start is inconsistent with /contacts/entry", path);
            goto fail;
        }
        for (size_t k = 0; k < ne; k++)
            if ((nb->entry[k] & NEIGH_J_MASK) >= (uint32_t)n || (nb->entry[k] >> NEIGH_IMG_SHIFT) > 8) {
                *cause = xasprintf("%s: /contacts/entry[%zu] names no grain", path, k);
                goto fail;
            }
        nb->builds = builds;
        neigh_derive(nb);
        for (int k = 0; k < 9; k++) nb->ox[k] = (k / 3 - 1) * s->Lx, nb->oy[k] = (k % 3 - 1) * s->Ly;
    }
    {
        size_t four = 4;
        if (h5io_read_into(h, "/rng", H5IO_U64, 1, &four, s->rng.s)) goto fail_h5;
    }
    {
        struct read_ctx rc = {h, 0};
        /* the values of a settle-prepared ramp, for checkpoints written before --prepare existed */
        f->st.theta_stop = f->st.ke_flow = NAN, f->st.stop_failed = 0;
        flow_visit_scalars(f, get_scalar, &rc);
        if (rc.failed) goto fail_h5;
        sim_set_theta(s, f->st.theta_now);
        size_t dims[2] = {0, FLOW_TS_COLS};
        if (h5io_read(h, "/scene/series", H5IO_F64, 2, dims, (void **)&f->ts)) goto fail_h5;
        f->nts = f->tscap = (int64_t)dims[0];
        dims[0] = 0, dims[1] = FLOW_WIN_COLS;
        if (h5io_read(h, "/scene/windows", H5IO_F64, 2, dims, (void **)&f->win)) goto fail_h5;
        f->nwin = f->wincap = (int64_t)dims[0];
    }
    if (f->st.cg_nz > 0) {
        if (flow_cg_setup(f, cause)) goto fail;
        if (read_cg(h, "/scene/cg", f->cg, cause) || read_cg(h, "/scene/cg_last", f->cg_last, cause)) goto fail;
    }
    for (int i = 0; i < s->nm; i++)
        if (!isfinite(s->x[i] + s->y[i] + s->z[i] + s->vx[i] + s->vy[i] + s->vz[i]) || s->invm[i] <= 0) {
            *cause = xasprintf("%s: grain %d has a non-finite or invalid state", path, i);
            goto fail;
        }
    free(scene_name);
    h5io_close(h);
    return f;
fail_h5:
    *cause = xasprintf("%s", h5io_errmsg(h));
fail:
    free(scene_name);
    flow_destroy(f);
    h5io_close(h);
    return NULL;
}
