/* scene_flow.c: the incline, ramp and pile scenes; protocol and state in scene_flow.h. */
#include "scene_flow.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cg.h"
#include "flow.h"
#include "measure.h"
#include "scene.h"
#include "sim.h"
#include "util.h"
#include "xdmf.h"

#define WIN_STEADY 3           /* windows compared by the steady test */
#define KE_ARREST 1e-3         /* arrest: window KE per grain (m g d) below this ... */
#define U_ARREST 1e-3          /* ... and mass-averaged downslope velocity ((g d)^1/2) below this */
#define RAMP_REST_FRAC 1e-3    /* ramp: at rest below this fraction of ke-threshold */
#define REST_SAMPLES 4
#define RAMP_MAX_EXT 10
#define CHUNK_STEPS 2000       /* steps between checks of stop requests and checkpoint times */

static int64_t samples_of(const struct flow *f, double t)
{
    double ts = f->st.n_sample * f->s->dt;
    int64_t k = (int64_t)llround(t / ts);
    return k < 1 ? 1 : k;
}

double flow_nc_eff(const struct params *p)
{
    if (p->Nc <= 0) return 0;
    if (p->model == MODEL_HERTZ_DMT) return p->Nc * cbrt(p->Nc / p->kn) / pow(p->Q, 0.75);
    return p->Nc * sqrt(p->Nc / p->kn) / pow(p->Q, 0.25); /* Hookean-JKR (paper Eq. 2); hyst likewise */
}

static void set_theta(struct flow *f, double theta)
{
    f->st.theta_now = theta;
    sim_set_theta(f->s, theta);
}

int flow_cg_setup(struct flow *f, char **cause)
{
    struct cg_config cfg;
    cg_config_default(&cfg);
    cfg.z0 = f->st.cg_z0;
    cfg.dz = f->st.cg_dz;
    cfg.nz = (int)f->st.cg_nz;
    cfg.width = f->s->p.cg_width;
    cfg.area = f->s->Lx * f->s->Ly;
    double pd = f->s->p.polydispersity;
    cfg.rho_p = 6.0 / (M_PI * (1.0 + pd * pd)); /* mass d^3/(1+p^2) in volume pi d^3/6 */
    cg_destroy(f->cg);
    cg_destroy(f->cg_last);
    f->cg = cg_create(&cfg, cause);
    f->cg_last = f->cg ? cg_create(&cfg, cause) : NULL;
    return f->cg && f->cg_last ? 0 : EXIT_BADINPUT;
}

/* Fix the CG grid from the present heights: from below the base to 4 kernel supports above the highest
 * grain (the pile only settles from here on). */
static int cg_grid_now(struct flow *f, char **cause)
{
    double zmax = -INFINITY, zmin = INFINITY;
    for (int i = 0; i < f->s->nm; i++) zmax = fmax(zmax, f->s->z[i]), zmin = fmin(zmin, f->s->z[i]);
    const double c = f->s->p.cg_width;
    f->st.cg_dz = fmin(0.1, 0.25 * c);
    /* from below the floor by one kernel support: grains never go below z = 0 (the base rests on it), so no
     * mass is ever lost at the bottom, whatever the kernel width (ACCEPTANCE C1) */
    (void)zmin;
    f->st.cg_z0 = -3.0 * c - 2.0 * f->st.cg_dz;
    f->st.cg_nz = (int64_t)ceil((zmax + 2.0 + 12.0 * c - f->st.cg_z0) / f->st.cg_dz) + 1;
    return flow_cg_setup(f, cause);
}

struct flow *flow_create(const struct params *p, int *rc, char **cause)
{
    struct flow *f = xcalloc(1, sizeof *f);
    f->s = sim_create(p);
    flow_build(f->s);
    f->s->sort_every = 20;
    const int flow_prep = p->scene == SCENE_RAMP && p->prepare == PREPARE_FLOW;
    double theta0 = p->scene == SCENE_INCLINE ? (p->t_collapse > 0 ? p->theta0 : p->theta)
                    : p->scene == SCENE_RAMP   ? (flow_prep ? p->theta_flow : p->theta)
                                               : 0.0;
    set_theta(f, theta0);
    *rc = sim_prepare(f->s, cause);
    if (*rc) {
        flow_destroy(f);
        return NULL;
    }
    f->st.n_sample = (int64_t)fmax(1, llround(p->sample_every / f->s->dt));
    for (int i = 0; i < f->s->nm; i++) f->st.mass += f->s->m[i];
    f->st.base_top = flow_base_top(f->s);
    f->st.theta_start = NAN;
    f->st.base_sigma_meas = f->st.base_tau_meas = NAN;
    f->st.theta_stop = f->st.ke_flow = NAN;
    if (p->scene == SCENE_INCLINE) f->st.stage = p->t_collapse > 0 ? ST_COLLAPSE : ST_SEEK;
    else f->st.stage = flow_prep ? ST_FLOW : ST_SETTLE;
    if (p->scene == SCENE_INCLINE && f->st.stage == ST_SEEK && (*rc = cg_grid_now(f, cause))) {
        flow_destroy(f);
        return NULL;
    }
    return f;
}

void flow_destroy(struct flow *f)
{
    if (!f) return;
    sim_destroy(f->s);
    free(f->win);
    free(f->ts);
    cg_destroy(f->cg);
    cg_destroy(f->cg_last);
    xdmf_destroy(f->xdmf);
    free(f);
}

static int64_t snapshot_steps(const struct flow *f)
{
    double se = f->s->p.snapshot_every;
    return se > 0 ? (int64_t)fmax(1, llround(se / f->s->dt)) : 0;
}

int flow_snapshots_open(struct flow *f, const char *dir, char **cause)
{
    if (snapshot_steps(f) == 0) return 0;
    char *snapdir = xasprintf("%s/snap", dir), *index = xasprintf("%s/snapshots.xmf", dir);
    mkdir(snapdir, 0777);
    free(snapdir);
    f->xdmf = xdmf_create(index);
    free(index);
    for (int64_t k = 0; k < f->st.snapshots; k++) {
        char name[64];
        snprintf(name, sizeof name, "snap/%06lld.h5", (long long)k);
        if (xdmf_add_existing(f->xdmf, name, cause)) return -1;
    }
    return 0;
}

/* One ParaView snapshot of every grain (base included, flagged frozen). */
static int write_snapshot(struct flow *f, char **cause)
{
    struct sim *s = f->s;
    uint8_t *frozen = xmalloc((size_t)s->n);
    for (int i = 0; i < s->n; i++) frozen[i] = i >= s->nm;
    struct xdmf_frame fr = {s->time, s->step, (size_t)s->n, s->x, s->y, s->z, s->vx, s->vy, s->vz, s->r, s->id, frozen};
    char name[64];
    snprintf(name, sizeof name, "snap/%06lld.h5", (long long)f->st.snapshots);
    int rc = xdmf_snapshot(f->xdmf, name, &fr, cause);
    free(frozen);
    if (!rc) f->st.snapshots++;
    return rc;
}

/* One coarse-graining snapshot of the present state into acc: flowing grains (mass, volume, velocity) and
 * the net contact force of every grain, base included (cg_add_net_forces: exact method-of-planes stress). */
static int cg_snapshot(struct flow *f, struct cg *acc)
{
    struct sim *s = f->s;
    const int n = s->n, nm = s->nm;
    const double pd = s->p.polydispersity, vfac = M_PI / 6.0 * (1.0 + pd * pd);
    double *vol = xmalloc((size_t)nm * sizeof *vol), *F = xmalloc((size_t)n * 3 * sizeof *F);
    for (int i = 0; i < nm; i++) vol[i] = s->m[i] * vfac; /* pi d^3/6 = m (1+p^2) pi/6 */
    for (int i = 0; i < n; i++) F[3 * i] = s->fx[i], F[3 * i + 1] = s->fy[i], F[3 * i + 2] = s->fz[i];
    int rc = cg_add_grains(acc, (size_t)nm, s->z, s->m, vol, s->vx, s->vy, s->vz, 0);
    if (!rc) rc = cg_add_net_forces(acc, (size_t)n, s->z, F);
    cg_end_snapshot(acc);
    free(vol);
    free(F);
    return rc;
}

static void push_window(struct flow *f, double ke, double bx, double bz, double u)
{
    if (f->nwin == f->wincap) {
        f->wincap = f->wincap ? 2 * f->wincap : 64;
        f->win = xrealloc(f->win, (size_t)f->wincap * FLOW_WIN_COLS * sizeof *f->win);
    }
    double *w = f->win + FLOW_WIN_COLS * f->nwin++;
    w[0] = ke, w[1] = bx, w[2] = bz, w[3] = u;
}

static void push_series(struct flow *f, double ke, double bx, double bz, double u)
{
    if (f->nts == f->tscap) {
        f->tscap = f->tscap ? 2 * f->tscap : 1024;
        f->ts = xrealloc(f->ts, (size_t)f->tscap * FLOW_TS_COLS * sizeof *f->ts);
    }
    double *t = f->ts + FLOW_TS_COLS * f->nts++;
    t[0] = f->s->time, t[1] = f->st.theta_now, t[2] = ke, t[3] = bx, t[4] = bz, t[5] = u;
}

/* Mass-averaged downslope velocity of the mobile grains. */
static double mean_vx(const struct flow *f)
{
    const struct sim *s = f->s;
    double p = 0;
    for (int i = 0; i < s->nm; i++) p += s->m[i] * s->vx[i];
    return p / f->st.mass;
}

/* Base traction, the force of the flow on the base, in units of the pile weight components:
 * bx = F_x/(M g sin theta) and bz = -F_z/(M g cos theta), both 1 in steady uniform flow (ACCEPTANCE C5).
 * At theta = 0, bx = F_x/(M g). */
static void base_traction(const struct flow *f, double *bx, double *bz)
{
    const struct sim *s = f->s;
    double Fx = 0, Fz = 0;
    for (int i = s->nm; i < s->n; i++) Fx += s->fx[i], Fz += s->fz[i];
    double t = f->st.theta_now * M_PI / 180.0, sn = sin(t), cs = cos(t);
    *bx = Fx / (f->st.mass * (sn > 1e-12 ? sn : 1.0));
    *bz = -Fz / (f->st.mass * cs);
}

static int steady_now(struct flow *f)
{
    if (f->nwin < WIN_STEADY) return 0;
    double ke[WIN_STEADY];
    for (int k = 0; k < WIN_STEADY; k++) ke[k] = f->win[FLOW_WIN_COLS * (f->nwin - WIN_STEADY + k)];
    double tol = f->s->p.steady_tol;
    const double *last = f->win + FLOW_WIN_COLS * (f->nwin - 1);
    return measure_steady(WIN_STEADY, ke, WIN_STEADY, tol, NULL) == 1 && fabs(last[1] - 1) < tol &&
           fabs(last[2] - 1) < tol;
}

static void next_stage(struct flow *f, int stage)
{
    f->st.stage = stage;
    f->st.stage_samples = 0;
    f->st.win_samples = 0;
    f->st.win_ke = f->st.win_bx = f->st.win_bz = f->st.win_u = 0;
}

static int sample_incline(struct flow *f, double ke, double bx, double bz, double u, char **cause)
{
    const struct params *p = &f->s->p;
    struct flow_scalars *st = &f->st;
    if (st->stage == ST_COLLAPSE) {
        if (st->stage_samples >= samples_of(f, p->t_collapse)) {
            set_theta(f, p->theta);
            next_stage(f, ST_SEEK);
            return cg_grid_now(f, cause);
        }
        return 0;
    }
    if (st->stage == ST_SEEK) {
        st->win_ke += ke, st->win_bx += bx, st->win_bz += bz, st->win_u += u, st->win_samples++;
        int rc = cg_snapshot(f, f->cg);
        if (rc) return rc;
        if (st->win_samples < samples_of(f, p->window)) return 0;
        double w = (double)st->win_samples;
        push_window(f, st->win_ke / w, st->win_bx / w, st->win_bz / w, st->win_u / w);
        struct cg *t = f->cg_last; /* the window just completed becomes "last" */
        f->cg_last = f->cg, f->cg = t;
        cg_reset(f->cg);
        st->win_samples = 0;
        st->win_ke = st->win_bx = st->win_bz = st->win_u = 0;
        const double *lw = f->win + FLOW_WIN_COLS * (f->nwin - 1);
        if (lw[0] < KE_ARREST && fabs(lw[3]) < U_ARREST) st->arrested = 1, st->steady = 1;
        else if (steady_now(f)) st->steady = 1;
        if (st->steady) {
            cg_reset(f->cg);
            next_stage(f, ST_AVERAGE);
        }
        return 0;
    }
    if (st->stage == ST_AVERAGE) {
        int rc = cg_snapshot(f, f->cg);
        if (rc) return rc;
        st->hold_bx += bx, st->hold_bz += bz, st->hold_n++;
        if (st->stage_samples >= samples_of(f, p->t_avg)) next_stage(f, ST_DONE), st->done = 1;
    }
    return 0;
}

/* The pile held at theta_now without flowing: keep its measured base stresses, go up one step. */
static void ramp_step_up(struct flow *f)
{
    struct flow_scalars *st = &f->st;
    double w = st->hold_n > 0 ? (double)st->hold_n : 1.0;
    double A = f->s->Lx * f->s->Ly, t = st->theta_now * M_PI / 180.0;
    st->base_sigma_meas = st->hold_bz / w * st->mass * cos(t) / A;
    st->base_tau_meas = st->hold_bx / w * st->mass * sin(t) / A;
    st->hold_bx = st->hold_bz = 0, st->hold_n = 0;
    st->extensions = 0;
    set_theta(f, st->theta_now + f->s->p.dtheta);
    next_stage(f, ST_HOLD);
}

/* --prepare flow: the lowered flow is at rest at theta_now; the upward ramp starts from here. */
static void ramp_stopped(struct flow *f)
{
    f->st.theta_stop = f->st.theta_now;
    f->st.settled = 1;
    ramp_step_up(f);
}

/* --prepare flow: lower theta by dtheta-down and hold it (ST_LOWER) for t-step. When that would take theta
 * below 0 the run ends unsettled with stop_failed = 1 (theta is clamped to 0 against rounding: a step that
 * lands within 1e-9 deg below 0 goes to 0). */
static void ramp_lower(struct flow *f)
{
    struct flow_scalars *st = &f->st;
    double next = st->theta_now - f->s->p.dtheta_down;
    if (next < -1e-9) {
        st->stop_failed = 1;
        next_stage(f, ST_DONE);
        st->done = 1;
        return;
    }
    set_theta(f, fmax(next, 0.0));
    next_stage(f, ST_LOWER);
}

static int sample_ramp(struct flow *f, double ke, double bx, double bz)
{
    const struct params *p = &f->s->p;
    struct flow_scalars *st = &f->st;
    const double rest = RAMP_REST_FRAC * p->ke_threshold;
    st->rest_run = ke < rest ? st->rest_run + 1 : 0;
    if (st->stage == ST_SETTLE) {
        if (st->rest_run >= REST_SAMPLES) {
            st->settled = 1;
            ramp_step_up(f);
        }
        return 0;
    }
    if (st->stage == ST_FLOW) { /* the preparatory flow at theta-flow; KE averaged over its second half */
        const int64_t n = samples_of(f, p->t_flow);
        if (st->stage_samples > n / 2) st->win_ke += ke, st->win_samples++;
        if (st->stage_samples < n) return 0;
        st->ke_flow = st->win_ke / (double)st->win_samples;
        if (st->rest_run >= REST_SAMPLES) ramp_stopped(f); /* it did not flow, or stopped at theta-flow */
        else ramp_lower(f);
        return 0;
    }
    if (st->stage == ST_LOWER) { /* at rest at any sample: stopped here; else lower after t-step */
        if (st->rest_run >= REST_SAMPLES) ramp_stopped(f);
        else if (st->stage_samples >= samples_of(f, p->t_step)) ramp_lower(f);
        return 0;
    }
    /* ST_HOLD */
    if (ke > p->ke_threshold) {
        st->flow_started = 1;
        st->theta_start = st->theta_now;
        next_stage(f, ST_DONE);
        st->done = 1;
        return 0;
    }
    st->hold_bx += bx, st->hold_bz += bz, st->hold_n++;
    const int fast = st->theta_now < p->theta_fast; /* the quick climb: short holds, never extended */
    if (st->stage_samples < samples_of(f, fast ? 0.1 * p->t_step : p->t_step)) return 0;
    if (fast || st->rest_run > 0 || st->extensions >= RAMP_MAX_EXT) {
        if (st->theta_now + p->dtheta >= 90) {
            next_stage(f, ST_DONE);
            st->done = 1;
            return 0;
        }
        ramp_step_up(f);
    } else { /* still creeping: hold longer */
        st->extensions++;
        st->stage_samples = 0;
    }
    return 0;
}

static int sample_pile(struct flow *f, double ke, char **cause)
{
    struct flow_scalars *st = &f->st;
    if (st->stage == ST_SETTLE) {
        st->rest_run = ke < f->s->p.ke_rest ? st->rest_run + 1 : 0; /* --ke-rest, 1e-8 (C3) by default */
        if (st->rest_run >= REST_SAMPLES) {
            st->settled = 1;
            next_stage(f, ST_AVERAGE);
            return cg_grid_now(f, cause);
        }
        return 0;
    }
    int rc = cg_snapshot(f, f->cg);
    if (rc) return rc;
    if (st->stage_samples >= samples_of(f, f->s->p.t_avg)) next_stage(f, ST_DONE), st->done = 1;
    return 0;
}

static int take_sample(struct flow *f, char **cause)
{
    double ke = sim_kinetic_energy(f->s) / f->s->nm, bx, bz, u = mean_vx(f);
    base_traction(f, &bx, &bz);
    push_series(f, ke, bx, bz, u);
    f->st.stage_samples++;
    switch (f->s->p.scene) {
    case SCENE_INCLINE: return sample_incline(f, ke, bx, bz, u, cause);
    case SCENE_RAMP: return sample_ramp(f, ke, bx, bz);
    default: return sample_pile(f, ke, cause);
    }
}

int flow_advance(struct flow *f, double checkpoint_due_time, double wall_deadline)
{
    struct sim *s = f->s;
    const int64_t max_steps = (int64_t)ceil(s->p.t_max / s->dt - 1e-9);
    while (!f->st.done) {
        if (s->step >= max_steps) {
            f->st.timed_out = 1;
            return 0;
        }
        f->st.timed_out = 0;
        int64_t to_sample = f->st.n_sample - s->step % f->st.n_sample;
        int64_t chunk = to_sample < CHUNK_STEPS ? to_sample : CHUNK_STEPS;
        const int64_t nsnap = f->xdmf ? snapshot_steps(f) : 0;
        if (nsnap && nsnap - s->step % nsnap < chunk) chunk = nsnap - s->step % nsnap;
        if (chunk > max_steps - s->step) chunk = max_steps - s->step;
        int rc = sim_run(s, chunk);
        if (rc) return rc;
        if (s->step % f->st.n_sample == 0) {
            char *cause = NULL;
            if ((rc = take_sample(f, &cause))) {
                free(s->error);
                s->error = cause ? cause : xstrdup("coarse-graining failed");
                return EXIT_UNSTABLE;
            }
        }
        if (nsnap && s->step % nsnap == 0) {
            char *cause = NULL;
            if (write_snapshot(f, &cause)) { /* a snapshot is optional output: report, do not stop */
                fprintf(stderr, "dem: snapshot: %s\n", cause);
                free(cause);
            }
        }
        if (f->stop && *f->stop) return EXIT_STOPPED;
        if (s->time >= checkpoint_due_time || wall_seconds() >= wall_deadline) return 1;
    }
    return 0;
}

void flow_visit_scalars(struct flow *f, flow_scalar_fn fn, void *ctx)
{
    struct flow_scalars *st = &f->st;
#define I64(x) fn(ctx, #x, &st->x, 0, 0)
#define F64(x) fn(ctx, #x, &st->x, 1, 0)
#define I64_OPT(x) fn(ctx, #x, &st->x, 0, 1)
#define F64_OPT(x) fn(ctx, #x, &st->x, 1, 1)
    I64(stage), I64(stage_samples), I64(n_sample), I64(win_samples), F64(win_ke), F64(win_bx), F64(win_bz), F64(win_u);
    F64(theta_now), I64(steady), I64(arrested), I64(settled), I64(flow_started), I64(rest_run);
    I64(extensions), F64(theta_start), F64(base_sigma_meas), F64(base_tau_meas), F64(hold_bx), F64(hold_bz);
    I64(hold_n), F64(mass), F64(base_top), F64(cg_z0), F64(cg_dz), I64(cg_nz), I64(timed_out), I64(done);
    F64(wall_s), I64(snapshots);
    F64_OPT(theta_stop), F64_OPT(ke_flow), I64_OPT(stop_failed);
#undef I64
#undef F64
#undef I64_OPT
#undef F64_OPT
}

static void add_common(struct flow *f, struct results *res)
{
    struct sim *s = f->s;
    results_add(res, "n_grains", s->nm);
    results_add(res, "n_base", s->n - s->nm);
    results_add(res, "steps", (double)s->step);
    results_add(res, "sim_time", s->time);
    results_add(res, "dt", s->dt);
    results_add(res, "Nc_eff", flow_nc_eff(&s->p));
    results_add(res, "base_top", f->st.base_top);
    results_add(res, "base_peak", flow_base_peak(s));
    results_add(res, "timed_out", (double)f->st.timed_out);
}

int flow_results(struct flow *f, struct results *res, struct cg_profile **profile, char **cause)
{
    struct sim *s = f->s;
    const struct params *p = &s->p;
    add_common(f, res);
    *profile = NULL;
    if (p->scene == SCENE_RAMP) {
        /* a flow that started during the quick climb (below theta-fast) is not a yield point: its holds
         * were too short to tell creep from flow, so theta_start and the stresses are NaN */
        const int fast = f->st.flow_started && f->st.theta_start < p->theta_fast;
        const double ts = fast ? NAN : f->st.theta_start;
        double A = s->Lx * s->Ly, t = ts * M_PI / 180.0;
        results_add(res, "theta_start", ts);
        results_add(res, "flow_started_fast", (double)fast);
        results_add(res, "theta_end", f->st.theta_now); /* the last angle held: a lower bound when no flow */
        results_add(res, "base_sigma", f->st.mass * cos(t) / A);
        results_add(res, "base_tau", f->st.mass * sin(t) / A);
        results_add(res, "base_sigma_measured", fast ? NAN : f->st.base_sigma_meas);
        results_add(res, "base_tau_measured", fast ? NAN : f->st.base_tau_meas);
        results_add(res, "flow_started", (double)f->st.flow_started);
        results_add(res, "settled", (double)f->st.settled);
        results_add_text(res, "prepare", params_prepare_name(p->prepare));
        results_add(res, "theta_stop", f->st.theta_stop);
        results_add(res, "ke_flow", f->st.ke_flow);
        results_add(res, "stop_failed", (double)f->st.stop_failed);
        const double pd = p->polydispersity; /* grain volume = mass pi (1 + p^2)/6 */
        results_add(res, "H_pile", f->st.mass * M_PI * (1.0 + pd * pd) / 6.0 / (FLOW_PHI0 * A));
        return 0;
    }
    /* profile: the averaging accumulator when the run got there, else the last complete window */
    struct cg *acc = (f->st.stage == ST_DONE || f->st.stage == ST_AVERAGE) && cg_snapshots(f->cg) > 0 ? f->cg
                                                                                                    : f->cg_last;
    int have = acc && cg_snapshots(acc) > 0;
    struct measure_all m;
    memset(&m, 0, sizeof m);
    int mrc = -1;
    if (have) {
        *profile = cg_profile_create((size_t)f->st.cg_nz);
        if (cg_get_profile(acc, flow_nc_eff(p), *profile)) {
            *cause = xasprintf("profile: %s", cg_errmsg(acc));
            return EXIT_UNSTABLE;
        }
        struct measure_opts o;
        measure_opts_flow(&o, f->st.base_top, p->H); /* thin layers: margins of at most H/5 */
        mrc = measure_profile(*profile, &o, &m, NULL);
    }
    int surf_ok = have && (mrc == 0 || m.surf.n_bulk > 0);
    results_add(res, "phi_bulk", surf_ok ? m.surf.phi_bulk : NAN);
    results_add(res, "z_surface", surf_ok ? m.surf.z_s : NAN);
    if (p->scene == SCENE_PILE) {
        results_add(res, "settled", (double)f->st.settled);
        return 0;
    }
    int arrested = (int)f->st.arrested;
    double thick = surf_ok ? m.surf.z_s - f->st.base_top : NAN;
    results_add(res, "v_s", surf_ok ? (arrested ? 0.0 : m.surf.v_s) : NAN);
    if (arrested) { /* the whole layer is a plug; no yield point inside it */
        results_add(res, "h_c", thick);
        results_add(res, "yield_z", NAN);
        results_add(res, "yield_tau", NAN);
        results_add(res, "yield_sigma", NAN);
    } else {
        int plug_ok = surf_ok && mrc == 0;
        results_add(res, "h_c", plug_ok ? m.plug.h_c : NAN);
        results_add(res, "yield_z", plug_ok && m.plug.has_plug ? m.plug.z_y : NAN);
        results_add(res, "yield_tau", plug_ok && m.plug.has_plug ? m.plug.tau_y : NAN);
        results_add(res, "yield_sigma", plug_ok && m.plug.has_plug ? m.plug.sigma_y : NAN);
    }
    results_add(res, "has_plug", arrested ? 1.0 : (mrc == 0 ? m.plug.has_plug : 0));
    results_add(res, "steady", (double)f->st.steady);
    results_add(res, "arrested", (double)arrested);
    results_add(res, "bagnold_A", have && m.bagnold_status == 0 ? m.bag.A : NAN);
    results_add(res, "bagnold_H", have && m.bagnold_status == 0 ? m.bag.H : NAN);
    results_add(res, "bagnold_r2", have && m.bagnold_status == 0 ? m.bag.r2 : NAN);
    double w = f->st.hold_n > 0 ? (double)f->st.hold_n : NAN;
    results_add(res, "base_balance_x", f->st.hold_bx / w);
    results_add(res, "base_balance_z", f->st.hold_bz / w);
    results_add(res, "windows", (double)f->nwin);
    return 0;
}
