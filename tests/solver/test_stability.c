/* test_stability.c: time-step rule, stability bound and numerical-trouble detection of the integrator
 * (ACCEPTANCE B1 and DESIGN "numerical trouble is detected, not hidden"), plus the many-body energy check
 * A7(c).
 *
 *  - B1: dt = t_c(m_eff,min)/dt-factor for a polydisperse set, the lightest pair found.
 *  - Stiff cohesive packet: k_n = 2e7, Q = 0.94, N_c = 200, 100 polydisperse grains thrown onto a frozen
 *    bed under gravity in a small periodic box, default dt-factor: runs without trouble.
 *  - An explicit --dt beyond the stability bound is refused by sim_prepare (EXIT_BADINPUT, "stability").
 *  - Every explicit dt that sim_prepare accepts must be stable for the stiffest pair: a loaded pair at
 *    0.9 x the reported bound must damp out, not grow.
 *  - Trouble is reported with EXIT_UNSTABLE and a message, never as NaN: initial overlap beyond the limit,
 *    a deeply (but admissibly) overlapped packet that explodes, a NaN velocity, a dt forced past the bound.
 *  - A7(c): ~1000 grains, gamma_n = 0, mu_p = 0, N_c = 100, no gravity, periodic: KE + U conserved.
 * Units: d, (d/g)^1/2, m g. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "harness.h"
#include "params.h"
#include "sim.h"
#include "util.h"

static uint64_t rng_state = 0xD1B54A32D192ED03ull;
static double urand(void) /* xorshift64, uniform in [0, 1) */
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static double gauss(void)
{
    double u = urand(), v = urand();
    return sqrt(-2 * log(1 - u)) * cos(2 * M_PI * v);
}

static int all_finite(const struct sim *s)
{
    for (int i = 0; i < s->nm; i++)
        if (!isfinite(s->x[i] + s->y[i] + s->z[i] + s->vx[i] + s->vy[i] + s->vz[i])) return 0;
    return 1;
}

/* A flow-scene parameter set (polydisperse masses m = d^3/(1+p^2)). */
static struct params flow_params(double kn, double Nc, double Q)
{
    struct params p;
    params_defaults(&p, SCENE_INCLINE);
    p.kn = kn, p.Nc = Nc, p.Q = Q;
    return p;
}

/* Frozen square bed (spacing 1, d = 1, z = 0) over an L x L periodic box, and a 5 x 5 x 5 lattice of
 * mobile grains (spacing a; diameters d_all, or uniform in [1-p, 1+p] when d_all = 0) starting at
 * z = 1.25, thrown down at 1 (g d)^1/2 with a random spread of 0.5; gravity normal to the bed. */
static struct sim *packet(const struct params *p, double L, double a, double d_all)
{
    struct sim *s = sim_create(p);
    s->periodic = 1, s->Lx = L, s->Ly = L;
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 5; i++) {
                double d = d_all > 0 ? d_all : 1 - p->polydispersity + 2 * p->polydispersity * urand();
                int g = sim_add_grain(s, 0.3 + a * i, 0.3 + a * j, 1.25 + a * k, d, 0);
                s->vx[g] = 0.5 * gauss(), s->vy[g] = 0.5 * gauss(), s->vz[g] = -1 + 0.5 * gauss();
            }
    for (int j = 0; j < (int)L; j++)
        for (int i = 0; i < (int)L; i++) sim_add_grain(s, i + 0.5, j + 0.5, 0, 1, 1);
    sim_set_theta(s, 0);
    return s;
}

/* B1: dt = t_c(m_eff,min)/50, m_eff,min = m1 m2/(m1+m2) of the two lightest mobile grains. */
static void test_b1(void)
{
    struct params p = flow_params(2e7, 200, 8.70);
    struct sim *s = sim_create(&p);
    s->periodic = 0;
    for (int i = 0; i < 200; i++) sim_add_grain(s, 1.3 * (i % 10), 1.3 * ((i / 10) % 10), 1.3 * (i / 100), 0.85 + 0.35 * urand(), 0);
    sim_add_grain(s, 20, 0, 0, 0.8, 0); /* the two lightest: d = 0.8 and 0.81 */
    sim_add_grain(s, 22, 0, 0, 0.81, 0);
    sim_add_grain(s, 24, 0, 0, 0.5, 1); /* a lighter frozen grain does not count (m_eff = m_mobile) */
    char *cause = NULL;
    int rc = sim_prepare(s, &cause);
    CHECK(rc == 0, "B1 prepare: %s", cause ? cause : "?");
    double m1 = 0.8 * 0.8 * 0.8 / 1.04, m2 = 0.81 * 0.81 * 0.81 / 1.04, meff = m1 * m2 / (m1 + m2);
    double gam = sqrt(2e7) / 8.70, tc = M_PI / sqrt(2e7 / meff - 0.25 * gam * gam);
    CHECK_REL(s->dt, tc / 50, 1e-12, "B1 dt = t_c(lightest pair)/50 (k_n = 2e7, Q = 8.7, polydispersity 0.2)");
    CHECK(s->dt > 6.5e-6 && s->dt < 8.5e-6, "B1 dt = %.4g outside the expected 7-8.5e-6 band", s->dt);
    free(cause);
    sim_destroy(s);
}

/* The stiff cohesive packet at the default dt-factor. */
static void test_packet(void)
{
    struct params p = flow_params(2e7, 200, 0.94);
    struct sim *s = packet(&p, 7, 1.21, 0);
    char *cause = NULL;
    int rc = sim_prepare(s, &cause);
    CHECK(rc == 0, "packet prepare: %s", cause ? cause : "?");
    if (rc) return;
    double max_ov = 0, max_ke = 0;
    int bad = 0;
    const int64_t chunk = 1000;
    int64_t nsteps = (int64_t)(0.8 / s->dt);
    for (int64_t k = 0; k < nsteps && !bad; k += chunk) {
        rc = sim_run(s, chunk);
        if (rc) bad = 1;
        max_ov = fmax(max_ov, s->max_overlap);
        max_ke = fmax(max_ke, sim_kinetic_energy(s) / s->nm);
    }
    double zmean = 0;
    for (int i = 0; i < s->nm; i++) zmean += s->z[i] / s->nm;
    CHECK(!bad, "packet (k_n=2e7, Q=0.94, N_c=200): sim_run returned %d: %s", rc, s->error ? s->error : "");
    CHECK(all_finite(s) && max_ov < 0.02 && max_ke < 2.0 && s->ncontacts > s->nm / 2,
          "packet: overlap %.3g, KE/grain max %.3g, %lld contacts", max_ov, max_ke, (long long)s->ncontacts);
    printf("%s stiff cohesive packet (k_n=2e7, Q=0.94, N_c=200, %d grains, dt=%.3g, %lld steps): max overlap %.2e d, "
           "max KE/grain %.3g, %lld contacts at the end, mean z %.3g\n",
           !bad && max_ov < 0.02 && max_ke < 2.0 && s->ncontacts > s->nm / 2 ? "ok  " : "FAIL", s->nm, s->dt,
           (long long)s->step, max_ov, max_ke, (long long)s->ncontacts, zmean);
    free(cause);
    sim_destroy(s);
}

/* A cohesionless pair pressed together by a constant load (stiffness k_n, m_eff = 1/2) at an explicit dt;
 * returns the final amplitude |delta - delta_0| relative to the initial one after nsteps, or INFINITY when
 * the run ends in numerical trouble. *prep receives sim_prepare's status. */
static double loaded_pair(double kn, double Q, double dt, int64_t nsteps, int *prep, char **cause)
{
    struct params p;
    params_defaults(&p, SCENE_COLLISION);
    p.kn = kn, p.Q = Q, p.Nc = 0, p.dt = dt;
    const double F0 = 100, d0 = F0 / kn;
    struct sim *s = sim_create(&p);
    s->periodic = 0;
    sim_add_grain(s, 0, 0, 0, 1, 0);
    sim_add_grain(s, 1 - 1.5 * d0, 0, 0, 1, 0);
    s->ext = xcalloc(6, sizeof(double));
    s->ext[0] = F0, s->ext[3] = -F0;
    *prep = sim_prepare(s, cause);
    if (*prep) {
        sim_destroy(s);
        return NAN;
    }
    double a0 = 0.5 * d0, amp = 0;
    int rc = sim_run(s, nsteps - 200);
    for (int k = 0; k < 200 && !rc; k++) {
        rc = sim_run(s, 1);
        double d = 1 - fabs(s->x[1] - s->x[0]);
        amp = fmax(amp, fabs(d - d0));
    }
    sim_destroy(s);
    return rc ? INFINITY : amp / a0;
}

/* --dt: refused beyond the bound with a message about stability; every accepted dt must be stable. */
static void test_dt_bound(void)
{
    const double kn = 2e7, Q = 0.94;
    struct contact_params cp;
    contact_setup(&cp, MODEL_HOOKE_JKR, kn, 0, Q, 0.5);
    const double bound = contact_dt_stable(&cp, 0.5, 0.1);
    int prep;
    char *cause = NULL;
    loaded_pair(kn, Q, 1e-3, 10, &prep, &cause);
    CHECK(prep == EXIT_BADINPUT && cause && strstr(cause, "stability"),
          "--dt 1e-3 at k_n = 2e7: sim_prepare returned %d, cause '%s'", prep, cause ? cause : "(none)");
    if (prep == EXIT_BADINPUT && cause) printf("ok   --dt 1e-3 refused: %s\n", cause);
    free(cause), cause = NULL;
    loaded_pair(kn, Q, 1.01 * bound, 10, &prep, &cause);
    CHECK(prep == EXIT_BADINPUT, "--dt = 1.01 x the reported bound %.4g accepted", bound);
    free(cause), cause = NULL;
    /* accepted step sizes: 0.6 and 0.9 of the reported bound; both must damp the loaded pair (Q = 0.94:
     * the amplitude falls by orders of magnitude within 4000 steps) */
    const double fr[] = {0.6, 0.9};
    for (int k = 0; k < 2; k++) {
        double amp = loaded_pair(kn, Q, fr[k] * bound, 4000, &prep, &cause);
        CHECK(prep == 0, "--dt = %.2f x bound refused: %s", fr[k], cause ? cause : "?");
        CHECK(amp < 1e-3, "--dt = %.2f x the reported bound (%.4g, accepted) is unstable for the stiffest pair: "
              "amplitude grew to %.3g x the initial one (Q = 0.94, k_n = 2e7)",
              fr[k], fr[k] * bound, amp);
        printf("%s --dt = %.2f x reported bound (%.4g) accepted; loaded pair amplitude after 4000 steps: %.3g x initial\n",
               prep == 0 && amp < 1e-3 ? "ok  " : "FAIL", fr[k], fr[k] * bound, amp);
        free(cause), cause = NULL;
    }
}

/* Trouble paths: always EXIT_UNSTABLE with a message, never a silent NaN. */
static void test_trouble(void)
{
    char *cause = NULL;
    /* (a) initial overlap beyond --overlap-limit */
    struct params p = flow_params(2e7, 200, 0.94);
    struct sim *s = sim_create(&p);
    s->periodic = 0;
    sim_add_grain(s, 0, 0, 0, 1, 0);
    sim_add_grain(s, 0.7, 0, 0, 1, 0);
    int rc = sim_prepare(s, &cause);
    CHECK(rc == EXIT_UNSTABLE && cause && strstr(cause, "overlap"), "overlap 0.3 d: prepare %d, '%s'", rc,
          cause ? cause : "(none)");
    if (rc == EXIT_UNSTABLE && cause) printf("ok   start overlapped by 0.3 d: status 3, '%s'\n", cause);
    free(cause), cause = NULL;
    sim_destroy(s);

    /* (b) a packet started deeply but admissibly overlapped at k_n = 2e7 explodes: lattice 1.104 for
     * d = 1.2, overlap 0.096 = 0.08 of the diameter (limit 0.1) */
    s = packet(&p, 7, 1.104, 1.2);
    rc = sim_prepare(s, &cause);
    CHECK(rc == 0, "deep packet: prepare %d '%s'", rc, cause ? cause : "");
    if (rc == 0) {
        double ov0 = s->max_overlap;
        rc = sim_run(s, 20000);
        CHECK(rc == EXIT_UNSTABLE && s->error && strstr(s->error, "numerical trouble"),
              "deeply overlapped packet (initial overlap %.3f): sim_run returned %d (%s)", ov0, rc,
              s->error ? s->error : "no message");
        if (rc == EXIT_UNSTABLE) printf("ok   packet started at overlap %.3f d: status 3, '%s'\n", ov0, s->error);
    }
    free(cause), cause = NULL;
    sim_destroy(s);

    /* (c) a NaN velocity */
    struct params q = flow_params(2e5, 100, 8.70);
    s = packet(&q, 7, 1.21, 0);
    rc = sim_prepare(s, &cause);
    s->vz[7] = NAN;
    rc = rc ? rc : sim_run(s, 1000);
    CHECK(rc == EXIT_UNSTABLE && s->error && strstr(s->error, "not finite"), "NaN velocity: status %d, '%s'", rc,
          s->error ? s->error : "(none)");
    if (rc == EXIT_UNSTABLE) printf("ok   NaN velocity: status 3, '%s'\n", s->error);
    free(cause), cause = NULL;
    sim_destroy(s);

    /* (d) dt forced past the bound after prepare (3 x): the divergence is caught */
    q = flow_params(2e7, 0, 0.94);
    s = packet(&q, 7, 1.21, 0);
    rc = sim_prepare(s, &cause);
    struct contact_params cp;
    contact_setup(&cp, MODEL_HOOKE_JKR, 2e7, 0, 0.94, 0.5);
    s->dt = 3 * contact_dt_stable(&cp, 0.25, 0.1);
    rc = rc ? rc : sim_run(s, 200000);
    CHECK(rc == EXIT_UNSTABLE && s->error, "dt 3 x bound: status %d, '%s'", rc, s->error ? s->error : "(none)");
    if (rc == EXIT_UNSTABLE) printf("ok   dt forced to 3 x the bound: status 3 at step %lld, '%s'\n", (long long)s->step, s->error);
    free(cause), cause = NULL;
    sim_destroy(s);
}

/* A7(c): periodic box of 1000 unit grains (10 x 10 x 10 jittered lattice, spacing 1.05, box 10.5 x 10.5,
 * open in z), gamma_n = 0, mu_p = 0, N_c = 100, k_n = 2e5, no gravity, Gaussian velocities (sigma 0.5 per
 * component): E = KE + sum U must stay within 1e-3 of E0 over the run. ACCEPTANCE asks for 1e5 steps, which takes
 * about 2 s here (~5e7 particle-steps/s), so the full 1e5 is run. */
#define NSTEPS_A7C 100000
static void test_a7c(void)
{
    struct params p;
    params_defaults(&p, SCENE_COLLISION);
    p.kn = 2e5, p.Nc = 100, p.Q = INFINITY, p.mu = 0;
    struct sim *s = sim_create(&p);
    s->periodic = 1, s->Lx = 10.5, s->Ly = 10.5;
    for (int k = 0; k < 10; k++)
        for (int j = 0; j < 10; j++)
            for (int i = 0; i < 10; i++) {
                int g = sim_add_grain(s, 1.05 * i + 0.02 * urand(), 1.05 * j + 0.02 * urand(), 1.05 * k + 0.02 * urand(),
                                      1, 0);
                s->vx[g] = 0.5 * gauss(), s->vy[g] = 0.5 * gauss(), s->vz[g] = 0.5 * gauss();
            }
    s->g[0] = s->g[1] = s->g[2] = 0;
    char *cause = NULL;
    int rc = sim_prepare(s, &cause);
    CHECK(rc == 0, "A7c prepare: %s", cause ? cause : "?");
    if (rc) return;
    const double E0 = sim_kinetic_energy(s) + sim_contact_energy(s);
    double maxdev = 0, t0 = wall_seconds(), sumt = 0, sume = 0, sumtt = 0, sumte = 0, umin = 0;
    int nsamp = 0;
    int64_t contacts = 0;
    for (int64_t k = 0; k < NSTEPS_A7C && !rc; k += 100) {
        rc = sim_run(s, 100);
        double u = sim_contact_energy(s), e = (sim_kinetic_energy(s) + u - E0) / E0;
        maxdev = fmax(maxdev, fabs(e));
        umin = fmin(umin, u);
        contacts += s->ncontacts;
        double t = s->time;
        sumt += t, sume += e, sumtt += t * t, sumte += t * e, nsamp++;
    }
    double wall = wall_seconds() - t0;
    double slope = (nsamp * sumte - sumt * sume) / (nsamp * sumtt - sumt * sumt); /* relative drift per unit time */
    CHECK(rc == 0, "A7c run: %s", s->error ? s->error : "");
    CHECK(maxdev < 1e-3 && contacts > 0, "A7c: max |E - E0|/E0 = %.3e, %lld contacts sampled", maxdev, (long long)contacts);
    printf("%s A7c 1000-grain periodic gas, Q=inf, mu=0, N_c=100: %d steps (dt %.3g, t = %.3g), max |dE|/E0 = %.2e "
           "(< 1e-3), linear trend %.2e over the run, E0 = %.4g, min sum U = %.3g, %.1f contacts per sample, "
           "%.1f s wall, %.3g particle-steps/s\n",
           rc == 0 && maxdev < 1e-3 ? "ok  " : "FAIL", NSTEPS_A7C, s->dt, s->time, maxdev, slope * s->time, E0, umin,
           (double)contacts / nsamp, wall, 1000.0 * NSTEPS_A7C / wall);
    free(cause);
    sim_destroy(s);
}

int main(void)
{
    double t0 = wall_seconds();
    test_b1();
    test_packet();
    test_dt_bound();
    test_trouble();
    double t1 = wall_seconds();
    test_a7c();
    printf("time: %.2f s (A7c %.2f s)\n", wall_seconds() - t0, wall_seconds() - t1);
    return test_report();
}
