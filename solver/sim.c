/* sim.c: the simulation context, time step choice, integrator and numerical-trouble checks; see sim.h. */
#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "force.h"
#include "util.h"

static void grow(struct sim *s, int cap)
{
    double **arrs[] = {&s->x,  &s->y,   &s->z,   &s->vx,  &s->vy,  &s->vz,  &s->wx,   &s->wy,
                       &s->wz, &s->fx,  &s->fy,  &s->fz,  &s->tx,  &s->ty,  &s->tz,   &s->ofx,
                       &s->ofy, &s->ofz, &s->otx, &s->oty, &s->otz, &s->r,   &s->m,    &s->invm, &s->invI};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
        *arrs[k] = xrealloc(*arrs[k], (size_t)cap * sizeof(double));
        memset(*arrs[k] + s->cap, 0, (size_t)(cap - s->cap) * sizeof(double));
    }
    s->id = xrealloc(s->id, (size_t)cap * sizeof *s->id);
    s->cap = cap;
}

struct sim *sim_create(const struct params *p)
{
    struct sim *s = xcalloc(1, sizeof *s);
    s->p = *p;
    contact_setup(&s->cp, p->model, p->kn, p->Nc, p->Q, p->mu);
    rng_seed(&s->rng, (uint64_t)p->seed);
    s->Lx = p->Lx;
    s->Ly = p->Ly;
    grow(s, 64);
    return s;
}

void sim_destroy(struct sim *s)
{
    if (!s) return;
    neigh_free(&s->nb);
    double *arrs[] = {s->x,   s->y,   s->z,   s->vx,  s->vy,  s->vz,  s->wx, s->wy,   s->wz,
                      s->fx,  s->fy,  s->fz,  s->tx,  s->ty,  s->tz,  s->ofx, s->ofy, s->ofz,
                      s->otx, s->oty, s->otz, s->r,   s->m,   s->invm, s->invI};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) free(arrs[k]);
    free(s->id);
    free(s->ext);
    free(s->rec_i);
    free(s->rec_j);
    free(s->rec_f);
    free(s->rec_dz);
    free(s->error);
    free(s);
}

double sim_mass_of_diameter(double d, double polydispersity)
{
    return d * d * d / (1.0 + polydispersity * polydispersity);
}

int sim_add_grain(struct sim *s, double x, double y, double z, double d, int frozen)
{
    if (s->n == s->cap) grow(s, 2 * s->cap);
    int i = s->n++;
    if (!frozen) s->nm++;
    s->x[i] = x, s->y[i] = y, s->z[i] = z;
    s->r[i] = 0.5 * d;
    s->m[i] = sim_mass_of_diameter(d, s->p.scene == SCENE_COLLISION ? 0.0 : s->p.polydispersity);
    s->invm[i] = frozen ? 0.0 : 1.0 / s->m[i];
    s->invI[i] = frozen ? 0.0 : 1.0 / (0.4 * s->m[i] * s->r[i] * s->r[i]);
    s->id[i] = i;
    return i;
}

void sim_set_theta(struct sim *s, double theta_deg)
{
    double t = theta_deg * M_PI / 180.0;
    s->g[0] = sin(t);
    s->g[1] = 0;
    s->g[2] = -cos(t);
}

double sim_tc_min(const struct sim *s)
{
    /* lightest pair: the two lightest mobile grains (m_eff = m1 m2/(m1+m2)), or a lightest grain on the
     * frozen base (m_eff = m1), whichever is lighter */
    double m1 = INFINITY, m2 = INFINITY;
    for (int i = 0; i < s->nm; i++) {
        if (s->m[i] < m1) m2 = m1, m1 = s->m[i];
        else if (s->m[i] < m2) m2 = s->m[i];
    }
    double meff = isfinite(m2) ? m1 * m2 / (m1 + m2) : m1;
    return contact_time(&s->cp, meff);
}

static double meff_min(const struct sim *s)
{
    double m1 = INFINITY, m2 = INFINITY;
    for (int i = 0; i < s->nm; i++) {
        if (s->m[i] < m1) m2 = m1, m1 = s->m[i];
        else if (s->m[i] < m2) m2 = s->m[i];
    }
    return isfinite(m2) ? m1 * m2 / (m1 + m2) : m1;
}

static void wrap_positions(struct sim *s)
{
    if (!s->periodic) return;
    for (int i = 0; i < s->nm; i++) {
        s->x[i] -= s->Lx * floor(s->x[i] / s->Lx);
        s->y[i] -= s->Ly * floor(s->y[i] / s->Ly);
        if (s->x[i] >= s->Lx) s->x[i] = 0; /* floor rounding of values just below 0 */
        if (s->y[i] >= s->Ly) s->y[i] = 0;
    }
}

static int build(struct sim *s, char **cause)
{
    wrap_positions(s);
    struct neigh_input in = {s->n, s->nm, s->x, s->y, s->z, s->r, s->periodic, s->Lx, s->Ly};
    return neigh_build(&s->nb, &in, cause);
}

void sim_rebuild(struct sim *s)
{
    char *cause = NULL;
    if (build(s, &cause)) die(EXIT_BADINPUT, "%s", cause); /* geometry was validated at sim_prepare */
}

int sim_prepare(struct sim *s, char **cause)
{
    double tc = sim_tc_min(s);
    double dmin = INFINITY;
    for (int i = 0; i < s->n; i++) dmin = fmin(dmin, 2 * s->r[i]);
    double dt_stable = contact_dt_stable(&s->cp, meff_min(s), s->p.overlap_limit * dmin);
    if (s->p.dt > 0) {
        if (s->p.dt > dt_stable) {
            *cause = xasprintf("--dt = %g is beyond the stability bound of the explicit scheme for the "
                               "stiffest pair: dt must be <= %.4g (t_c/%.3g; t_c = %.4g)",
                               s->p.dt, dt_stable, tc / dt_stable, tc);
            return EXIT_BADINPUT;
        }
        s->dt = s->p.dt;
    } else {
        s->dt = tc / s->p.dt_factor;
        if (s->dt > dt_stable) { /* cannot happen for dt-factor >= 10, kept as a guard */
            *cause = xasprintf("--dt-factor = %g gives dt = %g beyond the stability bound %.4g",
                               s->p.dt_factor, s->dt, dt_stable);
            return EXIT_BADINPUT;
        }
    }
    neigh_init(&s->nb, s->nm, s->cap, s->p.skin);
    if (build(s, cause)) return EXIT_BADINPUT;
    force_compute(s);
    if (s->max_overlap > s->p.overlap_limit) {
        s->error = xasprintf("numerical trouble at step %lld (t = %g): initial overlap %.3g of a grain "
                             "diameter exceeds --overlap-limit = %g",
                             (long long)s->step, s->time, s->max_overlap, s->p.overlap_limit);
        *cause = xstrdup(s->error);
        return EXIT_UNSTABLE;
    }
    s->ke_last = s->ke_check = sim_kinetic_energy(s);
    return 0;
}

double sim_kinetic_energy(const struct sim *s)
{
    double ke = 0;
    for (int i = 0; i < s->nm; i++) {
        double v2 = s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i];
        double w2 = s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i];
        ke += 0.5 * s->m[i] * v2 + 0.5 * w2 / s->invI[i];
    }
    return ke;
}

double sim_contact_energy(const struct sim *s)
{
    double u = 0;
    for (int i = 0; i < s->nm; i++)
        for (int64_t k = s->nb.start[i]; k < s->nb.start[i + 1]; k++) {
            uint32_t e = s->nb.entry[k];
            int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
            double dx = s->x[i] - s->x[j] - s->nb.ox[img], dy = s->y[i] - s->y[j] - s->nb.oy[img];
            double dz = s->z[i] - s->z[j];
            double delta = s->r[i] + s->r[j] - sqrt(dx * dx + dy * dy + dz * dz);
            u += contact_energy(&s->cp, delta);
        }
    return u;
}

void sim_record_pairs(struct sim *s, int on) { s->record = on; }

static int trouble(struct sim *s, const char *what, double value)
{
    free(s->error);
    s->error = xasprintf("numerical trouble at step %lld (t = %.6g): %s (%.4g); try a smaller --dt-factor "
                         "step or check the parameters",
                         (long long)s->step, s->time, what, value);
    return EXIT_UNSTABLE;
}

/* Swap the force buffers: this step's forces become "old". */
static void swap_forces(struct sim *s)
{
    double *t;
#define SWAP(a, b) (t = (a), (a) = (b), (b) = t)
    SWAP(s->fx, s->ofx), SWAP(s->fy, s->ofy), SWAP(s->fz, s->ofz);
    SWAP(s->tx, s->otx), SWAP(s->ty, s->oty), SWAP(s->tz, s->otz);
#undef SWAP
}

int sim_run(struct sim *s, int64_t nsteps)
{
    const double dt = s->dt, hdt2 = 0.5 * dt * dt, hdt = 0.5 * dt;
    const double gx = s->g[0], gy = s->g[1], gz = s->g[2];
    const double half_skin2 = 0.25 * s->nb.skin * s->nb.skin;
    for (int64_t st = 0; st < nsteps; st++) {
        swap_forces(s); /* o* = forces of the previous step */
        const int nm = s->nm;
        const double *ext = s->ext;
        double maxd2 = 0;
        /* drift with the old acceleration; predicted full-step velocity for the force evaluation */
        for (int i = 0; i < nm; i++) {
            const double im = s->invm[i], iI = s->invI[i];
            double ax = s->ofx[i] * im + gx, ay = s->ofy[i] * im + gy, az = s->ofz[i] * im + gz;
            if (ext) ax += ext[3 * i] * im, ay += ext[3 * i + 1] * im, az += ext[3 * i + 2] * im;
            s->x[i] += dt * s->vx[i] + hdt2 * ax;
            s->y[i] += dt * s->vy[i] + hdt2 * ay;
            s->z[i] += dt * s->vz[i] + hdt2 * az;
            s->vx[i] += dt * ax, s->vy[i] += dt * ay, s->vz[i] += dt * az;
            s->wx[i] += dt * s->otx[i] * iI, s->wy[i] += dt * s->oty[i] * iI, s->wz[i] += dt * s->otz[i] * iI;
            double ddx = s->x[i] - s->nb.x0[i], ddy = s->y[i] - s->nb.y0[i], ddz = s->z[i] - s->nb.z0[i];
            double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
            maxd2 = d2 > maxd2 ? d2 : maxd2;
        }
        if (!(maxd2 <= half_skin2)) { /* also catches NaN positions */
            if (!isfinite(maxd2)) {
                s->step++;
                return trouble(s, "a grain position is not finite (NaN or inf)", maxd2);
            }
            sim_rebuild(s);
        }
        s->time += dt;
        s->step++;
        force_compute(s);
        /* correct the velocity: v = v_pred + dt/2 (a_new - a_old) (gravity and ext cancel) */
        for (int i = 0; i < nm; i++) {
            const double im = s->invm[i] * hdt, iI = s->invI[i] * hdt;
            s->vx[i] += (s->fx[i] - s->ofx[i]) * im;
            s->vy[i] += (s->fy[i] - s->ofy[i]) * im;
            s->vz[i] += (s->fz[i] - s->ofz[i]) * im;
            s->wx[i] += (s->tx[i] - s->otx[i]) * iI;
            s->wy[i] += (s->ty[i] - s->oty[i]) * iI;
            s->wz[i] += (s->tz[i] - s->otz[i]) * iI;
        }
        if (s->max_overlap > s->p.overlap_limit)
            return trouble(s, "overlap beyond --overlap-limit (fraction of a diameter)", s->max_overlap);
        if ((s->step & 127) == 0) {
            double ke = sim_kinetic_energy(s);
            if (!isfinite(ke)) return trouble(s, "kinetic energy is not finite", ke);
            /* energy blow-up: a tenfold jump within 128 steps from a state that already moves (KE per
             * grain above 1 m g d) is not physics at these time steps */
            if (ke > 10.0 * s->ke_check && ke > 1.0 * nm)
                return trouble(s, "energy blow-up: kinetic energy jumped more than tenfold in 128 steps", ke);
            s->ke_check = ke;
        }
    }
    s->ke_last = sim_kinetic_energy(s);
    return 0;
}
