/* test_flow.c: physics checks of the flow scenes (pile, incline, ramp), driven through the library API
 * (params_defaults, flow_create, flow_advance, flow_results; solver/scene_flow.h) on test-sized boxes.
 *
 * Checks (ids of shared/physics/ACCEPTANCE.md; reference values in docs/validation.md):
 *   C1  mass normalisation on real snapshots: a settled pile's grains on an independent grid, and the
 *       scene's own time-averaged profile (its grid must hold every grain's kernel support, also for a
 *       kernel of width c = 1 d: the grid starts one kernel support below the floor).
 *   C2  exact stress identity on real snapshots (settled cohesionless and cohesive piles, a flowing incline):
 *       the pair route (forces of one recorded step, sim_record_pairs) equals the net-force route
 *       (cg_add_net_forces), and d sigma^c_az/dz = -(1/A) sum_i F_ia W(z - z_i) on a fine grid, the
 *       right-hand side from an independent kernel.
 *   C3  static piles at theta = 0, N_c = 0 and N_c = 100: sigma_zz = g m_above within 1% and
 *       |sigma_xz|, |sigma_yz| < 0.01 sigma_zz for z more than 2c from the base top and the free surface.
 *   C5  base traction: a pile's base carries its weight (bz = 1 within 1%); a steady incline's time-averaged
 *       bz = 1 within 1% and bx = 1 within the steady tolerance.
 *   C4-type  steady cohesionless incline: sigma_zz = cos(theta) m_above and tau_xz = sin(theta) m_above within
 *       3% in the bulk (3 d from the base top and the surface), with the incline's flags (h_c = 0, no plug).
 *   ramp  a thin pile ramped in 2 deg steps: flow starts between 15 and 35 deg, base stresses from the pile
 *       weight (base_tau/base_sigma = tan theta_start), measured static-hold stresses near the weight, and
 *       H_pile = grain volume / (0.6 A).
 *   ramp-flow  the same pile prepared by stopping a flow (--prepare flow): the stage sequence FLOW, LOWER,
 *       HOLD read from the sample series (theta_stop < theta-flow, at rest there, theta_start > theta_stop),
 *       ke_flow; a flow that cannot be stopped before theta would go below 0 (stop_failed = 1); t-max while
 *       lowering.
 *   flags  a strongly cohesive incline (N_c = 200, k_n = 2e5, Q = 8.7, theta = 29 deg): arrested or a plug,
 *       and every summary key coherent with the others; the layer does not flow.
 *
 * Test-sized parameters (stated per case; reasons in docs/validation.md): box 5 x 5 d, H = 4-7 d, k_n = 2e4
 * where the check does not depend on the stiffness (static balances and exact identities; cohesionless flow,
 * ACCEPTANCE D7), dt = t_c/10 (stable: the bound is ~t_c/1.6 at Q = 8.7), short windows. The 6 d pile also
 * shows that the scene reports no z_surface for layers under ~6 d (fails; engine-bugs.md). Every case prints
 * its measured values and its wall and CPU time.
 * Deterministic: the scenes draw from their fixed seeds. Units: d, (d/g)^1/2, m g; g = 1. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cg.h"
#include "cg_fixture.h"
#include "harness.h"
#include "measure.h"
#include "params.h"
#include "scene.h"
#include "scene_flow.h"
#include "sim.h"
#include "util.h"

/* ---- running a scene ---------------------------------------------------------------------------------- */

struct run {
    struct flow *f;
    struct results res;
    struct cg_profile *prof; /* NULL when the scene produced none */
    double wall, cpu;        /* seconds for create + advance + results */
};

/* Run the scene of p to its end (no checkpoints, no wall deadline). Returns 0 or the failing status, with
 * the message printed. r->f stays alive for inspection; run_free releases it. */
static int run_scene(const struct params *p, struct run *r, const char *label)
{
    memset(r, 0, sizeof *r);
    double w0 = wall_seconds(), c0 = cpu_seconds();
    char *cause = NULL;
    int rc = 0;
    r->f = flow_create(p, &rc, &cause);
    if (!r->f) {
        printf("%s: flow_create failed (%d): %s\n", label, rc, cause ? cause : "?");
        free(cause);
        return rc ? rc : -1;
    }
    do rc = flow_advance(r->f, INFINITY, INFINITY);
    while (rc == 1);
    if (rc) {
        printf("%s: flow_advance failed (%d): %s\n", label, rc, r->f->s->error ? r->f->s->error : "?");
        return rc;
    }
    if ((rc = flow_results(r->f, &r->res, &r->prof, &cause))) {
        printf("%s: flow_results failed (%d): %s\n", label, rc, cause ? cause : "?");
        free(cause);
        return rc;
    }
    r->wall = wall_seconds() - w0;
    r->cpu = cpu_seconds() - c0;
    printf("%s: t = %.1f, %lld steps, %d + %d grains, wall %.2f s, cpu %.2f s\n", label, r->f->s->time,
           (long long)r->f->s->step, r->f->s->nm, r->f->s->n - r->f->s->nm, r->wall, r->cpu);
    return 0;
}

static void run_free(struct run *r)
{
    flow_destroy(r->f);
    cg_profile_destroy(r->prof);
    memset(r, 0, sizeof *r);
}

static double key(const struct run *r, const char *k) { return results_get(&r->res, k); }

/* Mass per area of the mobile grains (m/d^2). */
static double column_mass(const struct sim *s)
{
    double m = 0;
    for (int i = 0; i < s->nm; i++) m += s->m[i];
    return m / (s->Lx * s->Ly);
}

/* Free surface of a profile: measure_surface with the bulk window shrunk to 1 d at each end (the default
 * 3 d + 3 d leaves no node in a 6 d layer). NaN on failure. */
static double surface_of(const struct cg_profile *p, double base_top)
{
    struct measure_opts o;
    measure_opts_default(&o);
    o.z_base = base_top;
    o.excl_base = o.excl_surf = 1.0;
    struct measure_surface ms;
    if (measure_surface(p->nz, p->z, p->phi, NULL, &o, &ms, NULL) != MEASURE_OK) return NAN;
    return ms.z_s;
}

/* ---- C1 and C2 on the present state of a sim ------------------------------------------------------------ */

static void z_range(const struct sim *s, int all, double *lo, double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (int i = 0; i < (all ? s->n : s->nm); i++) *lo = fmin(*lo, s->z[i]), *hi = fmax(*hi, s->z[i]);
}

/* C1: sum_k rho_k dz = sum m / A for the mobile grains of s, on a grid of incommensurate spacing that covers
 * every support, for the Gaussian and the Lucy kernel. */
static void check_c1_snapshot(const struct sim *s, const char *label)
{
    const double A = s->Lx * s->Ly, dz = 0.0731, c = 0.5;
    double lo, hi;
    z_range(s, 0, &lo, &hi);
    double *vol = xmalloc((size_t)s->nm * sizeof *vol);
    const double vfac = M_PI / 6.0 * (1.0 + s->p.polydispersity * s->p.polydispersity);
    for (int i = 0; i < s->nm; i++) vol[i] = s->m[i] * vfac;
    for (int kk = 0; kk < 2; kk++) {
        enum cg_kernel k = kk ? CG_LUCY : CG_GAUSS;
        double z0 = lo - 3 * c - 0.5;
        int nz = (int)ceil((hi + 3 * c + 0.5 - z0) / dz) + 1;
        struct cg *cg = make_cg(k, c, z0, dz, nz, A);
        CHECK(cg_add_grains(cg, (size_t)s->nm, s->z, s->m, vol, s->vx, s->vy, s->vz, 0) == CG_OK, "%s",
              cg_errmsg(cg));
        cg_end_snapshot(cg);
        struct cg_profile *p = cg_profile_create((size_t)nz);
        CHECK(cg_get_profile(cg, 0, p) == CG_OK, "%s", cg_errmsg(cg));
        double sum = 0;
        for (int j = 0; j < nz; j++) sum += p->rho[j] * dz;
        char what[128];
        snprintf(what, sizeof what, "C1 %s snapshot, %s: sum rho dz = sum m / A", label, kk ? "lucy" : "gauss");
        CHECK_REL(sum, column_mass(s), 1e-10, what);
        CHECK(cg_lost_fraction(cg) == 0, "%s: lost fraction %g", what, cg_lost_fraction(cg));
        cg_profile_destroy(p);
        cg_destroy(cg);
    }
    free(vol);
}

/* C1 on the scene's own averaged profile: every snapshot holds the same grains, so the average integrates to
 * the column mass, provided the scene's grid (z0 = 0) holds the supports of grains near the base. */
static void check_c1_scene(const struct run *r, const char *label)
{
    const struct cg_profile *p = r->prof;
    if (!p) {
        CHECK(0, "%s: no profile", label);
        return;
    }
    double dz = p->z[1] - p->z[0], sum = 0;
    for (size_t j = 0; j < p->nz; j++) sum += p->rho[j] * dz;
    char what[128];
    snprintf(what, sizeof what, "C1 %s scene profile (%ld snapshots): sum rho dz = sum m / A", label,
             p->snapshots);
    CHECK_REL(sum, column_mass(r->f->s), 1e-10, what);
}

static int any_nonzero(const double *a, int n)
{
    for (int k = 0; k < n; k++)
        if (a[k] != 0) return 1;
    return 0;
}

/* Independent cumulative of the truncated, renormalised Gaussian (REFERENCE 9.2). */
static double gauss_Phi(double u, double c)
{
    if (u <= -3 * c) return 0;
    if (u >= 3 * c) return 1;
    return 0.5 + 0.5 * erf(u / (sqrt(2.0) * c)) / erf(3.0 / sqrt(2.0));
}

/* C2 on the state of s one step further: the forces of that step are recorded pair by pair. Checks
 *  (a) the record is the force field: its pair sums equal the net contact forces s->f (to rounding);
 *  (b) pair route == net-force route for sigma^c_xz, _yz, _zz on a 0.05 d grid (2e-12 of the maximum);
 *  (c) d sigma^c_az/dz (5-point, dz = 1e-3) == -(1/A) sum_i F_ia W_k(z_i) to 1e-8 of the maximum, W_k the
 *      cell average of an independent Gaussian; nodes within 3 dz of a truncation jump (z_i +- 3c) skipped.
 * Advances s by one step. */
static void check_c2_snapshot(struct sim *s, const char *label)
{
    sim_record_pairs(s, 1);
    int rc = sim_run(s, 1);
    sim_record_pairs(s, 0);
    CHECK(rc == 0 && s->nrec > 0, "%s: one recorded step (rc %d, %lld pairs)", label, rc, (long long)s->nrec);
    if (rc || s->nrec == 0) return;
    const size_t np = (size_t)s->nrec, n = (size_t)s->n;
    const double A = s->Lx * s->Ly, c = 0.5;
    double *zi = xmalloc(np * sizeof *zi), *zj = xmalloc(np * sizeof *zj);
    double *F = xcalloc(3 * n, sizeof *F), *Fsum = xcalloc(3 * n, sizeof *Fsum);
    double fbig = 0, dzerr = 0;
    int64_t nbase = 0;
    for (size_t k = 0; k < np; k++) {
        int i = s->rec_i[k], j = s->rec_j[k];
        zi[k] = s->z[i], zj[k] = s->z[j];
        dzerr = fmax(dzerr, fabs((zi[k] - zj[k]) - s->rec_dz[k]));
        nbase += j >= s->nm;
        for (int a = 0; a < 3; a++) {
            Fsum[3 * i + a] += s->rec_f[3 * k + a];
            Fsum[3 * j + a] -= s->rec_f[3 * k + a];
        }
    }
    double ferr = 0;
    for (size_t i = 0; i < n; i++) {
        F[3 * i] = s->fx[i], F[3 * i + 1] = s->fy[i], F[3 * i + 2] = s->fz[i];
        for (int a = 0; a < 3; a++) {
            fbig = fmax(fbig, fabs(F[3 * i + a]));
            ferr = fmax(ferr, fabs(F[3 * i + a] - Fsum[3 * i + a]));
        }
    }
    printf("%s: %zu contact pairs (%lld with the base), max |F_i| = %.4g\n", label, np, (long long)nbase, fbig);
    CHECK(dzerr == 0, "%s: recorded z_i - z_j differs from the heights by %g", label, dzerr);
    CHECK(nbase > 0, "%s: no pair with a base grain recorded", label);
    CHECK(ferr <= 1e-12 * fbig, "%s: recorded pair sums differ from the net forces by %g (max %g)", label, ferr,
          fbig);

    double lo, hi;
    z_range(s, 1, &lo, &hi);
    /* (b) both routes on a 0.05 d grid */
    {
        double dz = 0.05, z0 = lo - 3 * c - 0.5;
        int nz = (int)ceil((hi + 3 * c + 0.5 - z0) / dz) + 1;
        struct cg *pa = make_cg(CG_GAUSS, c, z0, dz, nz, A), *pb = make_cg(CG_GAUSS, c, z0, dz, nz, A);
        CHECK(cg_add_contacts(pa, np, zi, zj, s->rec_f) == CG_OK, "%s", cg_errmsg(pa));
        CHECK(cg_add_net_forces(pb, n, s->z, F) == CG_OK, "%s", cg_errmsg(pb));
        cg_end_snapshot(pa);
        cg_end_snapshot(pb);
        struct cg_profile *qa = cg_profile_create((size_t)nz), *qb = cg_profile_create((size_t)nz);
        CHECK(cg_get_profile(pa, 0, qa) == CG_OK && cg_get_profile(pb, 0, qb) == CG_OK, "profiles");
        const char *nm[3] = {"xz", "yz", "zz"};
        for (int a = 0; a < 3; a++) {
            const double *sa = a == 0 ? qa->sxz_c : a == 1 ? qa->syz_c : qa->szz_c;
            const double *sb = a == 0 ? qb->sxz_c : a == 1 ? qb->syz_c : qb->szz_c;
            double mx = 0, er = 0;
            for (int k = 0; k < nz; k++) mx = fmax(mx, fabs(sa[k])), er = fmax(er, fabs(sa[k] - sb[k]));
            printf("     C2 %s sigma^c_%s: pair vs net-force route max diff %.3g (max |sigma| %.4g, rel %.2e)\n",
                   label, nm[a], er, mx, mx > 0 ? er / mx : 0);
            CHECK(er <= 2e-12 * fmax(mx, 1e-300), "C2 %s sigma^c_%s: routes differ by %g of max %g", label, nm[a],
                  er, mx);
        }
        CHECK(any_nonzero(qa->szz_c, nz), "%s: sigma^c_zz is zero everywhere", label);
        cg_profile_destroy(qa);
        cg_profile_destroy(qb);
        cg_destroy(pa);
        cg_destroy(pb);
    }
    /* (c) the derivative identity on a fine grid, pair route against independent net-force weights */
    {
        const double dz = 1e-3, z0 = lo - 3 * c - 0.01;
        const int nz = (int)ceil((hi + 3 * c + 0.01 - z0) / dz) + 1;
        struct cg *pa = make_cg(CG_GAUSS, c, z0, dz, nz, A);
        CHECK(cg_add_contacts(pa, np, zi, zj, s->rec_f) == CG_OK, "%s", cg_errmsg(pa));
        cg_end_snapshot(pa);
        struct cg_profile *qa = cg_profile_create((size_t)nz);
        CHECK(cg_get_profile(pa, 0, qa) == CG_OK, "profile");
        double *rhs = xcalloc(3 * (size_t)nz, sizeof *rhs);
        unsigned char *skip = xcalloc((size_t)nz, 1);
        for (size_t i = 0; i < n; i++) {
            const double zc = s->z[i];
            int k0 = (int)floor((zc - 3 * c - z0) / dz) - 4, k1 = (int)ceil((zc + 3 * c - z0) / dz) + 4;
            if (k0 < 0) k0 = 0;
            if (k1 > nz - 1) k1 = nz - 1;
            for (int k = k0; k <= k1; k++) {
                const double zk = z0 + k * dz;
                double W = (gauss_Phi(zk + 0.5 * dz - zc, c) - gauss_Phi(zk - 0.5 * dz - zc, c)) / dz;
                for (int a = 0; a < 3; a++) rhs[3 * k + a] -= F[3 * i + a] * W / A;
                if (fabs(fabs(zk - zc) - 3 * c) < 3 * dz) skip[k] = 1;
            }
        }
        const double *sg[3] = {qa->sxz_c, qa->syz_c, qa->szz_c};
        const char *nm[3] = {"xz", "yz", "zz"};
        /* the error scale is the largest component: the rounding error of the pair sums is set by the contact
         * forces, whose x and y parts nearly cancel grain by grain in a static pile */
        double mx = 0;
        for (int k = 2; k < nz - 2; k++)
            for (int a = 0; a < 3; a++) mx = fmax(mx, fabs(rhs[3 * k + a]));
        for (int a = 0; a < 3; a++) {
            double er = 0;
            int used = 0;
            for (int k = 2; k < nz - 2; k++) {
                if (skip[k]) continue;
                double d = (-sg[a][k + 2] + 8 * sg[a][k + 1] - 8 * sg[a][k - 1] + sg[a][k - 2]) / (12 * dz);
                er = fmax(er, fabs(d - rhs[3 * k + a]));
                used++;
            }
            printf("     C2 %s d sigma^c_%s/dz vs -(1/A) sum F W: max diff %.3g, scale %.4g, rel %.2e (%d of %d nodes)\n",
                   label, nm[a], er, mx, mx > 0 ? er / mx : 0, used, nz - 4);
            CHECK(mx > 0 && er <= 1e-8 * mx && used > nz / 2, "C2 %s %s: derivative identity off by %g of %g", label,
                  nm[a], er, mx);
        }
        free(rhs);
        free(skip);
        cg_profile_destroy(qa);
        cg_destroy(pa);
    }
    free(zi);
    free(zj);
    free(F);
    free(Fsum);
}

/* ---- profile comparisons ------------------------------------------------------------------------------- */

struct window_err {
    int nodes;
    double zz, xz, yz; /* max |sigma_zz / (cos m_above) - 1|, max |tau - sin m_above| / (sin m_above) (or
                        * |tau| / sigma_zz at theta = 0), max |sigma_yz| / sigma_zz */
};

/* Compare the profile with the weight of the material above over lo <= z <= hi, at inclination theta (deg). */
static struct window_err weight_balance(const struct cg_profile *q, double theta, double lo, double hi)
{
    struct window_err e = {0, 0, 0, 0};
    const double t = theta * M_PI / 180.0, cs = cos(t), sn = sin(t);
    for (size_t k = 0; k < q->nz; k++) {
        if (q->z[k] < lo || q->z[k] > hi) continue;
        e.nodes++;
        e.zz = fmax(e.zz, fabs(q->szz[k] / (cs * q->m_above[k]) - 1));
        e.xz = fmax(e.xz, sn > 0 ? fabs(q->tau[k] / (sn * q->m_above[k]) - 1) : fabs(q->tau[k]) / q->szz[k]);
        e.yz = fmax(e.yz, fabs(q->syz[k]) / q->szz[k]);
    }
    return e;
}

/* Mean (max when want_max) of column col (2 KE per grain, 3 bx, 4 bz; scene_flow.h) of the scene's time
 * series over its last n samples. */
static double ts_stat(const struct flow *f, int col, int64_t n, int want_max)
{
    double s = 0, mx = -INFINITY;
    if (n > f->nts) n = f->nts;
    for (int64_t k = f->nts - n; k < f->nts; k++) {
        s += f->ts[FLOW_TS_COLS * k + col];
        mx = fmax(mx, f->ts[FLOW_TS_COLS * k + col]);
    }
    return n > 0 ? (want_max ? mx : s / (double)n) : NAN;
}


/* Highest point of the frozen base (largest z + r), above which only mobile grains are found. */
static double highest_base_top(const struct sim *s)
{
    double top = 0;
    for (int i = s->nm; i < s->n; i++) top = fmax(top, s->z[i] + s->r[i]);
    return top;
}

/* ---- C3, C5 (and C1, C2 on its snapshots): static piles ------------------------------------------------ */

static void test_pile(double Nc, double Q, double t_max, const char *label)
{
    struct params p;
    params_defaults(&p, SCENE_PILE);
    p.Lx = p.Ly = 5, p.H = 6, p.kn = 2e4, p.dt_factor = 10, p.Nc = Nc, p.Q = Q, p.t_max = t_max, p.t_avg = 5;
    printf("--- %s: pile Lx = Ly = %g, H = %g, N_c = %g, k_n = %g, Q = %g, dt = t_c/%g, t-avg %g\n", label, p.Lx,
           p.H, p.Nc, p.kn, p.Q, p.dt_factor, p.t_avg);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the pile scene did not run", label);
        run_free(&r);
        return;
    }
    struct sim *s = r.f->s;
    /* settled: KE per grain < 1e-8 for 4 samples (the scene's rule); averaging then goes on for t-avg, in which
     * the contact network still rattles a little */
    const long ns = cg_snapshots(r.f->cg);
    const double ke_max = ts_stat(r.f, 2, ns, 1);
    printf("%s: settled %g at t = %.1f, KE per grain over the %ld averaging samples <= %.3g m g d\n", label,
           key(&r, "settled"), s->time - p.t_avg, ns, ke_max);
    CHECK(key(&r, "settled") == 1 && key(&r, "timed_out") == 0, "%s: settled %g timed_out %g", label,
          key(&r, "settled"), key(&r, "timed_out"));
    CHECK(ns >= 10 && ke_max < 1e-7, "C3 %s: KE per grain up to %g over %ld averaging samples (settled below 1e-8)",
          label, ke_max, ns);

    /* C1 */
    check_c1_scene(&r, label);
    CHECK(cg_lost_fraction(r.f->cg) == 0, "C1 %s: the scene's grid loses mass fraction %g below z = 0", label,
          cg_lost_fraction(r.f->cg));
    check_c1_snapshot(s, label);

    /* C3 */
    const double base = key(&r, "base_top"), c = p.cg_width;
    double zs = key(&r, "z_surface"), zs_own = r.prof ? surface_of(r.prof, base) : NAN;
    printf("%s: base top %.4f, z_surface (scene) %.4f, z_s (1 d bulk window) %.4f, phi_bulk %.4f\n", label, base,
           zs, zs_own, key(&r, "phi_bulk"));
    /* measure_surface needs a node in [base + 3, z_s - 3]: a 6 d layer has none, so the scene reports NaN
     * (engine-bugs.md, thin layers). */
    CHECK(isfinite(zs) && isfinite(key(&r, "phi_bulk")), "%s: the pile scene reports z_surface %g, phi_bulk %g for a "
          "%.1f d thick layer (measure_surface: empty bulk window)", label, zs, key(&r, "phi_bulk"), zs_own - base);
    if (!isfinite(zs)) zs = zs_own;
    CHECK(isfinite(zs) && r.prof, "%s: no free surface", label);
    if (isfinite(zs) && r.prof) {
        /* the identity holds above the base grains: the window starts 2c above the highest one (base_top is
         * the mean height of the base surface, lower than its highest grain) */
        const double top = key(&r, "base_peak");
        CHECK(top == highest_base_top(s) && top > base, "%s: base_peak %g = highest base grain top %g > base_top %g",
              label, top, highest_base_top(s), base);
        struct window_err e = weight_balance(r.prof, 0, top + 2 * c, zs - 2 * c);
        printf("%s: C3 over z in [%.2f, %.2f] (%d nodes): max |sigma_zz/m_above - 1| = %.2e, max |sigma_xz|/sigma_zz "
               "= %.2e, max |sigma_yz|/sigma_zz = %.2e\n",
               label, top + 2 * c, zs - 2 * c, e.nodes, e.zz, e.xz, e.yz);
        CHECK(e.nodes >= 10, "C3 %s: %d nodes in the window", label, e.nodes);
        CHECK(e.zz <= 0.01, "C3 %s: sigma_zz = g m_above off by %.3g (tolerance 1%%)", label, e.zz);
        CHECK(e.xz < 0.01, "C3 %s: |sigma_xz| / sigma_zz = %.3g (tolerance 0.01)", label, e.xz);
        CHECK(e.yz < 0.01, "C3 %s: |sigma_yz| / sigma_zz = %.3g (tolerance 0.01)", label, e.yz);
    }

    /* C5: over the averaging samples, and at the final state */
    double bz = ts_stat(r.f, 4, ns, 0), bx = ts_stat(r.f, 3, ns, 0), Fz = 0;
    for (int i = s->nm; i < s->n; i++) Fz += s->fz[i];
    char what[128];
    snprintf(what, sizeof what, "C5 %s: base traction bz over %ld averaging samples", label, ns);
    CHECK_REL(bz, 1.0, 0.01, what);
    CHECK(fabs(bx) < 0.01, "C5 %s: base traction bx = %g at theta = 0", label, bx);
    snprintf(what, sizeof what, "C5 %s: -sum F_z(base) / (M g) at the final state", label);
    CHECK_REL(-Fz / (column_mass(s) * s->Lx * s->Ly), 1.0, 0.01, what);

    /* C2 on the settled contact network */
    check_c2_snapshot(s, label);
    run_free(&r);
}

/* ---- steady cohesionless incline: C4-type balance, C5, flags, C2 on a flowing snapshot ------------------- */

static void test_incline_steady(void)
{
    const char *label = "incline-26";
    struct params p;
    params_defaults(&p, SCENE_INCLINE);
    p.Lx = p.Ly = 5, p.H = 7, p.theta = 26, p.kn = 2e4, p.dt_factor = 10, p.t_collapse = 0;
    p.window = 20, p.steady_tol = 0.2, p.t_avg = 100, p.t_max = 500, p.sample_every = 0.02;
    printf("--- %s: incline Lx = Ly = %g, H = %g, theta = %g, N_c = 0, k_n = %g, dt = t_c/%g, window %g, "
           "steady-tol %g, t-avg %g, sample-every %g\n",
           label, p.Lx, p.H, p.theta, p.kn, p.dt_factor, p.window, p.steady_tol, p.t_avg, p.sample_every);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the incline scene did not run", label);
        run_free(&r);
        return;
    }
    printf("%s: steady %g arrested %g timed_out %g windows %g v_s %.4f h_c %g has_plug %g phi_bulk %.4f z_surface "
           "%.4f bagnold_r2 %.5f base_balance_x %.5f base_balance_z %.5f\n",
           label, key(&r, "steady"), key(&r, "arrested"), key(&r, "timed_out"), key(&r, "windows"), key(&r, "v_s"),
           key(&r, "h_c"), key(&r, "has_plug"), key(&r, "phi_bulk"), key(&r, "z_surface"), key(&r, "bagnold_r2"),
           key(&r, "base_balance_x"), key(&r, "base_balance_z"));
    CHECK(key(&r, "steady") == 1 && key(&r, "arrested") == 0 && key(&r, "timed_out") == 0,
          "%s: steady %g arrested %g timed_out %g: no steady flow within t-max %g", label, key(&r, "steady"),
          key(&r, "arrested"), key(&r, "timed_out"), p.t_max);
    /* flags of a cohesionless flow at moderate theta */
    CHECK(key(&r, "h_c") == 0 && key(&r, "has_plug") == 0, "%s: h_c %g has_plug %g (cohesionless: no plug)", label,
          key(&r, "h_c"), key(&r, "has_plug"));
    CHECK(isnan(key(&r, "yield_z")) && isnan(key(&r, "yield_tau")) && isnan(key(&r, "yield_sigma")),
          "%s: yield point reported without a plug", label);
    CHECK(key(&r, "v_s") > 0.1, "%s: v_s = %g: the layer does not flow", label, key(&r, "v_s"));

    /* C4-type balance in the bulk */
    const double base = key(&r, "base_top"), zs = key(&r, "z_surface");
    CHECK(isfinite(zs) && r.prof, "%s: no free surface", label);
    if (isfinite(zs) && r.prof) {
        struct window_err e = weight_balance(r.prof, p.theta, base + 3, zs - 3);
        printf("%s: balance over z in [%.2f, %.2f] (%d nodes, %ld snapshots): max |sigma_zz/(cos m_above) - 1| = "
               "%.2e, max |tau_xz/(sin m_above) - 1| = %.2e, max |sigma_yz|/sigma_zz = %.2e\n",
               label, base + 3, zs - 3, e.nodes, r.prof->snapshots, e.zz, e.xz, e.yz);
        CHECK(e.nodes >= 5, "%s: %d bulk nodes", label, e.nodes);
        CHECK(e.zz <= 0.03, "C4 %s: sigma_zz = cos(theta) m_above off by %.3g (tolerance 3%%)", label, e.zz);
        CHECK(e.xz <= 0.03, "C4 %s: tau_xz = sin(theta) m_above off by %.3g (tolerance 3%%)", label, e.xz);
        CHECK(e.yz <= 0.03, "C4 %s: |sigma_yz| / sigma_zz = %.3g", label, e.yz);
    }
    /* C5 */
    CHECK_REL(key(&r, "base_balance_z"), 1.0, 0.01, "C5 incline-26: time-averaged bz");
    CHECK_REL(key(&r, "base_balance_x"), 1.0, p.steady_tol, "C5 incline-26: time-averaged bx (steady-tol)");

    /* C1 and C2 on the flowing state */
    check_c1_scene(&r, label);
    check_c1_snapshot(r.f->s, label);
    check_c2_snapshot(r.f->s, label);
    run_free(&r);
}

/* ---- ramp ---------------------------------------------------------------------------------------------- */

/* The ramp test pile: 5 x 5 d, H = 4, cohesionless, soft (k_n 2e4, dt = t_c/10), 2 deg steps from 15 deg. */
static struct params ramp_test_params(void)
{
    struct params p;
    params_defaults(&p, SCENE_RAMP);
    p.Lx = p.Ly = 5, p.H = 4, p.theta = 15, p.dtheta = 2, p.t_step = 5, p.kn = 2e4, p.dt_factor = 10;
    p.t_max = 300;
    return p;
}

/* The ramp on the test pile; its start angle and end time go to *th0 and *t0 (NaN when it did not run), the
 * reference of test_ramp_fast. */
static void test_ramp(double *th0, double *t0)
{
    const char *label = "ramp";
    const struct params p = ramp_test_params();
    *th0 = *t0 = NAN;
    printf("--- %s: ramp Lx = Ly = %g, H = %g, N_c = 0, k_n = %g, theta from %g in steps of %g, t-step %g\n", label,
           p.Lx, p.H, p.kn, p.theta, p.dtheta, p.t_step);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the ramp scene did not run", label);
        run_free(&r);
        return;
    }
    const struct sim *s = r.f->s;
    const double th = key(&r, "theta_start"), t = th * M_PI / 180.0, t1 = (th - p.dtheta) * M_PI / 180.0;
    const double A = s->Lx * s->Ly, M = column_mass(s) * A;
    const double sig = key(&r, "base_sigma"), tau = key(&r, "base_tau");
    const double sigm = key(&r, "base_sigma_measured"), taum = key(&r, "base_tau_measured");
    printf("%s: flow_started %g settled %g timed_out %g theta_start %g base_sigma %.5f base_tau %.5f measured "
           "(at %g deg) %.5f %.5f, weight there %.5f %.5f, H_pile %.5f\n",
           label, key(&r, "flow_started"), key(&r, "settled"), key(&r, "timed_out"), th, sig, tau, th - p.dtheta,
           sigm, taum, M * cos(t1) / A, M * sin(t1) / A, key(&r, "H_pile"));
    CHECK(key(&r, "flow_started") == 1 && key(&r, "settled") == 1 && key(&r, "timed_out") == 0,
          "%s: flow_started %g settled %g timed_out %g", label, key(&r, "flow_started"), key(&r, "settled"),
          key(&r, "timed_out"));
    CHECK(th >= 15 && th <= 35, "%s: theta_start = %g outside [15, 35]", label, th);
    CHECK(key(&r, "theta_end") == th, "%s: theta_end %g is not theta_start %g", label, key(&r, "theta_end"), th);
    CHECK(fabs(remainder(th - p.theta, p.dtheta)) < 1e-9, "%s: theta_start %g is not on the ramp's grid", label,
          th);
    CHECK_REL(tau / sig, tan(t), 1e-12, "ramp: base_tau / base_sigma = tan(theta_start)");
    CHECK_REL(sig, M * cos(t) / A, 1e-12, "ramp: base_sigma = M g cos(theta_start) / A");
    /* the static hold before the start: the base carries the pile's weight (sampled every 0.5, so a few %) */
    CHECK_REL(sigm, M * cos(t1) / A, 0.05, "ramp: measured base_sigma at the last static angle = weight");
    CHECK_REL(taum, M * sin(t1) / A, 0.05, "ramp: measured base_tau at the last static angle = weight");
    /* H_pile: "pile height" = grain volume / (phi0 A), as the parameter H (params: "grain volume / (phi_0 Lx
     * Ly)"); the grains' volume from their radii. */
    double V = 0;
    for (int i = 0; i < s->nm; i++) V += 4.0 / 3.0 * M_PI * s->r[i] * s->r[i] * s->r[i];
    CHECK_REL(key(&r, "H_pile"), V / (0.6 * A), 1e-9, "ramp: H_pile = grain volume / (0.6 A)");
    *th0 = th, *t0 = key(&r, "sim_time");
    run_free(&r);
}

/* ---- the quick climb (--theta-fast) --------------------------------------------------------------------- */

/* test_ramp's pile (its plain ramp started at th0 and ended at t0), with theta-fast: (a) at 19 deg, below its start angle: the flow starts above theta-fast,
 * on the ramp's grid (at 33 deg against 31 without: the quick climb leaves the pile less crept, a history
 * effect); (b) at 60 deg, above it: the flow starts during the quick climb, much sooner than without it (holds
 * of t-step/10 instead of at least t-step), and is no yield point: flow_started = 1, flow_started_fast = 1,
 * theta_start and the base stresses NaN. */
static void test_ramp_fast(double th0, double t0)
{
    const struct params p = ramp_test_params();
    struct run below, above;
    struct params pb = p, pa = p;
    pb.theta_fast = 19, pa.theta_fast = 60;
    const int fail_b = run_scene(&pb, &below, "ramp-fast-19"), fail_a = run_scene(&pa, &above, "ramp-fast-60");
    if (fail_b || fail_a) {
        CHECK(0, "ramp-fast: a ramp did not run");
        run_free(&below);
        run_free(&above);
        return;
    }
    const double th = key(&below, "theta_start"), t1 = key(&below, "sim_time");
    printf("ramp-fast: without: theta_start %g at t = %g; theta-fast 19: theta_start %g (fast %g) at t = %g; "
           "theta-fast 60: flow_started %g fast %g theta_start %g base_sigma %g\n",
           th0, t0, th, key(&below, "flow_started_fast"), t1, key(&above, "flow_started"),
           key(&above, "flow_started_fast"), key(&above, "theta_start"), key(&above, "base_sigma"));
    CHECK(th0 > 19, "ramp-fast set-up: the plain ramp starts at %g, not above 19 deg", th0);
    CHECK(key(&below, "flow_started") == 1 && key(&below, "flow_started_fast") == 0 && th >= 19 &&
              fabs(remainder(th - p.theta, p.dtheta)) < 1e-9,
          "ramp-fast 19: flow_started %g fast %g theta_start %g", key(&below, "flow_started"),
          key(&below, "flow_started_fast"), th);
    /* the quick climb's holds are t-step/10: the pile of (b) reaches the plain ramp's start angle th0 sooner by
     * at least 0.9 t-step per step above the first (it may flow a little earlier or later, not 30 units) */
    const double t2 = key(&above, "sim_time"), bound = t0 - 0.9 * p.t_step * ((th0 - p.theta) / p.dtheta - 1);
    CHECK(t2 < bound, "ramp-fast 60: flowed at t = %g, not before %g (the plain ramp: %g)", t2, bound, t0);
    CHECK(key(&above, "flow_started") == 1 && key(&above, "flow_started_fast") == 1 &&
              isnan(key(&above, "theta_start")) && isnan(key(&above, "base_sigma")) &&
              isnan(key(&above, "base_tau_measured")),
          "ramp-fast 60: flow_started %g fast %g theta_start %g base_sigma %g", key(&above, "flow_started"),
          key(&above, "flow_started_fast"), key(&above, "theta_start"), key(&above, "base_sigma"));
    /* (c) the plain ramp cut at t-max = 40, before its start angle: no flow, and theta_end is the last angle
     * held, on the grid, above the settling angle and below the plain ramp's start */
    struct params pc = p;
    pc.t_max = 40;
    struct run cut;
    if (run_scene(&pc, &cut, "ramp-cut")) {
        CHECK(0, "ramp-cut: the ramp did not run");
    } else {
        const double te = key(&cut, "theta_end");
        printf("ramp-cut: flow_started %g timed_out %g theta_end %g\n", key(&cut, "flow_started"),
               key(&cut, "timed_out"), te);
        CHECK(key(&cut, "flow_started") == 0 && key(&cut, "timed_out") == 1 && te > p.theta && te < th0 &&
                  fabs(remainder(te - p.theta, p.dtheta)) < 1e-9,
              "ramp-cut: flow_started %g timed_out %g theta_end %g (plain start %g)", key(&cut, "flow_started"),
              key(&cut, "timed_out"), te, th0);
        run_free(&cut);
    }
    run_free(&below);
    run_free(&above);
}

/* ---- ramp prepared by stopping a flow (--prepare flow) ------------------------------------------------ */

static const char *text_key(const struct run *r, const char *k)
{
    for (int i = 0; i < r->res.n; i++)
        if (r->res.kv[i].is_text && strcmp(r->res.kv[i].key, k) == 0) return r->res.kv[i].text;
    return "";
}

/* Flow-prepared ramp on the test pile of test_ramp: FLOW at theta-flow = 36 deg for t-flow = 20, LOWER by
 * 2 deg every t-step = 5 until at rest (KE per grain < 1e-3 ke-threshold for 4 samples), then the HOLD ramp
 * up by 2 deg. Checked from the scene's own sample series (t, theta, KE), not from its flags alone:
 *   - theta = theta-flow for every sample of the first t-flow; ke_flow = the mean KE per grain of the samples
 *     of its second half (recomputed, 1e-12), above ke-threshold (the pile flowed);
 *   - then theta falls in steps of exactly dtheta-down, each held t-step (all but the last), to its minimum
 *     theta_stop < theta-flow, where the last 4 samples are at rest; then rises in steps of dtheta only, to
 *     theta_start > theta_stop, on the grid theta_stop + k dtheta;
 *   - flags: settled = 1 (came to rest), flow_started = 1, stop_failed = 0, timed_out = 0, prepare "flow";
 *     base_tau / base_sigma = tan(theta_start). */
static void test_ramp_flow(void)
{
    const char *label = "ramp-flow";
    struct params p;
    params_defaults(&p, SCENE_RAMP);
    p.Lx = p.Ly = 5, p.H = 4, p.dtheta = 2, p.t_step = 5, p.kn = 2e4, p.dt_factor = 10, p.t_max = 400;
    p.prepare = PREPARE_FLOW, p.theta_flow = 36, p.t_flow = 20, p.dtheta_down = 2;
    printf("--- %s: ramp Lx = Ly = %g, H = %g, N_c = 0, flow at %g for %g, lowered by %g every %g, up by %g\n",
           label, p.Lx, p.H, p.theta_flow, p.t_flow, p.dtheta_down, p.t_step, p.dtheta);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the scene did not run", label);
        run_free(&r);
        return;
    }
    const struct flow *f = r.f;
    const double ts = f->st.n_sample * f->s->dt; /* time between samples */
    const int64_t nflow = llround(p.t_flow / ts), nstep = llround(p.t_step / ts), n = f->nts;
    const double *T = f->ts;
#define TH(k) T[FLOW_TS_COLS * (k) + 1]
#define KE(k) T[FLOW_TS_COLS * (k) + 2]
    const double th_stop = key(&r, "theta_stop"), th_start = key(&r, "theta_start");
    printf("%s: theta_stop %g theta_start %g ke_flow %g settled %g flow_started %g stop_failed %g timed_out %g "
           "prepare %s, %lld samples\n",
           label, th_stop, th_start, key(&r, "ke_flow"), key(&r, "settled"), key(&r, "flow_started"),
           key(&r, "stop_failed"), key(&r, "timed_out"), text_key(&r, "prepare"), (long long)n);
    CHECK(key(&r, "settled") == 1 && key(&r, "flow_started") == 1 && key(&r, "stop_failed") == 0 &&
              key(&r, "timed_out") == 0,
          "%s: settled %g flow_started %g stop_failed %g timed_out %g", label, key(&r, "settled"),
          key(&r, "flow_started"), key(&r, "stop_failed"), key(&r, "timed_out"));
    CHECK(strcmp(text_key(&r, "prepare"), "flow") == 0, "%s: prepare = '%s'", label, text_key(&r, "prepare"));
    /* FLOW */
    int64_t bad = -1;
    for (int64_t k = 0; k < nflow && k < n && bad < 0; k++)
        if (TH(k) != p.theta_flow) bad = k;
    CHECK(n > nflow && bad < 0, "%s: theta = theta-flow for the first %lld samples (first off: %lld)", label,
          (long long)nflow, (long long)bad);
    double ke_sum = 0;
    int64_t ke_n = 0;
    for (int64_t k = nflow / 2; k < nflow && k < n; k++) ke_sum += KE(k), ke_n++;
    CHECK_REL(key(&r, "ke_flow"), ke_sum / (double)ke_n, 1e-12, "ramp-flow: ke_flow = mean KE, FLOW's 2nd half");
    CHECK(key(&r, "ke_flow") > p.ke_threshold, "%s: ke_flow %g <= ke-threshold %g: the pile did not flow", label,
          key(&r, "ke_flow"), p.ke_threshold);
    /* LOWER: steps down, each held nstep samples, to the minimum */
    int64_t k = nflow, kmin = nflow, down = 0, held_bad = 0, last_change = nflow;
    while (k + 1 < n && TH(k + 1) <= TH(k)) {
        if (TH(k + 1) < TH(k)) {
            if (fabs(TH(k) - TH(k + 1) - p.dtheta_down) > 1e-9) held_bad++;
            if (k + 1 - last_change != nstep) held_bad++;
            last_change = k + 1, down++;
        }
        k++;
    }
    kmin = k;
    CHECK(down >= 1 && held_bad == 0, "%s: %lld lowering steps, %lld not of dtheta-down %g held t-step", label,
          (long long)down, (long long)held_bad, p.dtheta_down);
    CHECK(TH(kmin) == th_stop && th_stop < p.theta_flow,
          "%s: lowest theta %g = theta_stop %g < theta-flow %g", label, TH(kmin), th_stop, p.theta_flow);
    CHECK(kmin - last_change + 1 <= nstep, "%s: stopped within its hold (%lld samples)", label,
          (long long)(kmin - last_change + 1));
    int rest = kmin >= 3;
    for (int64_t j = kmin - 3; rest && j <= kmin; j++) rest = KE(j) < 1e-3 * p.ke_threshold;
    CHECK(rest, "%s: the 4 samples before the ramp up (KE %g ... %g) rest", label, KE(kmin - 3), KE(kmin));
    /* HOLD: only up, in steps of dtheta, to theta_start */
    int64_t up = 0, up_bad = 0;
    for (k = kmin; k + 1 < n; k++)
        if (TH(k + 1) != TH(k)) {
            if (fabs(TH(k + 1) - TH(k) - p.dtheta) > 1e-9) up_bad++;
            up++;
        }
    CHECK(up >= 1 && up_bad == 0 && TH(n - 1) == th_start, "%s: %lld steps up, %lld not +dtheta, last theta %g",
          label, (long long)up, (long long)up_bad, TH(n - 1));
    CHECK(th_start > th_stop && fabs(remainder(th_start - th_stop, p.dtheta)) < 1e-9,
          "%s: theta_start %g > theta_stop %g on the grid theta_stop + k dtheta", label, th_start, th_stop);
    const double t = th_start * M_PI / 180.0;
    CHECK_REL(key(&r, "base_tau") / key(&r, "base_sigma"), tan(t), 1e-12, "ramp-flow: base_tau / base_sigma");
#undef TH
#undef KE
    run_free(&r);
}

/* The lowered flow cannot stop: lowering steps of 10 deg held 0.5 from 36 deg reach 6 deg with the pile still
 * moving; the next step would go below 0, so the run ends (not timed out) with stop_failed = 1, settled = 0,
 * no start angle and no stop angle, theta never below 0. And the same run cut by t-max while lowering:
 * timed_out = 1, stop_failed = 0, settled = 0, left in ST_LOWER. */
static void test_ramp_flow_unstopped(void)
{
    const char *label = "ramp-flow-unstopped";
    struct params p;
    params_defaults(&p, SCENE_RAMP);
    p.Lx = p.Ly = 5, p.H = 4, p.kn = 2e4, p.dt_factor = 10, p.t_max = 100;
    p.prepare = PREPARE_FLOW, p.theta_flow = 36, p.t_flow = 5, p.dtheta_down = 10, p.t_step = 0.5;
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the scene did not run", label);
        run_free(&r);
        return;
    }
    double thmin = INFINITY;
    for (int64_t k = 0; k < r.f->nts; k++) thmin = fmin(thmin, r.f->ts[FLOW_TS_COLS * k + 1]);
    printf("%s: stop_failed %g settled %g timed_out %g flow_started %g theta_stop %g theta_start %g, lowest "
           "theta %g, t = %g\n",
           label, key(&r, "stop_failed"), key(&r, "settled"), key(&r, "timed_out"), key(&r, "flow_started"),
           key(&r, "theta_stop"), key(&r, "theta_start"), thmin, r.f->s->time);
    CHECK(key(&r, "stop_failed") == 1 && key(&r, "settled") == 0 && key(&r, "timed_out") == 0 &&
              key(&r, "flow_started") == 0 && r.f->st.stage == ST_DONE,
          "%s: stop_failed %g settled %g timed_out %g flow_started %g stage %lld", label, key(&r, "stop_failed"),
          key(&r, "settled"), key(&r, "timed_out"), key(&r, "flow_started"), (long long)r.f->st.stage);
    CHECK(isnan(key(&r, "theta_stop")) && isnan(key(&r, "theta_start")), "%s: theta_stop %g theta_start %g", label,
          key(&r, "theta_stop"), key(&r, "theta_start"));
    CHECK(fabs(thmin - 6) < 1e-9, "%s: lowest theta %g (want 6: 36 - 3 x 10)", label, thmin);
    run_free(&r);

    label = "ramp-flow-tmax";
    p.t_max = 6;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the scene did not run", label);
        run_free(&r);
        return;
    }
    CHECK(key(&r, "timed_out") == 1 && key(&r, "stop_failed") == 0 && key(&r, "settled") == 0 &&
              r.f->st.stage == ST_LOWER && isnan(key(&r, "theta_stop")),
          "%s: timed_out %g stop_failed %g settled %g stage %lld theta_stop %g", label, key(&r, "timed_out"),
          key(&r, "stop_failed"), key(&r, "settled"), (long long)r.f->st.stage, key(&r, "theta_stop"));
    run_free(&r);
}

/* ---- C1 with a wide kernel: the scene's grid must hold every support --------------------------------------- */

/* An incline's first window (t-collapse 0, window 2) with c = 1 d: the grid starts at z = 0 (cg_grid_now),
 * so the supports (3c = 3 d) of the lowest flowing grains (centres from ~1.5 d) leave it. */
static void test_c1_wide_kernel(void)
{
    const char *label = "incline-c1";
    struct params p;
    params_defaults(&p, SCENE_INCLINE);
    p.Lx = p.Ly = 5, p.H = 4, p.theta = 24, p.kn = 2e4, p.dt_factor = 10, p.t_collapse = 0, p.window = 2;
    p.t_max = 2.05, p.cg_width = 1.0;
    printf("--- %s: incline Lx = Ly = %g, H = %g, cg-width %g, one window of %g\n", label, p.Lx, p.H, p.cg_width,
           p.window);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the incline scene did not run", label);
        run_free(&r);
        return;
    }
    double zlo, zhi;
    z_range(r.f->s, 0, &zlo, &zhi);
    printf("%s: lowest flowing centre %.3f, grid from z = %.3f, lost mass fraction %.3g\n", label, zlo,
           r.prof ? r.prof->z[0] : NAN, cg_lost_fraction(r.f->cg_last));
    check_c1_scene(&r, label);
    CHECK(cg_lost_fraction(r.f->cg_last) == 0, "C1 %s: the scene's grid loses mass fraction %g (c = %g)", label,
          cg_lost_fraction(r.f->cg_last), p.cg_width);
    run_free(&r);
}

/* ---- flags of a strongly cohesive incline -------------------------------------------------------------- */

static int is01(double v) { return v == 0 || v == 1; }

static void test_incline_cohesive(void)
{
    const char *label = "incline-Nc200";
    struct params p;
    params_defaults(&p, SCENE_INCLINE);
    p.Lx = p.Ly = 5, p.H = 6, p.theta = 29, p.Nc = 200, p.kn = 2e5, p.Q = 8.7, p.dt_factor = 10;
    p.t_collapse = 0, p.window = 10, p.t_avg = 10, p.t_max = 100;
    printf("--- %s: incline Lx = Ly = %g, H = %g, theta = %g, N_c = %g, k_n = %g, Q = %g, dt = t_c/%g, "
           "t-collapse %g at %g, window %g, t-max %g\n",
           label, p.Lx, p.H, p.theta, p.Nc, p.kn, p.Q, p.dt_factor, p.t_collapse, p.theta0, p.window, p.t_max);
    struct run r;
    if (run_scene(&p, &r, label)) {
        CHECK(0, "%s: the incline scene did not run", label);
        run_free(&r);
        return;
    }
    const double steady = key(&r, "steady"), arr = key(&r, "arrested"), to = key(&r, "timed_out");
    const double hc = key(&r, "h_c"), plug = key(&r, "has_plug"), vs = key(&r, "v_s"), zs = key(&r, "z_surface");
    const double base = key(&r, "base_top"), yz = key(&r, "yield_z");
    printf("%s: steady %g arrested %g timed_out %g windows %g v_s %.5f h_c %.4f has_plug %g z_surface %.4f "
           "yield_z %.4f yield_tau %.4f yield_sigma %.4f base_balance_x %g Nc_eff %.4f, KE per grain %.3g\n",
           label, steady, arr, to, key(&r, "windows"), vs, hc, plug, zs, yz, key(&r, "yield_tau"),
           key(&r, "yield_sigma"), key(&r, "base_balance_x"), key(&r, "Nc_eff"),
           sim_kinetic_energy(r.f->s) / r.f->s->nm);
    CHECK(is01(steady) && is01(arr) && is01(to) && is01(plug), "%s: flags not 0/1: steady %g arrested %g "
          "timed_out %g has_plug %g", label, steady, arr, to, plug);
    CHECK(steady == 1 || to == 1, "%s: neither steady nor timed out", label);
    CHECK(arr == 1 || (isfinite(hc) && hc > 0), "%s: N_c = 200 at 29 deg: neither arrested nor a plug (h_c %g)",
          label, hc);
    if (arr == 1) {
        CHECK(steady == 1 && vs == 0 && plug == 1, "%s: arrested but steady %g v_s %g has_plug %g", label, steady,
              vs, plug);
        CHECK(isfinite(zs) && fabs(hc - (zs - base)) < 1e-12, "%s: arrested: h_c %g != z_surface - base_top %g",
              label, hc, zs - base);
        CHECK(isnan(yz), "%s: arrested with a yield point %g", label, yz);
        /* C5 for a pile at rest on the incline: the base carries the whole weight, both components (sampled
         * while the plug still rings, hence 5%) */
        CHECK_REL(key(&r, "base_balance_z"), 1.0, 0.05, "C5 incline-Nc200 (arrested): time-averaged bz");
        CHECK_REL(key(&r, "base_balance_x"), 1.0, 0.05, "C5 incline-Nc200 (arrested): time-averaged bx");
    } else if (plug == 1) {
        CHECK(hc >= 1.0 && isfinite(yz) && fabs(yz - (zs - hc)) < 1e-9,
              "%s: plug h_c %g (>= plug_hmin 1) and yield_z %g = z_surface - h_c %g", label, hc, yz, zs - hc);
        CHECK(isfinite(key(&r, "yield_tau")) && isfinite(key(&r, "yield_sigma")), "%s: yield stresses missing",
              label);
    } else {
        CHECK(hc == 0 && isnan(yz), "%s: no plug but h_c %g yield_z %g", label, hc, yz);
    }
    /* base balance: the mean over the averaging stage, so finite exactly when the run got there */
    CHECK((r.f->st.hold_n > 0) == (isfinite(key(&r, "base_balance_x")) && isfinite(key(&r, "base_balance_z"))) &&
              (r.f->st.hold_n > 0) == (steady == 1),
          "%s: base_balance_x %g with %lld averaging samples, steady %g", label, key(&r, "base_balance_x"),
          (long long)r.f->st.hold_n, steady);
    /* E2: N_c >= 200 at 29 deg does not flow: the surface moves at most by elastic ringing */
    CHECK(arr == 1 || fabs(vs) < 0.05, "%s: v_s = %g: the cohesive layer flows", label, vs);
    check_c2_snapshot(r.f->s, label); /* adhesive contacts on a slope */
    run_free(&r);
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    double w0 = wall_seconds(), c0 = cpu_seconds();
    test_pile(0, 8.7, 150, "pile-Nc0");
    test_pile(100, 1.0, 200, "pile-Nc100");
    double th0, t0;
    test_ramp(&th0, &t0);
    test_ramp_fast(th0, t0);
    test_ramp_flow();
    test_ramp_flow_unstopped();
    test_c1_wide_kernel();
    test_incline_cohesive();
    test_incline_steady();
    printf("test_flow: wall %.1f s, cpu %.1f s\n", wall_seconds() - w0, cpu_seconds() - c0);
    return test_report();
}
