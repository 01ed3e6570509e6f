/* test_contact.c: acceptance checks of the contact law and the integrator on one or a few pairs
 * (/work/shared/physics/ACCEPTANCE.md section A): A1 and A12 (static force law), A1' (the force loop of
 * force.c against the same law, with dashpot and frozen partner), A2 (equilibrium overlap), A3 (pull-off),
 * A4 (small oscillation: period and logarithmic decrement), A7(b) (energy of a bound pair at Q = inf),
 * A10 (tangential spring period, Coulomb bound, cohesive sliding at 2 N_c), A11 (momentum, periodic
 * faces, history across image wrap), the initial-force history rule, and the layout of the per-grain arrays.
 *
 * Set-ups are built directly on struct sim: params_defaults(SCENE_COLLISION) (mass = d^3, no
 * polydispersity), sim_create, grains with their initial positions and velocities, then sim_prepare (which
 * evaluates the first forces from that state), then sim_run. External forces go through sim->ext (3 per
 * grain, owned by the sim once set). Every reference value is computed here from the closed forms of
 * REFERENCE.md (2.1, 2.2, 3.1), never taken from a run. Units: d, (d/g)^1/2, m g; m = 1 for d = 1. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "force.h"
#include "harness.h"
#include "params.h"
#include "sim.h"
#include "util.h"

/* ---- helpers ------------------------------------------------------------------------------------- */

static struct params pair_params(double kn, double Nc, double Q, double mu)
{
    struct params p;
    params_defaults(&p, SCENE_COLLISION);
    p.kn = kn, p.Nc = Nc, p.Q = Q, p.mu = mu;
    return p;
}

/* Prepare s or end the test binary (a set-up failure is not a measurement). */
static void prepare_or_die(struct sim *s)
{
    char *cause = NULL;
    int rc = sim_prepare(s, &cause);
    if (rc) {
        printf("FAIL sim_prepare returned %d: %s\n", rc, cause ? cause : "?");
        printf("%d passed, %d failed\n", harness_passed, harness_failed + 1);
        exit(1);
    }
}

/* Two unit grains on the x axis: grain 0 at the origin, grain 1 at x = 1 - delta (n, from 1 to 0, is -x).
 * Velocities along x; frozen1 makes grain 1 a frozen base grain. Not yet prepared. */
static struct sim *pair_new(const struct params *p, double delta, double v0, double v1, int frozen1)
{
    struct sim *s = sim_create(p);
    s->periodic = 0;
    sim_add_grain(s, 0, 0, 0, 1, 0);
    sim_add_grain(s, 1 - delta, 0, 0, 1, frozen1);
    s->vx[0] = v0;
    if (!frozen1) s->vx[1] = v1;
    return s;
}

static double overlap(const struct sim *s, int i, int j)
{
    double dx = s->x[i] - s->x[j], dy = s->y[i] - s->y[j], dz = s->z[i] - s->z[j];
    return s->r[i] + s->r[j] - sqrt(dx * dx + dy * dy + dz * dz);
}

/* Unit normal from j to i. */
static void normal(const struct sim *s, int i, int j, double n[3])
{
    double d[3] = {s->x[i] - s->x[j], s->y[i] - s->y[j], s->z[i] - s->z[j]};
    double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++) n[k] = d[k] / r;
}

static void step_or_fail(struct sim *s, int64_t n, int *failed)
{
    if (*failed) return;
    int rc = sim_run(s, n);
    if (rc) {
        printf("FAIL sim_run returned %d: %s\n", rc, s->error ? s->error : "?");
        *failed = 1;
    }
}

/* Up-crossing tracker of a sampled signal: linear interpolation of the crossing times of zero. */
struct crossings {
    double prev_t, prev_v, first, last;
    int n, have_prev;
};
static void crossings_add(struct crossings *c, double t, double v)
{
    if (c->have_prev && c->prev_v < 0 && v >= 0) {
        double tc = c->prev_t + (t - c->prev_t) * (-c->prev_v) / (v - c->prev_v);
        if (c->n == 0) c->first = tc;
        c->last = tc;
        c->n++;
    }
    c->prev_t = t, c->prev_v = v, c->have_prev = 1;
}
static double crossings_period(const struct crossings *c)
{
    return c->n >= 2 ? (c->last - c->first) / (c->n - 1) : NAN;
}

/* ---- A1, A12: the static normal law --------------------------------------------------------------- */

/* A1: F(delta) = k_n delta - 2 sqrt(k_n N_c delta) on a 1e5-point grid of (0, 2 delta_eq]: minimum -N_c
 * (1e-6 relative) at N_c/k_n (within the grid spacing), F(4 N_c/k_n) = 0 (1e-9 of N_c), slope k_n/2 there
 * (central difference, 1e-6), F = 0 for delta <= 0; and the whole grid against the closed form (1e-12 N_c). */
static void test_a1(void)
{
    const double set[3][2] = {{2e5, 100}, {2e6, 200}, {2e7, 10}};
    for (int c = 0; c < 3; c++) {
        const double kn = set[c][0], Nc = set[c][1], deq = 4 * Nc / kn, h = 2 * deq / 1e5;
        struct contact_params cp;
        contact_setup(&cp, MODEL_HOOKE_JKR, kn, Nc, 8.70, 0.5);
        double fmin = INFINITY, dmin = 0, dev = 0;
        for (int k = 1; k <= 100000; k++) {
            double d = k * h, F = contact_normal_static(&cp, d);
            if (F < fmin) fmin = F, dmin = d;
            dev = fmax(dev, fabs(F - (kn * d - 2 * sqrt(kn * Nc * d))) / Nc);
        }
        char what[160];
        snprintf(what, sizeof what, "A1 (kn=%g, Nc=%g) minimum of F on the grid", kn, Nc);
        CHECK_REL(fmin, -Nc, 1e-6, what);
        CHECK(fabs(dmin - Nc / kn) <= h, "A1 (kn=%g, Nc=%g): minimum at %.9g, want %.9g +- %.3g", kn, Nc, dmin,
              Nc / kn, h);
        printf("%s A1 (kn=%g, Nc=%g) location of the minimum: %.9g want %.9g (|diff| %.2e <= h %.2e)\n",
               fabs(dmin - Nc / kn) <= h ? "ok  " : "FAIL", kn, Nc, dmin, Nc / kn, fabs(dmin - Nc / kn), h);
        double F0 = contact_normal_static(&cp, deq);
        CHECK(fabs(F0) <= 1e-9 * Nc, "A1 (kn=%g, Nc=%g): F(delta_eq) = %.3e", kn, Nc, F0);
        printf("%s A1 (kn=%g, Nc=%g) F(4Nc/kn) = %.3e (|F|/Nc <= 1e-9)\n", fabs(F0) <= 1e-9 * Nc ? "ok  " : "FAIL", kn,
               Nc, F0);
        double hh = 1e-5 * deq;
        double slope = (contact_normal_static(&cp, deq + hh) - contact_normal_static(&cp, deq - hh)) / (2 * hh);
        snprintf(what, sizeof what, "A1 (kn=%g, Nc=%g) slope dF/ddelta at delta_eq vs k_n/2", kn, Nc);
        CHECK_REL(slope, kn / 2, 1e-6, what);
        CHECK(contact_normal_static(&cp, 0) == 0 && contact_normal_static(&cp, -1e-12) == 0 &&
                  contact_normal_static(&cp, -deq) == 0 && contact_normal_static(&cp, -0.5) == 0,
              "A1 (kn=%g, Nc=%g): F != 0 for delta <= 0", kn, Nc);
        CHECK(dev <= 1e-12, "A1 (kn=%g, Nc=%g): grid deviates from k delta - 2 sqrt(k Nc delta) by %.3e Nc", kn, Nc,
              dev);
        snprintf(what, sizeof what, "A1 (kn=%g, Nc=%g) contact_delta_eq", kn, Nc);
        CHECK_REL(contact_delta_eq(&cp), deq, 1e-15, what);
    }
}

/* A12: hertz_dmt, F = k_n delta^3/2 - N_c: minimum -N_c at delta -> 0+, zero at (N_c/k_n)^2/3, both 1e-9;
 * increasing on the grid; zero for delta <= 0. */
static void test_a12(void)
{
    const double set[3][2] = {{2e5, 100}, {2e6, 200}, {2e7, 10}};
    for (int c = 0; c < 3; c++) {
        const double kn = set[c][0], Nc = set[c][1], deq = pow(Nc / kn, 2.0 / 3.0), h = 2 * deq / 1e5;
        struct contact_params cp;
        contact_setup(&cp, MODEL_HERTZ_DMT, kn, Nc, 8.70, 0.5);
        double prev = -INFINITY;
        int monotone = 1;
        for (int k = 1; k <= 100000; k++) {
            double F = contact_normal_static(&cp, k * h);
            if (!(F > prev)) monotone = 0;
            prev = F;
        }
        char what[160];
        snprintf(what, sizeof what, "A12 hertz_dmt (kn=%g, Nc=%g) F(delta -> 0+)", kn, Nc);
        CHECK_REL(contact_normal_static(&cp, 1e-12 * deq), -Nc, 1e-9, what);
        double F0 = contact_normal_static(&cp, deq);
        CHECK(fabs(F0) <= 1e-9 * Nc, "A12 (kn=%g, Nc=%g): F(delta_eq) = %.3e", kn, Nc, F0);
        printf("%s A12 hertz_dmt (kn=%g, Nc=%g) F((Nc/kn)^2/3) = %.3e (|F|/Nc <= 1e-9)\n",
               fabs(F0) <= 1e-9 * Nc ? "ok  " : "FAIL", kn, Nc, F0);
        CHECK(monotone, "A12 (kn=%g, Nc=%g): F not increasing on (0, 2 delta_eq] (minimum not at 0+)", kn, Nc);
        CHECK(contact_normal_static(&cp, 0) == 0 && contact_normal_static(&cp, -deq) == 0,
              "A12 (kn=%g, Nc=%g): F != 0 for delta <= 0", kn, Nc);
        snprintf(what, sizeof what, "A12 hertz_dmt (kn=%g, Nc=%g) contact_delta_eq", kn, Nc);
        CHECK_REL(contact_delta_eq(&cp), deq, 1e-12, what);
    }
}

/* A1': the pair loop of force.c applies the same law: N = F(delta) - gamma_n m_eff v_n along n, with
 * gamma_n = sqrt(k_n/m)/Q (m = 1) and m_eff = 1/2 for two unit grains, m_eff = 1 against a frozen grain.
 * Checked on the first force evaluation (sim_prepare) to 1e-9 of the force scale. */
static void test_force_loop(void)
{
    const double kn = 2e5, Nc = 100, Q = 2.5, deq = 4 * Nc / kn;
    const double deltas[] = {0.1 * deq, 0.25 * deq, deq, 3 * deq, 0.02};
    const double vrel[] = {0, -0.7, 0.4}; /* v_n = (v_0 - v_1).n with n = -x: approaching < 0 */
    struct params p = pair_params(kn, Nc, Q, 0.5);
    struct contact_params cp;
    contact_setup(&cp, MODEL_HOOKE_JKR, kn, Nc, Q, 0.5);
    double worst = 0;
    for (int frozen = 0; frozen <= 1; frozen++)
        for (size_t a = 0; a < sizeof deltas / sizeof deltas[0]; a++)
            for (size_t b = 0; b < 3; b++) {
                /* v_n = -(v0 - v1): give grain 0 the velocity -vrel (grain 1 at rest) */
                struct sim *s = pair_new(&p, deltas[a], -vrel[b], 0, frozen);
                prepare_or_die(s);
                double d = overlap(s, 0, 1), meff = frozen ? 1.0 : 0.5;
                double N = contact_normal_static(&cp, d) - (sqrt(kn) / Q) * meff * vrel[b];
                double want = -N; /* force on grain 0 along x = N n_x, n_x = -1 */
                double err = fabs(s->fx[0] - want) / fmax(Nc, fabs(want));
                worst = fmax(worst, err);
                CHECK(err <= 1e-9 && s->fy[0] == 0 && s->fz[0] == 0 && (frozen || s->fx[1] == -s->fx[0]),
                      "A1' force loop: delta=%g v_n=%g frozen=%d: fx0=%.12g want %.12g, fx1=%.12g", d, vrel[b], frozen,
                      s->fx[0], want, s->fx[1]);
                sim_destroy(s);
            }
    printf("     A1' force loop vs law (with dashpot, m_eff 1/2 and frozen 1): worst rel err %.2e\n", worst);
}

/* ---- A2, A3, A4, A7(b): dynamics of one pair --------------------------------------------------------- */

/* A2: from rest at delta_eq/2, Q = 0.94 and 8.70, N_c = 100, k_n = 2e5, 300 t_c: |delta/delta_eq - 1| < 1e-6. */
static void test_a2(void)
{
    const double kn = 2e5, Nc = 100, deq = 4 * Nc / kn, Qs[] = {0.94, 8.70};
    for (int q = 0; q < 2; q++) {
        struct params p = pair_params(kn, Nc, Qs[q], 0.5);
        struct sim *s = pair_new(&p, 0.5 * deq, 0, 0, 0);
        prepare_or_die(s);
        double tc = contact_time(&s->cp, 0.5);
        int failed = 0;
        step_or_fail(s, (int64_t)ceil(300 * tc / s->dt), &failed);
        char what[128];
        snprintf(what, sizeof what, "A2 delta/delta_eq after 300 t_c, Q=%g (%lld steps)", Qs[q], (long long)s->step);
        CHECK_REL(overlap(s, 0, 1) / deq, 1.0, 1e-6, what);
        CHECK(!failed, "A2 run failed");
        sim_destroy(s);
    }
}

/* A3: resting pair at delta_eq, Q = 0.94; equal and opposite external forces F(t) = r t along the line of
 * centres; the pair must separate at |F| = N_c (1%). Ramp r = 2.5e-4 N_c per t_c (ACCEPTANCE: r <= 1e-3):
 * the overshoot is the delay of a slow passage through the saddle-node at delta = N_c/k_n, which near the
 * fold is overdamped (stiffness -> 0): m_eff gamma_n y' = -(r t - N_c) - (k_n^2/4N_c) y^2 gives a delay
 * 2.338 (c^2/(a r))^1/3, c = m_eff gamma_n, a = k_n^2/(4 N_c), i.e. an overshoot of 1.36% of N_c at
 * r = 1e-3 N_c/t_c (measured 1.34%) and 0.54% at 2.5e-4 (scales as r^2/3). */
static void test_a3(void)
{
    const double kn = 2e5, Nc = 100, deq = 4 * Nc / kn;
    struct params p = pair_params(kn, Nc, 0.94, 0.5);
    struct sim *s = pair_new(&p, deq, 0, 0, 0);
    prepare_or_die(s);
    s->ext = xcalloc(6, sizeof(double));
    const double tc = contact_time(&s->cp, 0.5), rate = 2.5e-4 * Nc / tc;
    double Fsep = NAN;
    int failed = 0;
    int64_t maxsteps = (int64_t)(1.5 * Nc / rate / s->dt);
    for (int64_t k = 0; k < maxsteps && !failed; k++) {
        double F = rate * s->time;
        s->ext[0] = -F; /* grain 0 pulled toward -x, away from grain 1 */
        s->ext[3] = +F;
        step_or_fail(s, 1, &failed);
        if (overlap(s, 0, 1) <= 0) {
            Fsep = F;
            break;
        }
    }
    CHECK(!failed, "A3 run failed");
    CHECK_REL(Fsep, Nc, 0.01, "A3 pull-off: external force at separation vs N_c (ramp 2.5e-4 N_c per t_c)");
    sim_destroy(s);
}

/* A4: small oscillation about delta_eq (start at rest at 1.01 delta_eq). (i) Q = inf: period 2 pi sqrt(m/k_n)
 * (0.1%). (ii) Q = 8.70 and 2.5: the logarithmic decrement of successive maxima returns
 * Q = sqrt(k_n/m)/gamma_n (1%); damped period 2 pi / sqrt(k_n/m - gamma_n^2/4) reported (0.1%). */
static void test_a4(void)
{
    const double kn = 2e5, Nc = 100, deq = 4 * Nc / kn;
    const double Qs[] = {INFINITY, 8.70, 2.5};
    const int periods[] = {50, 15, 6};
    for (int q = 0; q < 3; q++) {
        const double Q = Qs[q];
        struct params p = pair_params(kn, Nc, Q, 0.5);
        struct sim *s = pair_new(&p, 1.01 * deq, 0, 0, 0);
        prepare_or_die(s);
        const double gam = isinf(Q) ? 0 : sqrt(kn) / Q, Td = 2 * M_PI / sqrt(kn - 0.25 * gam * gam);
        struct crossings cr = {0};
        /* maxima of x = delta - delta_eq by a parabola through three samples */
        double x0 = NAN, x1 = NAN, t1 = 0, pk_first = NAN, pk_last = NAN, tk_first = 0, tk_last = 0;
        int npk = 0, failed = 0;
        int64_t nsteps = (int64_t)ceil(periods[q] * Td / s->dt);
        for (int64_t k = 0; k < nsteps && !failed; k++) {
            step_or_fail(s, 1, &failed);
            double x2 = overlap(s, 0, 1) - deq, t2 = s->time;
            crossings_add(&cr, t2, x2);
            if (x1 > x0 && x1 >= x2 && x1 > 0) {
                double den = x0 - 2 * x1 + x2, off = den != 0 ? 0.5 * (x0 - x2) / den : 0;
                double pk = x1 - 0.25 * (x0 - x2) * off, tk = t1 + off * s->dt;
                if (npk == 0) pk_first = pk, tk_first = tk;
                pk_last = pk, tk_last = tk;
                npk++;
            }
            x0 = x1, x1 = x2, t1 = t2;
        }
        CHECK(!failed, "A4 run failed");
        char what[160];
        double T = crossings_period(&cr);
        if (isinf(Q)) {
            snprintf(what, sizeof what, "A4 period about delta_eq at gamma_n = 0 (%d crossings) vs 2 pi sqrt(m/k_n)",
                     cr.n);
            CHECK_REL(T, 2 * M_PI / sqrt(kn), 1e-3, what);
        } else {
            snprintf(what, sizeof what, "A4 damped period, Q=%g, vs 2 pi/sqrt(k_n/m - gamma_n^2/4)", Q);
            CHECK_REL(T, Td, 1e-3, what);
            double lambda = log(pk_first / pk_last) / (npk - 1), Tpk = (tk_last - tk_first) / (npk - 1);
            double gam_meas = 2 * lambda / Tpk, Q_meas = sqrt(kn) / gam_meas;
            snprintf(what, sizeof what, "A4 log decrement over %d maxima returns Q=%g", npk, Q);
            CHECK_REL(Q_meas, Q, 0.01, what);
        }
        sim_destroy(s);
    }
}

/* A7(b): bound JKR pair, gamma_n = 0, from rest at 1.5 delta_eq, 1000 periods at t_c/50:
 * max |E - E0|/|E0| < 1e-3 with E = KE + U, U = k delta^2/2 - (4/3) sqrt(k N_c) delta^3/2. */
static void test_a7b(void)
{
    const double kn = 2e5, Nc = 100, deq = 4 * Nc / kn;
    struct params p = pair_params(kn, Nc, INFINITY, 0.5);
    struct sim *s = pair_new(&p, 1.5 * deq, 0, 0, 0);
    prepare_or_die(s);
    const double d0 = overlap(s, 0, 1);
    const double E0 = sim_kinetic_energy(s) + sim_contact_energy(s);
    const double U0 = 0.5 * kn * d0 * d0 - (4.0 / 3.0) * sqrt(kn * Nc) * d0 * sqrt(d0);
    CHECK_REL(E0, U0, 1e-12, "A7b initial energy: sim_contact_energy vs U(delta) of REFERENCE 2.1");
    struct crossings cr = {0};
    double maxdev = 0;
    int failed = 0, open = 0;
    while (cr.n < 1001 && !failed && s->step < 10000000) {
        step_or_fail(s, 1, &failed);
        double d = overlap(s, 0, 1);
        if (d <= 0) open = 1;
        crossings_add(&cr, s->time, d - deq);
        maxdev = fmax(maxdev, fabs(sim_kinetic_energy(s) + sim_contact_energy(s) - E0));
    }
    CHECK(!failed && !open && cr.n >= 1001, "A7b: run failed (%d), contact opened (%d) or too few periods (%d)", failed,
          open, cr.n - 1);
    double rel = maxdev / fabs(E0);
    CHECK(rel < 1e-3, "A7b: max |dE|/|E| = %.3e over %d periods", rel, cr.n - 1);
    printf("%s A7b bound pair at Q=inf: max |dE|/|E| = %.3e over %d periods (%lld steps) (< 1e-3)\n",
           rel < 1e-3 ? "ok  " : "FAIL", rel, cr.n - 1, (long long)s->step);
    sim_destroy(s);
}

/* ---- A10: tangential spring and Coulomb bound -------------------------------------------------------- */

/* Tangential part of the contact force on grain 0 from grain 1 (two-grain systems): F - (F.n) n, with F
 * the force array of the step less the external force (force.c adds sim->ext into the force arrays). */
static void tangential_force(const struct sim *s, double ft[3], double *fn)
{
    double n[3], f[3] = {s->fx[0], s->fy[0], s->fz[0]};
    if (s->ext)
        for (int k = 0; k < 3; k++) f[k] -= s->ext[k];
    normal(s, 0, 1, n);
    double d = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    for (int k = 0; k < 3; k++) ft[k] = f[k] - d * n[k];
    if (fn) *fn = d;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* A10(a): cohesionless pair held by a constant load F0 = 10 (ext), mu_p = 10 (no sliding), rotations on,
 * kicked with a tangential relative velocity 1e-3: the tangential force oscillates with the normal period
 * T = 2 pi sqrt(m_eff/k_n) (1%), because k_t = 2/7 k_n and the contact-point mass is 2/7 m_eff. The normal
 * period is also measured (same pair, normal displacement instead of the kick). */
static void test_a10a(void)
{
    const double kn = 2e5, F0 = 10, d0 = F0 / kn, u = 1e-3, Tref = 2 * M_PI * sqrt(0.5 / kn);
    double Tt = NAN, Tn = NAN;
    for (int mode = 0; mode < 2; mode++) {
        struct params p = pair_params(kn, 0, INFINITY, 10);
        struct sim *s = pair_new(&p, mode == 0 ? d0 : 1.05 * d0, 0, 0, 0);
        if (mode == 0) s->vy[0] = 0.5 * u, s->vy[1] = -0.5 * u;
        s->ext = xcalloc(6, sizeof(double));
        s->ext[0] = +F0, s->ext[3] = -F0; /* push the grains together */
        prepare_or_die(s);
        struct crossings cr = {0};
        int failed = 0, slid = 0;
        int64_t nsteps = (int64_t)ceil(30 * Tref / s->dt);
        for (int64_t k = 0; k < nsteps && !failed; k++) {
            step_or_fail(s, 1, &failed);
            double ft[3], fn, n[3];
            tangential_force(s, ft, &fn);
            normal(s, 0, 1, n);
            if (norm3(ft) >= 10 * fabs(fn) * (1 - 1e-9)) slid = 1;
            if (mode == 0) crossings_add(&cr, s->time, ft[0] * -n[1] + ft[1] * n[0]); /* along z x n */
            else crossings_add(&cr, s->time, overlap(s, 0, 1) - d0);
        }
        CHECK(!failed && !slid, "A10a mode %d: run failed (%d) or slid (%d)", mode, failed, slid);
        if (mode == 0) Tt = crossings_period(&cr);
        else Tn = crossings_period(&cr);
        sim_destroy(s);
    }
    CHECK_REL(Tt, Tref, 0.01, "A10a tangential oscillation period vs 2 pi sqrt(m_eff/k_n)");
    CHECK_REL(Tn, Tref, 0.01, "A10a normal oscillation period (cohesionless, loaded) vs 2 pi sqrt(m_eff/k_n)");
    CHECK_REL(Tt, Tn, 0.01, "A10a tangential period vs measured normal period");
}

/* A10(b) instrumented: the Coulomb bound of one force evaluation, mu_p |N_el + N_vis| with the adhesion
 * excluded and the magnitude taken (contact.h), checked to 1e-9 by calling force_compute on a set state
 * with an over-stretched spring. Cases: cohesionless loading, cohesive loading, cohesive pair separating
 * fast (N_el + N_vis < 0), and an under-stretched spring (F_t = -k_t s exactly, below the bound). */
static void test_a10b_instrumented(void)
{
    const double kn = 2e5, Q = 2.5, mu = 0.5, gam = sqrt(kn) / Q, kt = 2.0 / 7.0 * kn;
    const struct {
        double Nc, delta, vn, spring;
    } cases[] = {
        {0, 2e-3, -0.3, 1.0},   /* loading, over-stretched */
        {100, 3e-3, -0.3, 1.0}, /* cohesive: the bound must not include the adhesion */
        {100, 1e-3, 5.0, 1.0},  /* separating fast: N_el + N_vis < 0, the magnitude is used */
        {0, 2e-3, 0.1, 1e-7},   /* under the bound: plain spring */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        struct params p = pair_params(kn, cases[c].Nc, Q, mu);
        struct sim *s = sim_create(&p);
        s->periodic = 0;
        /* oblique line of centres; n from 1 to 0 */
        const double n[3] = {0.48, 0.6, 0.64}, R = 1 - cases[c].delta; /* |n| = 1 */
        sim_add_grain(s, 0.3 + R * n[0], 0.2 + R * n[1], 0.1 + R * n[2], 1, 0);
        sim_add_grain(s, 0.3, 0.2, 0.1, 1, 0);
        prepare_or_die(s);
        /* state: relative normal velocity vn along n, no spin, tangential velocity zero */
        s->vx[0] = cases[c].vn * n[0], s->vy[0] = cases[c].vn * n[1], s->vz[0] = cases[c].vn * n[2];
        s->vx[1] = s->vy[1] = s->vz[1] = 0;
        /* spring along t = (0.6, -0.48, 0) (orthogonal to n) */
        s->nb.hist[0] = (struct contact_hist){0.6 * cases[c].spring, -0.48 * cases[c].spring, 0};
        force_compute(s);
        double d = overlap(s, 0, 1), nn[3], ft[3], fn;
        normal(s, 0, 1, nn);
        double vn = (s->vx[0] - s->vx[1]) * nn[0] + (s->vy[0] - s->vy[1]) * nn[1] + (s->vz[0] - s->vz[1]) * nn[2];
        double Nel = kn * d, Nvis = -gam * 0.5 * vn, Nad = 2 * sqrt(kn * cases[c].Nc * d);
        double bound = mu * fabs(Nel + Nvis), ks = kt * norm3((double[3]){0.6 * cases[c].spring, -0.48 * cases[c].spring, 0});
        tangential_force(s, ft, &fn);
        char what[160];
        snprintf(what, sizeof what, "A10b force_compute normal force, Nc=%g delta=%g v_n=%g", cases[c].Nc, d, vn);
        CHECK_REL(fn, Nel + Nvis - Nad, 1e-9, what);
        if (ks > bound) {
            snprintf(what, sizeof what, "A10b |F_t| = mu |N_el + N_vis| (adhesion excluded), Nc=%g v_n=%g", cases[c].Nc, vn);
            CHECK_REL(norm3(ft), bound, 1e-9, what);
        } else {
            snprintf(what, sizeof what, "A10b under the bound: |F_t| = k_t |s|, Nc=%g", cases[c].Nc);
            CHECK_REL(norm3(ft), ks, 1e-9, what);
        }
        /* the stored spring is consistent with the force: F_t = -k_t s */
        const struct contact_hist *h = &s->nb.hist[0];
        double res[3] = {ft[0] + kt * h->sx, ft[1] + kt * h->sy, ft[2] + kt * h->sz};
        CHECK(norm3(res) <= 1e-9 * norm3(ft), "A10b stored spring inconsistent with F_t: |F_t + k_t s| = %.3e", norm3(res));
        /* direction: opposite to the spring */
        CHECK(ft[0] * 0.6 - ft[1] * 0.48 < 0, "A10b F_t not opposite to the spring");
        sim_destroy(s);
    }
}

/* One slow tangential drive on a mobile grain 0 resting on a frozen grain 1 (n along +z), spin disabled
 * (invI = 1e-200: the grain cannot roll, so the spring takes the whole drive). The drive T(t) = rate t is applied
 * along the current tangent (x-z plane, perpendicular to n). Returns the drive and the tangential contact
 * force at the first step where |F_t| reaches mu |N_el + N_vis| (reconstructed from the state: N_vis uses
 * the predicted velocity v - dt/2 (f - f_old)/m the force loop saw), and the worst relative deviation
 * from the bound over the steps with T > 1.02 x bound (sliding must pin |F_t| to the bound). */
struct slide_out {
    double T_onset, Ft_onset, bound_onset, pinned_dev, max_below;
    int onset, failed;
};
static struct slide_out slide_drive(double Nc, double load, double Q, double target)
{
    const double kn = 2e5, mu = 0.5;
    struct params p = pair_params(kn, Nc, Q, mu);
    struct contact_params cp;
    contact_setup(&cp, MODEL_HOOKE_JKR, kn, Nc, Q, mu);
    double d0 = Nc > 0 ? 4 * Nc / kn : load / kn; /* rest overlap under the load */
    struct sim *s = sim_create(&p);
    s->periodic = 0;
    sim_add_grain(s, 0, 0, 1 - d0, 1, 0);
    sim_add_grain(s, 0, 0, 0, 1, 1);
    s->invI[0] = 1e-200; /* held against rolling (not 0: sim_kinetic_energy divides by invI) */
    s->ext = xcalloc(6, sizeof(double));
    prepare_or_die(s);
    struct slide_out o = {0};
    const double Tt = 2 * M_PI * sqrt(1.0 / (2.0 / 7.0 * kn)); /* tangential period, m = 1, no spin */
    const double rate = target / (20 * Tt);                    /* reach the bound in ~20 periods */
    const double gam = cp.gamma_n;
    o.pinned_dev = 0, o.max_below = 0;
    int64_t maxsteps = (int64_t)(1.1 * target / rate / s->dt);
    for (int64_t k = 0; k < maxsteps; k++) {
        double n[3], T = rate * s->time;
        normal(s, 0, 1, n);
        double t[3] = {n[2], 0, -n[0]}; /* tangent in the x-z plane */
        for (int c = 0; c < 3; c++) s->ext[c] = T * t[c];
        s->ext[2] -= load;
        if (sim_run(s, 1)) {
            printf("FAIL slide drive: %s\n", s->error);
            o.failed = 1;
            break;
        }
        normal(s, 0, 1, n);
        double vp[3] = {s->vx[0] - 0.5 * s->dt * (s->fx[0] - s->ofx[0]) * s->invm[0],
                        s->vy[0] - 0.5 * s->dt * (s->fy[0] - s->ofy[0]) * s->invm[0],
                        s->vz[0] - 0.5 * s->dt * (s->fz[0] - s->ofz[0]) * s->invm[0]};
        double vn = vp[0] * n[0] + vp[1] * n[1] + vp[2] * n[2];
        double d = overlap(s, 0, 1), bound = mu * fabs(kn * d - gam * 1.0 * vn); /* m_eff = m_0 = 1 (frozen 1) */
        double ft[3];
        tangential_force(s, ft, NULL);
        double f = norm3(ft);
        if (!o.onset && f >= bound * (1 - 1e-9)) {
            o.onset = 1, o.T_onset = T, o.Ft_onset = f, o.bound_onset = bound;
        }
        if (!o.onset) o.max_below = fmax(o.max_below, f / bound);
        if (T > 1.02 * target) o.pinned_dev = fmax(o.pinned_dev, fabs(f / bound - 1));
    }
    sim_destroy(s);
    return o;
}

/* A10(b) dynamic: cohesionless, load F0 = 10, Q = 2.5, mu_p = 0.5, slowly growing drive: sliding starts at
 * |T| = mu_p |N_el + N_vis| (the pinned force equals the bound to 1e-9 while sliding; the drive at onset is
 * mu F0 within 1%). A10(c): cohesive pair at delta_eq, no load: sliding at mu_p k_n delta_eq = 2 N_c (1%). */
static void test_a10bc(void)
{
    struct slide_out b = slide_drive(0, 10, 2.5, 0.5 * 10);
    CHECK(!b.failed && b.onset, "A10b: no sliding onset");
    CHECK(b.pinned_dev <= 1e-9, "A10b: sliding |F_t| deviates from mu |N_el + N_vis| by %.3e (rel)", b.pinned_dev);
    printf("%s A10b sliding: |F_t| pinned at mu |N_el + N_vis| within %.2e (<= 1e-9); before onset max "
           "|F_t|/bound = %.6f\n",
           b.pinned_dev <= 1e-9 ? "ok  " : "FAIL", b.pinned_dev, b.max_below);
    CHECK_REL(b.T_onset, 0.5 * 10, 0.01, "A10b drive at sliding onset vs mu_p F0");
    struct slide_out c = slide_drive(100, 0, 8.70, 200);
    CHECK(!c.failed && c.onset, "A10c: no sliding onset");
    CHECK_REL(c.Ft_onset, 2 * 100, 0.01, "A10c cohesive pair at delta_eq: |F_t| at sliding onset vs 2 N_c");
    CHECK_REL(c.T_onset, 2 * 100, 0.01, "A10c cohesive pair at delta_eq: drive at sliding onset vs 2 N_c");
    CHECK(c.pinned_dev <= 1e-9, "A10c: sliding |F_t| deviates from the bound by %.3e", c.pinned_dev);
}

/* The first force evaluation (sim_prepare) must not advance the tangential history: at t = 0 a contact
 * whose spring is zero carries no tangential force, whatever its tangential velocity. (Otherwise every
 * contact present at the start carries an extra v_t dt of spring, and a restart through sim_prepare
 * would not be bit-identical to the uninterrupted run; DESIGN: "restart is exact".) */
static void test_prepare_history(void)
{
    struct params p = pair_params(2e5, 0, 8.70, 0.5);
    struct sim *s = pair_new(&p, 1e-3, 0, 0, 0);
    s->vy[0] = 0.5; /* tangential relative velocity 0.5 */
    prepare_or_die(s);
    const struct contact_hist *h = &s->nb.hist[0];
    double sp = sqrt(h->sx * h->sx + h->sy * h->sy + h->sz * h->sz);
    CHECK(sp == 0 && s->fy[0] == 0,
          "initial force evaluation advanced the tangential spring: |s| = %.3e (= v_t dt = %.3e), F_t = %.3e", sp,
          0.5 * s->dt, s->fy[0]);
    if (sp == 0 && s->fy[0] == 0) printf("ok   sim_prepare leaves the tangential history untouched\n");
    sim_destroy(s);
}

/* ---- A11: momentum, periodic faces, history across image wrap ------------------------------------------ */

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double urand(void) /* xorshift64, uniform in [0, 1) */
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* A11(a): isolated cluster of 64 grains (diameters 0.9..1.1), friction and cohesion (mu 0.5, N_c = 100),
 * Q = 8.7, no gravity, random velocities and spins: total linear momentum conserved to 1e-12 (relative
 * to sum m |v|) per step, over 3000 steps with many contacts. */
static void test_a11_momentum(void)
{
    struct params p = pair_params(2e5, 100, 8.70, 0.5);
    struct sim *s = sim_create(&p);
    s->periodic = 0;
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            for (int c = 0; c < 4; c++) {
                int i = sim_add_grain(s, 1.12 * a + 0.01 * urand(), 1.12 * b + 0.01 * urand(), 1.12 * c + 0.01 * urand(),
                                      0.9 + 0.2 * urand(), 0);
                s->vx[i] = urand() - 0.5, s->vy[i] = urand() - 0.5, s->vz[i] = urand() - 0.5;
                s->wx[i] = 4 * (urand() - 0.5), s->wy[i] = 4 * (urand() - 0.5), s->wz[i] = 4 * (urand() - 0.5);
            }
    /* converge the cluster: velocities toward the centre */
    for (int i = 0; i < s->n; i++) s->vx[i] += 1.68 - s->x[i], s->vy[i] += 1.68 - s->y[i], s->vz[i] += 1.68 - s->z[i];
    prepare_or_die(s);
    double worst = 0;
    int64_t contacts = 0;
    int failed = 0;
    for (int k = 0; k < 3000 && !failed; k++) {
        double P0[3] = {0, 0, 0}, P1[3] = {0, 0, 0}, scale = 0;
        for (int i = 0; i < s->n; i++) P0[0] += s->m[i] * s->vx[i], P0[1] += s->m[i] * s->vy[i], P0[2] += s->m[i] * s->vz[i];
        step_or_fail(s, 1, &failed);
        for (int i = 0; i < s->n; i++) {
            P1[0] += s->m[i] * s->vx[i], P1[1] += s->m[i] * s->vy[i], P1[2] += s->m[i] * s->vz[i];
            scale += s->m[i] * sqrt(s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
        }
        double dP[3] = {P1[0] - P0[0], P1[1] - P0[1], P1[2] - P0[2]};
        worst = fmax(worst, norm3(dP) / scale);
        contacts += s->ncontacts;
    }
    CHECK(!failed && contacts > 3000 * 20, "A11 momentum run: failed %d or too few contacts (%lld contact-steps)", failed,
          (long long)contacts);
    CHECK(worst <= 1e-12, "A11 momentum: max |dP| per step / sum m|v| = %.3e", worst);
    printf("%s A11 momentum of a 64-grain cohesive frictional cluster: max |dP|/sum m|v| per step = %.2e (<= 1e-12), "
           "%.1f contacts per step\n",
           worst <= 1e-12 ? "ok  " : "FAIL", worst, contacts / 3000.0);
    sim_destroy(s);
}

/* A pair (A, B = A - dr) with dyadic coordinates, velocities and spins, in a periodic 8 x 8 box, so that
 * the branch vector is computed exactly wherever the pair sits: forces must then be bit-identical. With
 * steps = 0 the forces are re-evaluated with a given spring (so that the tangential force and the torques
 * are part of the comparison); otherwise the pair is run for that many steps from sim_prepare. */
static struct sim *periodic_pair(double ax, double ay, int b_first, int steps)
{
    static const double dr[3] = {0.75, 0.5, 0.421875}; /* |dr| = 0.99523..: overlap 4.8e-3 */
    static const double va[3] = {0.5, -0.25, 0.125}, vb[3] = {-0.375, 0.625, 0.25};
    static const double wa[3] = {1.5, -2, 0.75}, wb[3] = {-0.5, 1.25, 2.5};
    struct params p = pair_params(2e5, 100, 8.70, 0.5);
    struct sim *s = sim_create(&p);
    s->periodic = 1, s->Lx = 8, s->Ly = 8;
    double A[3] = {ax, ay, 3}, B[3] = {ax - dr[0], ay - dr[1], 3 - dr[2]};
    int ia = b_first ? 1 : 0, ib = 1 - ia;
    for (int k = 0; k < 2; k++) {
        const double *P = k == ia ? A : B;
        sim_add_grain(s, P[0], P[1], P[2], 1, 0);
    }
    s->vx[ia] = va[0], s->vy[ia] = va[1], s->vz[ia] = va[2], s->wx[ia] = wa[0], s->wy[ia] = wa[1], s->wz[ia] = wa[2];
    s->vx[ib] = vb[0], s->vy[ib] = vb[1], s->vz[ib] = vb[2], s->wx[ib] = wb[0], s->wy[ib] = wb[1], s->wz[ib] = wb[2];
    prepare_or_die(s);
    if (steps == 0) {
        /* a stretched spring (force_compute projects it onto the tangent plane); the spring of the pair
         * (B, A) is minus that of (A, B) */
        const double sp[3] = {1e-3, -2e-3, 5e-4}, sg = b_first ? -1 : 1;
        s->nb.hist[0] = (struct contact_hist){sg * sp[0], sg * sp[1], sg * sp[2]};
        force_compute(s);
    }
    int failed = 0;
    step_or_fail(s, steps, &failed);
    return s;
}

/* Force and torque on grain A (index 0 unless b_first) as 6 numbers. */
static void ft_of_a(const struct sim *s, int b_first, double out[6])
{
    int i = b_first ? 1 : 0;
    double v[6] = {s->fx[i], s->fy[i], s->fz[i], s->tx[i], s->ty[i], s->tz[i]};
    memcpy(out, v, sizeof v);
}

/* A11(b): the same pair straddling the x face (both index orders), the y face, the corner, and given
 * unwrapped (B outside the box, wrapped at the build), against the interior pair: forces and torques of
 * the first evaluation bit-identical; after 40 steps of motion equal to 1e-9 (positions near 0 and near
 * L round differently once they are no longer dyadic). */
static void test_a11_periodic(void)
{
    const struct {
        double ax, ay;
        int b_first;
        const char *name;
    } cases[] = {
        {0.25, 4.25, 0, "x face (i below 0)"}, {0.25, 4.25, 1, "x face (i near L)"},
        {4.5, 0.125, 0, "y face"},             {0.25, 0.125, 0, "corner"},
        {0.25, 0.125, 1, "corner, swapped"},
    };
    double ref0[6], ref40[6];
    struct sim *r0 = periodic_pair(4.5, 4.25, 0, 0), *r40 = periodic_pair(4.5, 4.25, 0, 40);
    ft_of_a(r0, 0, ref0);
    ft_of_a(r40, 0, ref40);
    CHECK(norm3(ref0) > 100 && norm3(ref0 + 3) > 0, "A11 interior pair has no force or no torque (bad set-up)");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        struct sim *a0 = periodic_pair(cases[c].ax, cases[c].ay, cases[c].b_first, 0);
        struct sim *a40 = periodic_pair(cases[c].ax, cases[c].ay, cases[c].b_first, 40);
        double f0[6], f40[6], dev = 0;
        ft_of_a(a0, cases[c].b_first, f0);
        ft_of_a(a40, cases[c].b_first, f40);
        int same = memcmp(f0, ref0, sizeof f0) == 0;
        for (int k = 0; k < 6; k++) dev = fmax(dev, fabs(f40[k] - ref40[k]) / fmax(norm3(ref40), 1e-300));
        CHECK(same, "A11 %s: first forces differ from the interior pair (fx %.17g vs %.17g)", cases[c].name, f0[0],
              ref0[0]);
        CHECK(dev <= 1e-9, "A11 %s: forces after 40 steps differ by %.3e (rel)", cases[c].name, dev);
        printf("%s A11 pair across the %s: first forces bit-identical %s, after 40 steps rel diff %.2e (<= 1e-9)\n",
               same && dev <= 1e-9 ? "ok  " : "FAIL", cases[c].name, same ? "yes" : "NO", dev);
        sim_destroy(a0);
        sim_destroy(a40);
    }
    sim_destroy(r0);
    sim_destroy(r40);
}

/* A11(c): a cohesive pair (N_c = 100, at delta_eq, n along y) sliding and orbiting (relative tangential
 * velocity 4 along x, so the spring hits the Coulomb bound) while drifting at vx = 3 through the x face of
 * a periodic 8 x 8 box, with several neighbour-list rebuilds and one image wrap. The tangential force
 * must be continuous at every rebuild (a reset spring would drop it from ~200 to ~20), and the whole
 * history must match the same pair in an open box (no wrap) to 1e-8. */
static void test_a11_wrap(void)
{
    const double kn = 2e5, Nc = 100, deq = 4 * Nc / kn;
    struct sim *run[2];
    int failed = 0, jumps = 0, rebuild_steps = 0, sliding = 0;
    for (int per = 0; per < 2; per++) {
        struct params p = pair_params(kn, Nc, 8.70, 0.5);
        struct sim *s = sim_create(&p);
        s->periodic = per, s->Lx = 8, s->Ly = 8;
        sim_add_grain(s, 7.0, 4, 4, 1, 0);
        sim_add_grain(s, 7.0, 4 + 1 - deq, 4, 1, 0);
        s->vx[0] = 3 + 2, s->vx[1] = 3 - 2;
        prepare_or_die(s);
        double prev_ft = 0;
        int64_t prev_builds = s->nb.builds;
        for (int k = 0; k < 6000 && !failed; k++) {
            step_or_fail(s, 1, &failed);
            double ft[3], fn;
            tangential_force(s, ft, &fn);
            double f = norm3(ft);
            if (per && s->nb.builds != prev_builds) {
                rebuild_steps++;
                if (prev_ft > 50 && f < 0.5 * prev_ft) jumps++; /* a reset spring restarts at k_t v_t dt < 25 */
            }
            if (per && f > 50) sliding++;
            prev_ft = f, prev_builds = s->nb.builds;
        }
        run[per] = s;
    }
    struct sim *o = run[0], *w = run[1];
    CHECK(!failed, "A11 wrap: run failed");
    CHECK(w->x[0] < 7.0 && o->x[0] > 8.0, "A11 wrap set-up: the pair did not cross the face (x = %g, open x = %g)",
          w->x[0], o->x[0]);
    CHECK(rebuild_steps >= 3 && sliding > 100, "A11 wrap set-up: %d rebuilds, %d steps with |F_t| > 50", rebuild_steps,
          sliding);
    CHECK(jumps == 0, "A11 wrap: tangential force dropped at %d of %d rebuilds", jumps, rebuild_steps);
    double ho[3] = {o->nb.hist[0].sx, o->nb.hist[0].sy, o->nb.hist[0].sz};
    double hw[3] = {w->nb.hist[0].sx, w->nb.hist[0].sy, w->nb.hist[0].sz};
    double dh[3] = {hw[0] - ho[0], hw[1] - ho[1], hw[2] - ho[2]};
    double fo[3] = {o->fx[0], o->fy[0], o->fz[0]}, fw[3] = {w->fx[0] - fo[0], w->fy[0] - fo[1], w->fz[0] - fo[2]};
    double eh = norm3(dh) / fmax(norm3(ho), 1e-300), ef = norm3(fw) / norm3(fo);
    CHECK(norm3(ho) > 0 && eh <= 1e-8 && ef <= 1e-8, "A11 wrap: spring differs by %.3e, force by %.3e (rel)", eh, ef);
    printf("%s A11 history across image wrap: %d rebuilds, no drop, spring vs open box rel diff %.2e, force %.2e "
           "(<= 1e-8)\n",
           jumps == 0 && eh <= 1e-8 && ef <= 1e-8 ? "ok  " : "FAIL", rebuild_steps, eh, ef);
    sim_destroy(o);
    sim_destroy(w);
}

/* A11 with threads (--threads T, force.c's OpenMP rows): a 512-grain cohesive frictional packing in a
 * periodic box, alone or between two frozen layers (a floor, and a lid, so that the frozen grains are
 * touched by the first and the last thread: the spilled path of force.c), on 2 and 3 threads. The first
 * forces and torques, on every grain, frozen ones included, equal the serial ones to 1e-13 of the largest
 * force (only the grouping of a grain's contributions differs); momentum is conserved to 1e-12 per step
 * (without frozen grains); two threaded runs are bit-identical (deterministic for a given thread count);
 * 200 steps in one call (the fused threaded integrator and its split of the grains, sim.c correct_drift)
 * agree with serial to 1e-10 d in position (a grain skipped or integrated twice fails it: tried). */
/* An empty periodic L x L box for the packings below: k_n 2e5, N_c = 100, Q 8.70, mu 0.5, on threads threads. */
static struct sim *packing_box(int threads, double L)
{
    struct params p = pair_params(2e5, 100, 8.70, 0.5);
    p.threads = threads;
    struct sim *s = sim_create(&p);
    s->periodic = 1, s->Lx = L, s->Ly = L;
    return s;
}

static struct sim *threaded_packing_sorted(int threads, int frozen, int sort)
{
    struct sim *s = packing_box(threads, 8);
    uint64_t keep = rng_state;
    rng_state = 0x853C49E6748FEA9Bull; /* the same packing for every call */
    /* simple cubic lattice of spacing 1 with diameters 1 + [0, 0.004]: overlaps around delta_eq = 0.002 */
    for (int a = 0; a < 8; a++)
        for (int b = 0; b < 8; b++)
            for (int c = 0; c < 8; c++) {
                int i = sim_add_grain(s, a + 0.5 + 2e-4 * urand(), b + 0.5 + 2e-4 * urand(), c + 2e-4 * urand(),
                                      1.0 + 0.004 * urand(), 0);
                s->vx[i] = urand() - 0.5, s->vy[i] = urand() - 0.5, s->vz[i] = urand() - 0.5;
                s->wx[i] = 2 * (urand() - 0.5), s->wy[i] = 2 * (urand() - 0.5), s->wz[i] = 2 * (urand() - 0.5);
            }
    if (frozen)
        for (int a = 0; a < 8; a++)
            for (int b = 0; b < 8; b++)
                for (int lid = 0; lid < 2; lid++)
                    sim_add_grain(s, a + 0.5 + 2e-4 * urand(), b + 0.5 + 2e-4 * urand(), lid ? 8.0 : -1.0,
                                  1.0 + 0.004 * urand(), 1);
    rng_state = keep;
    if (sort) sim_sort(s);
    prepare_or_die(s);
    return s;
}

static struct sim *threaded_packing(int threads, int frozen)
{
    return threaded_packing_sorted(threads, frozen, 0);
}

/* The contact energy of the stability check (sim.c sim_contact_energy, summed per block of 1024 rows): a
 * 1,728-grain packing (two blocks) gives the same value bit for bit on 1, 2 and 3 threads, and agrees to
 * 1e-12 with U summed here over the whole list in row order (REFERENCE 2.1's U(delta), contact.c). */
static void test_energy_threads(void)
{
    double u[4] = {0, 0, 0, 0}, naive = 0;
    int64_t contacts = 0;
    for (int threads = 1; threads <= 3; threads++) {
        struct sim *s = packing_box(threads, 12);
        uint64_t keep = rng_state;
        rng_state = 0x2545F4914F6CDD1Dull;
        for (int a = 0; a < 12; a++)
            for (int b = 0; b < 12; b++)
                for (int c = 0; c < 12; c++)
                    sim_add_grain(s, a + 0.5 + 2e-4 * urand(), b + 0.5 + 2e-4 * urand(), c + 2e-4 * urand(),
                                  1.0 + 0.004 * urand(), 0);
        rng_state = keep;
        prepare_or_die(s);
        u[threads] = sim_contact_energy(s);
        if (threads == 1) {
            for (int i = 0; i < s->nm; i++)
                for (int64_t k = s->nb.start[i]; k < s->nb.start[i + 1]; k++) {
                    const uint32_t e = s->nb.entry[k];
                    const int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
                    const double dx = s->x[i] - s->x[j] - s->nb.ox[img], dy = s->y[i] - s->y[j] - s->nb.oy[img];
                    const double dz = s->z[i] - s->z[j];
                    const double delta = s->r[i] + s->r[j] - sqrt(dx * dx + dy * dy + dz * dz);
                    naive += contact_energy(&s->cp, delta);
                    contacts += delta > 0;
                }
        }
        sim_destroy(s);
    }
    const int same = u[1] == u[2] && u[1] == u[3];
    CHECK(contacts > 3000, "energy: only %lld contacts (set-up)", (long long)contacts);
    CHECK(same, "energy: %.17g (1 thread), %.17g (2), %.17g (3) differ", u[1], u[2], u[3]);
    CHECK_REL(u[1], naive, 1e-12, "energy: blocked sum vs the whole list in row order");
    printf("%s contact energy of the check, 1,728 grains, %lld contacts: %.12g on 1, 2 and 3 threads (%s), "
           "whole-list sum %.12g\n",
           same && fabs(u[1] - naive) <= 1e-12 * fabs(naive) ? "ok  " : "FAIL", (long long)contacts, u[1],
           same ? "equal" : "DIFFER", naive);
}

/* sim_sort before sim_prepare (dem bench sorts a data file's grains so): the grains are permuted (z-major
 * cells instead of the lattice's x-major order) and nothing else changes. Per grain id, position and the
 * first forces equal those of the unsorted packing (1e-13 of the largest force: only the order of a grain's
 * contributions differs), and 100 steps later the positions still agree to 1e-10 d. */
static void test_sort_before_prepare(void)
{
    struct sim *a = threaded_packing_sorted(1, 1, 0), *b = threaded_packing_sorted(1, 1, 1);
    int moved = 0, failed = 0;
    int64_t nmax = 0;
    for (int i = 0; i < a->n; i++) nmax = a->id[i] > nmax ? a->id[i] : nmax;
    int *at = xmalloc((size_t)(nmax + 1) * sizeof *at); /* a's index of each id */
    for (int i = 0; i < a->n; i++) at[a->id[i]] = i;
    double fbig = 0, df = 0, dx = 0;
    for (int i = 0; i < b->n; i++) {
        const int k = at[b->id[i]];
        moved += k != i;
        fbig = fmax(fbig, fabs(a->fz[k]));
        df = fmax(df, fmax(fabs(a->fx[k] - b->fx[i]),
                           fmax(fabs(a->fy[k] - b->fy[i]), fabs(a->fz[k] - b->fz[i]))));
    }
    step_or_fail(a, 100, &failed);
    step_or_fail(b, 100, &failed);
    for (int i = 0; i < b->n && !failed; i++) { /* a keeps its order for 100 steps (a sort needs 20 builds) */
        const int k = at[b->id[i]];
        dx = fmax(dx, fmax(fabs(a->x[k] - b->x[i]), fmax(fabs(a->y[k] - b->y[i]), fabs(a->z[k] - b->z[i]))));
    }
    const int ok = moved > b->nm / 2 && df <= 1e-13 * fbig && !failed && dx <= 1e-10;
    CHECK(moved > b->nm / 2, "sim_sort permuted only %d of %d grains", moved, b->nm);
    CHECK(df <= 1e-13 * fbig, "sorted first forces differ by %.3e of the largest", df / fbig);
    CHECK(!failed && dx <= 1e-10, "sorted positions after 100 steps differ by %.3e d", dx);
    printf("%s sim_sort before prepare: %d of %d grains moved; first forces %.2e of the largest (<= 1e-13), "
           "positions after 100 steps %.2e d (<= 1e-10)\n",
           ok ? "ok  " : "FAIL", moved, b->nm, df / fbig, dx);
    free(at);
    sim_destroy(a);
    sim_destroy(b);
}

/* The overlap limit inside sim.c's fused threaded loop: a loose packing whose grains collide, with the limit
 * just above its overlap after 20 steps, stops on 2 threads at the same step, with the same overlap (to
 * 1e-12), as on 1 thread; and the limit is found in the middle of the fused steps, not at a check step
 * (every 128), where the loop hands over to the serial code anyway. */
static struct sim *loose_packing(int threads);
static void test_fused_overlap(void)
{
    struct sim *a = loose_packing(1), *b = loose_packing(2);
    int failed = 0;
    step_or_fail(a, 20, &failed);
    step_or_fail(b, 20, &failed);
    const double limit = 1.02 * fmax(a->max_overlap, 1e-4);
    a->p.overlap_limit = b->p.overlap_limit = limit;
    const int64_t s0 = a->step;
    const int ra = failed ? 0 : sim_run(a, 5000), rb = failed ? 0 : sim_run(b, 5000);
    const int ok = ra == EXIT_UNSTABLE && rb == EXIT_UNSTABLE && a->step == b->step &&
                   fabs(a->max_overlap - b->max_overlap) <= 1e-12 * limit && (a->step & 127) != 0;
    CHECK(ok, "fused overlap stop: 1 thread rc %d step %lld overlap %.15g, 2 threads rc %d step %lld "
          "overlap %.15g", ra, (long long)a->step, a->max_overlap, rb, (long long)b->step, b->max_overlap);
    printf("%s overlap limit %.4g on 1 and 2 threads: stopped at step %lld and %lld (%lld steps on), overlap "
           "%.6g and %.6g\n",
           ok ? "ok  " : "FAIL", limit, (long long)a->step, (long long)b->step, (long long)(a->step - s0),
           a->max_overlap, b->max_overlap);
    sim_destroy(a);
    sim_destroy(b);
}

static void test_a11_threads(int threads, int frozen)
{
    struct sim *s1 = threaded_packing(1, frozen), *s2 = threaded_packing(threads, frozen);
    struct sim *s3 = threaded_packing(threads, frozen);
    const double *a[6] = {s1->fx, s1->fy, s1->fz, s1->tx, s1->ty, s1->tz};
    const double *b[6] = {s2->fx, s2->fy, s2->fz, s2->tx, s2->ty, s2->tz};
    double fbig = 0, dmax = 0;
    for (int k = 0; k < 6; k++)
        for (int i = 0; i < s1->n; i++) {
            fbig = fmax(fbig, fabs(a[k][i]));
            dmax = fmax(dmax, fabs(a[k][i] - b[k][i]));
        }
    double fz_frozen = 0; /* the floor and the lid carry forces: the frozen grains are in the check */
    for (int i = s1->nm; i < s1->n; i++) fz_frozen += fabs(s1->fz[i]);
    CHECK(s1->ncontacts > 1000 && s1->ncontacts == s2->ncontacts, "threads: %lld vs %lld contacts (set-up)",
          (long long)s1->ncontacts, (long long)s2->ncontacts);
    CHECK(!frozen || fz_frozen > 1, "threads: no force on the frozen layers (set-up): %g", fz_frozen);
    CHECK(dmax <= 1e-13 * fbig, "threads %d: forces differ from serial by %.3e of the largest force", threads,
          dmax / fbig);
    printf("%s A11 --threads %d vs serial, 512 grains%s, %lld contacts: max force/torque difference %.2e of the "
           "largest force (<= 1e-13)\n",
           dmax <= 1e-13 * fbig ? "ok  " : "FAIL", threads, frozen ? " between 128 frozen" : "",
           (long long)s1->ncontacts, dmax / fbig);
    double worst = 0;
    int failed = 0;
    for (int k = 0; k < 200 && !failed; k++) {
        double P0[3] = {0, 0, 0}, P1[3] = {0, 0, 0}, scale = 0;
        for (int i = 0; i < s2->n; i++) P0[0] += s2->m[i] * s2->vx[i], P0[1] += s2->m[i] * s2->vy[i], P0[2] += s2->m[i] * s2->vz[i];
        step_or_fail(s2, 1, &failed);
        step_or_fail(s3, 1, &failed);
        for (int i = 0; i < s2->n; i++) {
            P1[0] += s2->m[i] * s2->vx[i], P1[1] += s2->m[i] * s2->vy[i], P1[2] += s2->m[i] * s2->vz[i];
            scale += s2->m[i] * sqrt(s2->vx[i] * s2->vx[i] + s2->vy[i] * s2->vy[i] + s2->vz[i] * s2->vz[i]);
        }
        double dP[3] = {P1[0] - P0[0], P1[1] - P0[1], P1[2] - P0[2]};
        worst = fmax(worst, norm3(dP) / scale);
    }
    int same = !failed && memcmp(s2->x, s3->x, (size_t)s2->n * sizeof(double)) == 0 &&
               memcmp(s2->vz, s3->vz, (size_t)s2->n * sizeof(double)) == 0 &&
               memcmp(s2->wy, s3->wy, (size_t)s2->n * sizeof(double)) == 0;
    /* and after the 200 steps, the serial run against the threaded one: every force still agrees (the
     * rounding differences grow, but stay far below this bound), frozen grains included */
    step_or_fail(s1, 200, &failed);
    double dlate = 0;
    for (int k = 0; k < 6 && !failed; k++)
        for (int i = 0; i < s1->n; i++) dlate = fmax(dlate, fabs(a[k][i] - b[k][i]));
    CHECK(!failed && dlate <= 1e-8 * fbig, "threads %d: after 200 steps forces differ from serial by %.3e", threads,
          dlate / fbig);
    printf("%s A11 --threads %d%s vs serial after 200 steps: max force/torque difference %.2e of the largest (<= 1e-8)\n",
           !failed && dlate <= 1e-8 * fbig ? "ok  " : "FAIL", threads, frozen ? " with frozen layers" : "", dlate / fbig);
    /* s2 ran its 200 steps one call at a time (the integrator's unfused path); s4 runs them in one call, as
     * s1 did: the fused, threaded integrator (sim.c correct_drift, its split of the grains between the
     * threads) against the serial one. A grain skipped or integrated twice by a thread moves by ~1e-2 d */
    struct sim *s4 = threaded_packing(threads, frozen);
    step_or_fail(s4, 200, &failed);
    double dx4 = 0, dv4 = 0;
    for (int i = 0; i < s1->nm && !failed; i++) {
        dx4 = fmax(dx4, fmax(fabs(s1->x[i] - s4->x[i]),
                             fmax(fabs(s1->y[i] - s4->y[i]), fabs(s1->z[i] - s4->z[i]))));
        dv4 = fmax(dv4, fmax(fabs(s1->vx[i] - s4->vx[i]),
                             fmax(fabs(s1->vy[i] - s4->vy[i]), fabs(s1->vz[i] - s4->vz[i]))));
    }
    CHECK(!failed && dx4 <= 1e-10 && dv4 <= 1e-8,
          "threads %d: 200 steps in one call differ from serial: |dx| %.3e, |dv| %.3e", threads, dx4, dv4);
    printf("%s A11 --threads %d%s, 200 steps in one call, vs serial: max |dx| %.2e d (<= 1e-10), |dv| %.2e "
           "(<= 1e-8)\n",
           !failed && dx4 <= 1e-10 && dv4 <= 1e-8 ? "ok  " : "FAIL", threads,
           frozen ? " with frozen layers" : "", dx4, dv4);
    sim_destroy(s4);
    const int mom_ok = frozen || worst <= 1e-12; /* the frozen layers take momentum */
    CHECK(!failed && mom_ok, "threads: momentum per step %.3e", worst);
    CHECK(same, "threads: two --threads %d runs differ after 200 steps", threads);
    printf("%s A11 --threads %d%s: momentum per step %.2e%s; two threaded runs bit-identical after 200 steps: %s\n",
           !failed && mom_ok && same ? "ok  " : "FAIL", threads, frozen ? " with frozen layers" : "", worst,
           frozen ? " (not checked: the frozen layers take momentum)" : " (<= 1e-12)", same ? "yes" : "NO");
    sim_destroy(s1);
    sim_destroy(s2);
    sim_destroy(s3);
}

/* The fused loop's private views and band copies (sim.c: each thread t > 0 reads and writes its grains in a
 * copy of its own and copies to the lower threads' views the grains their rows reach) with thin row ranges:
 * the z-sorted 512-grain packing between frozen layers on 10 threads (about 51 rows each, its z-layers 64
 * grains), where a thread's band reaches past the
 * next thread's rows (checked: the case where a band is copied into two views). 300 steps in one call,
 * through the check of step 256 inside the fused loop, agree with serial to 1e-10 d in position and 1e-8 in
 * velocity (tried: copying a band only into the next lower thread's view, or copying a view back into the
 * shared arrays from the band's end instead of from the end of what went into them at every step, fails it
 * with |dv| above 1). */
static void test_fused_views(void)
{
    const int threads = 10;
    struct sim *s1 = threaded_packing_sorted(1, 1, 1), *s5 = threaded_packing_sorted(threads, 1, 1);
    int failed = 0;
    step_or_fail(s1, 300, &failed);
    step_or_fail(s5, 300, &failed);
    int past = 0; /* a thread u whose band reaches past the rows of thread u + 1 */
    for (int u = 0; u + 2 <= threads && s5->split_nt == threads; u++) past |= s5->split_band[u] > s5->split_row[u + 2];
    double dx = 0, dv = 0;
    for (int i = 0; i < s1->nm && !failed; i++) {
        dx = fmax(dx, fmax(fabs(s1->x[i] - s5->x[i]), fmax(fabs(s1->y[i] - s5->y[i]), fabs(s1->z[i] - s5->z[i]))));
        dv = fmax(dv, fmax(fabs(s1->vx[i] - s5->vx[i]), fmax(fabs(s1->wy[i] - s5->wy[i]), fabs(s1->vz[i] - s5->vz[i]))));
    }
    const int ok = !failed && past && dx <= 1e-10 && dv <= 1e-8;
    CHECK(ok, "fused views, %d threads: band past the next thread %d, |dx| %.3e, |dv| %.3e", threads, past, dx, dv);
    printf("%s fused loop on %d threads, a band reaching past the next thread's rows (%s), 300 steps vs serial: "
           "max |dx| %.2e d (<= 1e-10), |dv|, |dw| %.2e (<= 1e-8)\n",
           ok ? "ok  " : "FAIL", threads, past ? "yes" : "NO", dx, dv);
    sim_destroy(s1);
    sim_destroy(s5);
}

/* The energy check every 128 steps inside the fused loop (sim.c fused_energies): with the last check's
 * energies set to almost nothing, a packing moving at KE above 1 m g d per grain trips the blow-up test at
 * the next check step, on 2 threads as on 1: same exit status, same step (a multiple of 128), the same
 * message, and the same state (velocities completed, positions not drifted; to 1e-10 d and 1e-8). */
static void test_fused_check(void)
{
    struct sim *s[2] = {loose_packing(1), loose_packing(2)};
    int rc[2];
    for (int a = 0; a < 2; a++) {
        for (int i = 0; i < s[a]->nm; i++) s[a]->vx[i] *= 3, s[a]->vy[i] *= 3, s[a]->vz[i] *= 3;
        s[a]->ke_check = 1e-3, s[a]->u_check = 0;
        rc[a] = sim_run(s[a], 1000);
    }
    double dx = 0, dv = 0;
    for (int i = 0; i < s[0]->nm; i++) {
        dx = fmax(dx, fmax(fabs(s[0]->x[i] - s[1]->x[i]), fabs(s[0]->z[i] - s[1]->z[i])));
        dv = fmax(dv, fmax(fabs(s[0]->vx[i] - s[1]->vx[i]), fabs(s[0]->vz[i] - s[1]->vz[i])));
    }
    const int same_msg = s[0]->error && s[1]->error && strcmp(s[0]->error, s[1]->error) == 0;
    const int ok = rc[0] == EXIT_UNSTABLE && rc[1] == EXIT_UNSTABLE && s[0]->step == s[1]->step &&
                   (s[0]->step & 127) == 0 && same_msg && strstr(s[0]->error, "blow-up") && dx <= 1e-10 && dv <= 1e-8;
    CHECK(ok, "fused check: rc %d %d, steps %lld %lld, messages \"%s\" / \"%s\", |dx| %.3e |dv| %.3e", rc[0], rc[1],
          (long long)s[0]->step, (long long)s[1]->step, s[0]->error ? s[0]->error : "-", s[1]->error ? s[1]->error : "-",
          dx, dv);
    printf("%s energy check inside the fused loop: 1 and 2 threads stop at step %lld and %lld with %s messages; "
           "state |dx| %.2e d, |dv| %.2e\n",
           ok ? "ok  " : "FAIL", (long long)s[0]->step, (long long)s[1]->step, same_msg ? "the same" : "different", dx,
           dv);
    sim_destroy(s[0]);
    sim_destroy(s[1]);
}

/* A loose 512-grain lattice (spacing 1.05, gaps of about 0.05 d) between a frozen floor and lid, fast random
 * velocities (up to 2 (g d)^1/2) and spins: grains collide, stick (N_c = 100) and part. */
static struct sim *loose_packing(int threads)
{
    struct sim *s = packing_box(threads, 8.4);
    uint64_t keep = rng_state;
    rng_state = 0x2545F4914F6CDD1Dull;
    for (int a = 0; a < 8; a++)
        for (int b = 0; b < 8; b++)
            for (int c = 0; c < 8; c++) {
                int i = sim_add_grain(s, 1.05 * (a + 0.5), 1.05 * (b + 0.5), 1.05 * c, 1.0 + 0.004 * urand(), 0);
                s->vx[i] = 4 * (urand() - 0.5), s->vy[i] = 4 * (urand() - 0.5), s->vz[i] = 4 * (urand() - 0.5);
                s->wx[i] = 4 * (urand() - 0.5), s->wy[i] = 4 * (urand() - 0.5), s->wz[i] = 4 * (urand() - 0.5);
            }
    for (int a = 0; a < 8; a++)
        for (int b = 0; b < 8; b++)
            for (int lid = 0; lid < 2; lid++)
                sim_add_grain(s, 1.05 * (a + 0.5), 1.05 * (b + 0.5), lid ? 8.4 : -1.05, 1.0, 1);
    rng_state = keep;
    prepare_or_die(s);
    return s;
}

/* The near list (struct sim, near_skin; force.c): the loose packing (contacts open and close), 3000 steps on
 * 1 and on 2 threads, with the near list (SIM_NEAR_SKIN) and without it (near_skin 1e9: every entry of the
 * Verlet list is scanned at every step, and the near list is never rebuilt, as before it existed).
 * Positions, velocities, spins and every spring must be bit-identical: the near list only skips pairs that
 * cannot be in contact. Checked to be exercised: the near list was rebuilt at least 10 times, on at least 2
 * Verlet lists, and holds fewer entries than the list. */
static void test_near_list(int threads)
{
    struct sim *a = loose_packing(threads), *b = loose_packing(threads);
    b->near_skin = 1e9;
    int failed = 0;
    const int64_t builds0 = a->nb.builds;
    step_or_fail(a, 3000, &failed);
    step_or_fail(b, 3000, &failed);
    const size_t n = (size_t)a->n * sizeof(double);
    int same = !failed && a->nb.nentries == b->nb.nentries;
    const double *pa[9] = {a->x, a->y, a->z, a->vx, a->vy, a->vz, a->wx, a->wy, a->wz};
    const double *pb[9] = {b->x, b->y, b->z, b->vx, b->vy, b->vz, b->wx, b->wy, b->wz};
    for (int k = 0; k < 9 && same; k++) same = memcmp(pa[k], pb[k], n) == 0;
    if (same) same = memcmp(a->nb.hist, b->nb.hist, (size_t)a->nb.nentries * sizeof *a->nb.hist) == 0;
    int64_t near = 0;
    for (int t = 0; t < a->near_nt; t++) near += a->near_n[t];
    const int used = a->near_builds >= 10 && a->nb.builds - builds0 >= 2 && near < a->nb.nentries;
    CHECK(!failed && used, "near list not exercised: %lld near builds, %lld list builds, %lld of %lld entries",
          (long long)a->near_builds, (long long)(a->nb.builds - builds0), (long long)near, (long long)a->nb.nentries);
    CHECK(same, "near list on %d thread(s): the state after 3000 steps differs from the whole list's", threads);
    printf("%s near list (skin %g d) on %d thread(s): %lld near builds on %lld list builds, %lld of %lld entries "
           "scanned at the end; 3000 steps bit-identical to scanning the whole list: %s\n",
           same && used ? "ok  " : "FAIL", a->near_skin, threads, (long long)a->near_builds,
           (long long)(a->nb.builds - builds0), (long long)near, (long long)a->nb.nentries, same ? "yes" : "NO");
    sim_destroy(a);
    sim_destroy(b);
}

/* The per-grain arrays after growth (sim.c, grow): contents kept, new slots zero, no two arrays
 * overlapping, and at a power-of-two capacity the first element of every array in an L1 set of its own
 * (address / 64 mod 64): the layout that keeps element i of all 28 arrays out of one 12-way set. */
static void test_grain_layout(void)
{
    struct params p = pair_params(2e5, 0, 8.7, 0.5);
    struct sim *s = sim_create(&p);
    sim_add_grain(s, 0.25, 0.5, 0.75, 1, 0);
    s->vx[0] = 3, s->wz[0] = -2;
    sim_reserve(s, 16384);
    const double *arrs[] = {s->x,  s->y,  s->z,   s->vx,  s->vy,  s->vz,  s->wx,  s->wy,  s->wz,  s->fx,
                            s->fy, s->fz, s->tx,  s->ty,  s->tz,  s->ofx, s->ofy, s->ofz, s->otx, s->oty,
                            s->otz, s->r, s->m,   s->invm, s->invI, s->nx0, s->ny0, s->nz0};
    const int na = (int)(sizeof arrs / sizeof arrs[0]);
    CHECK(s->cap == 16384, "capacity %d", s->cap);
    CHECK(s->x[0] == 0.25 && s->y[0] == 0.5 && s->z[0] == 0.75 && s->vx[0] == 3 && s->wz[0] == -2 &&
              s->r[0] == 0.5,
          "grain 0 kept through the growth");
    int zero = 1, apart = 1, sets_distinct = 1;
    for (int k = 0; k < na; k++) {
        for (int i = 1; i < s->cap; i++) zero &= arrs[k][i] == 0;
        for (int l = 0; l < na; l++) {
            if (l == k) continue;
            apart &= arrs[l] >= arrs[k] + s->cap || arrs[k] >= arrs[l] + s->cap;
            sets_distinct &= ((uintptr_t)arrs[k] / 64) % 64 != ((uintptr_t)arrs[l] / 64) % 64;
        }
    }
    CHECK(zero, "new slots are zero");
    CHECK(apart, "no two arrays overlap");
    CHECK(sets_distinct, "the %d arrays start in %d different L1 sets", na, na);
    sim_destroy(s);
}

int main(void)
{
    double t0 = wall_seconds();
    test_grain_layout();
    test_a1();
    test_a12();
    test_force_loop();
    test_a2();
    test_a3();
    test_a4();
    test_a7b();
    test_a10a();
    test_a10b_instrumented();
    test_a10bc();
    test_prepare_history();
    test_a11_momentum();
    test_a11_periodic();
    test_a11_wrap();
    test_a11_threads(2, 0);
    test_sort_before_prepare();
    test_fused_overlap();
    test_energy_threads();
    test_a11_threads(2, 1);
    test_a11_threads(3, 1);
    test_fused_views();
    test_fused_check();
    test_near_list(1);
    test_near_list(2);
    printf("time: %.2f s\n", wall_seconds() - t0);
    return test_report();
}
