/* scene_collision.c: the binary collision (validation scene, ACCEPTANCE A5-A8).
 *
 * Two free grains, no gravity, no box. Grain 0 (d1) and grain 1 (d2) move in their centre-of-mass frame
 * along x with relative speed V = v / cos(alpha), sin(alpha) = b/(R1+R2), so the relative normal speed at
 * first touch is v. The initial gap is V dt (1 + u), u uniform in [0, 1) from --seed: the contact starts
 * at a random phase of the step grid (ACCEPTANCE asks for >= 10 phases). The run ends at separation, or
 * at t-max with the pair still in contact (stuck). */
#include <math.h>
#include <string.h>

#include "scene.h"
#include "sim.h"
#include "util.h"

struct pair_state {
    double delta, vn, vt;
};

static struct pair_state pair_state(const struct sim *s)
{
    double dx = s->x[0] - s->x[1], dy = s->y[0] - s->y[1], dz = s->z[0] - s->z[1];
    double rr = sqrt(dx * dx + dy * dy + dz * dz);
    double nx = dx / rr, ny = dy / rr, nz = dz / rr;
    double vrx = s->vx[0] - s->vx[1], vry = s->vy[0] - s->vy[1], vrz = s->vz[0] - s->vz[1];
    double vn = vrx * nx + vry * ny + vrz * nz;
    /* tangential contact-point velocity (magnitude, signed along the in-plane tangent y-ish direction) */
    double wsx = s->r[0] * s->wx[0] + s->r[1] * s->wx[1], wsy = s->r[0] * s->wy[0] + s->r[1] * s->wy[1];
    double wsz = s->r[0] * s->wz[0] + s->r[1] * s->wz[1];
    double vtx = vrx - vn * nx - (wsy * nz - wsz * ny), vty = vry - vn * ny - (wsz * nx - wsx * nz);
    (void)vtx;
    return (struct pair_state){s->r[0] + s->r[1] - rr, vn, vty};
}

int scene_collision(const struct params *p, struct collision_out *out, char **cause)
{
    memset(out, 0, sizeof *out);
    struct sim *s = sim_create(p);
    s->periodic = 0;
    double r1 = 0.5 * p->d1, r2 = 0.5 * p->d2, R = r1 + r2;
    if (p->b >= R) {
        *cause = xasprintf("--b = %g: impact parameter must be below (d1 + d2)/2 = %g", p->b, R);
        sim_destroy(s);
        return EXIT_BADINPUT;
    }
    double cosa = sqrt(1.0 - (p->b / R) * (p->b / R));
    double V = p->v / cosa;
    /* place at touching distance for now; dt is known only after sim_prepare, gap set below */
    sim_add_grain(s, 0, 0, 0, p->d1, 0);
    sim_add_grain(s, R * cosa + 1.0, p->b, 0, p->d2, 0); /* provisional: far apart, no contact */
    int rc = sim_prepare(s, cause);
    if (rc) {
        sim_destroy(s);
        return rc;
    }
    double u = rng_uniform(&s->rng);
    s->x[1] = R * cosa + V * s->dt * (1.0 + u);
    double m1 = s->m[0], m2 = s->m[1];
    s->vx[0] = V * m2 / (m1 + m2);
    s->vx[1] = -V * m1 / (m1 + m2);
    sim_rebuild(s);
    s->ke_check = s->ke_last = sim_kinetic_energy(s); /* the blow-up check compares with the real start */

    struct pair_state prev = pair_state(s), cur;
    double t_start = -1, t_end = -1, vt0 = 0;
    int64_t maxsteps = (int64_t)ceil(p->t_max / s->dt);
    for (int64_t k = 0; k < maxsteps; k++) {
        rc = sim_run(s, 1);
        if (rc) {
            *cause = xstrdup(s->error);
            sim_destroy(s);
            return rc;
        }
        cur = pair_state(s);
        if (cur.delta > out->max_overlap) out->max_overlap = cur.delta;
        if (t_start < 0 && cur.delta > 0) { /* first touch: interpolate the zero crossing of delta */
            t_start = s->time - s->dt * cur.delta / (cur.delta - prev.delta);
            vt0 = prev.vt;
        }
        if (t_start >= 0 && cur.delta <= 0) {
            t_end = s->time - s->dt * cur.delta / (cur.delta - prev.delta);
            break;
        }
        prev = cur;
    }
    out->steps = s->step;
    out->dt = s->dt;
    if (t_end < 0) {
        out->stuck = 1;
        out->restitution = 0;
        out->contact_time = t_start >= 0 ? s->time - t_start : 0;
    } else {
        /* no force acts after separation: the current velocities are the rebound velocities */
        out->restitution = cur.vn / p->v;
        out->contact_time = t_end - t_start;
        out->tangential_restitution = fabs(vt0) > 0 ? -cur.vt / vt0 : 0;
    }
    sim_destroy(s);
    return 0;
}

int scene_collision_results(const struct params *p, struct results *res, char **cause)
{
    struct collision_out o;
    int rc = scene_collision(p, &o, cause);
    if (rc) return rc;
    results_add_text(res, "scene", params_scene_name(p->scene));
    results_add_text(res, "model", params_model_name(p->model));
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
