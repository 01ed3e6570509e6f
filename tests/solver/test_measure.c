/* test_measure.c: profile measurements on synthetic profiles whose answers are known in closed form:
 * free surface and phi_bulk, Bagnold fit (exact, noisy, degenerate), plug and yield point (plug, no plug,
 * no shear), steadiness, and the whole chain cg -> measure_profile on a synthetic Bagnold pile.
 * Deterministic (fixed-seed xorshift). */
#include "cg.h"
#include "harness.h"
#include "measure.h"
#include "util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x2545f4914f6cdd1dull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

enum { N = 401 }; /* z = 0 .. 40 step 0.1 */
static double zg[N];

static void grid(void)
{
    for (int k = 0; k < N; k++) zg[k] = 0.1 * k;
}

static double bagnold(double A, double H, double zeta)
{
    double r = H - zeta;
    return A * (H * sqrt(H) - (r > 0 ? r * sqrt(r) : 0));
}

static void test_surface(void)
{
    struct measure_opts o;
    measure_opts_default(&o);
    o.z_base = 2.0;
    double phi[N], vx[N];
    const double zs_true = 30.37, w = 0.4;
    for (int k = 0; k < N; k++) {
        phi[k] = 0.3 * (1 - tanh((zg[k] - zs_true) / w));
        if (zg[k] < 4.5) phi[k] += 0.2 * sin(2 * M_PI * zg[k]); /* base layering: excluded from the bulk */
        if (zg[k] < 2.0) phi[k] = 0.7;                          /* the base itself */
        vx[k] = 0.5 * zg[k];
    }
    struct measure_surface s;
    char *cause = NULL;
    int rc = measure_surface(N, zg, phi, vx, &o, &s, &cause);
    CHECK(rc == MEASURE_OK, "surface found (%s)", cause ? cause : "");
    free(cause);
    CHECK_REL(s.phi_bulk, 0.6, 1e-5, "phi_bulk = plateau value, base layering excluded");
    CHECK_REL(s.z_s, zs_true, 1e-4, "z_s = height of phi_bulk/2");
    CHECK_REL(s.v_s, 0.5 * s.z_s, 1e-12, "v_s = v_x interpolated at z_s");
    CHECK(s.converged && s.iterations <= 10, "iteration converged in %d rounds", s.iterations);
    CHECK(s.n_bulk == (int)floor((s.z_s - 3 - 5.0) / 0.1 + 1e-9) + 1, "bulk window nodes: %d", s.n_bulk);

    /* failures: empty box, surface beyond the grid top, layer thinner than the exclusions */
    double zero[N] = {0};
    cause = NULL;
    CHECK(measure_surface(N, zg, zero, NULL, &o, &s, &cause) == MEASURE_ENOSURF && s.z_s == 0,
          "empty profile: ENOSURF (%s)", cause);
    free(cause);
    double full[N];
    for (int k = 0; k < N; k++) full[k] = 0.6;
    CHECK(measure_surface(N, zg, full, NULL, &o, &s, NULL) == MEASURE_ENOSURF, "surface above the grid: ENOSURF");
    for (int k = 0; k < N; k++) full[k] = zg[k] < 6.0 ? 0.6 : 0.0;
    CHECK(measure_surface(N, zg, full, NULL, &o, &s, NULL) == MEASURE_ETHIN, "4 d layer, 3+3 d exclusions: ETHIN");
    double zbad[N];
    memcpy(zbad, zg, sizeof zbad);
    zbad[7] = zbad[6];
    CHECK(measure_surface(N, zbad, phi, NULL, &o, &s, NULL) == MEASURE_EINVAL, "non-increasing grid refused");
}

static void test_bagnold(void)
{
    const double A = 0.12, H = 35.3, zb = 2.0;
    double v[N];
    for (int k = 0; k < N; k++) v[k] = bagnold(A, H, zg[k] - zb);
    struct measure_bagnold b;
    char *cause = NULL;
    CHECK(measure_bagnold(N, zg, v, zb, 5.0, 34.0, &b, &cause) == MEASURE_OK, "exact fit runs");
    CHECK_REL(b.A, A, 1e-6, "exact Bagnold: A");
    CHECK_REL(b.H, H, 1e-6, "exact Bagnold: H");
    CHECK(b.r2 > 1 - 1e-12 && !b.at_bound, "exact Bagnold: R^2 = 1 (%.15f)", b.r2);
    CHECK(b.n_points == 291, "points in [5, 34]: %d", b.n_points);

    /* noise: uniform, +-2% of the surface velocity */
    double vs = bagnold(A, H, H);
    for (int k = 0; k < N; k++) v[k] = bagnold(A, H, zg[k] - zb) + 0.04 * vs * (urand() - 0.5);
    CHECK(measure_bagnold(N, zg, v, zb, 3.0, 36.0, &b, NULL) == MEASURE_OK, "noisy fit runs");
    CHECK_REL(b.A, A, 0.03, "noisy Bagnold: A within 3%");
    CHECK(fabs(b.H - H) < 1.0, "noisy Bagnold: H = %g within 1 d of %g", b.H, H);
    CHECK(b.r2 > 0.99, "noisy Bagnold: R^2 = %g > 0.99", b.r2);

    /* a linear (Couette-like) profile is the H -> infinity limit: fit runs, at_bound flags it */
    for (int k = 0; k < N; k++) v[k] = 0.3 * (zg[k] - zb);
    CHECK(measure_bagnold(N, zg, v, zb, 3.0, 36.0, &b, NULL) == MEASURE_OK && b.at_bound,
          "linear profile: best H at the scan's end (at_bound)");

    /* degenerate: flat and zero profiles, too few points: clear codes, finite zeroed outputs */
    for (int k = 0; k < N; k++) v[k] = 3.0;
    cause = NULL;
    int rc = measure_bagnold(N, zg, v, zb, 3.0, 36.0, &b, &cause);
    CHECK(rc == MEASURE_EFLAT && b.A == 0 && b.H == 0 && b.r2 == 0, "flat profile: EFLAT, no NaN (%s)", cause);
    free(cause);
    memset(v, 0, sizeof v);
    CHECK(measure_bagnold(N, zg, v, zb, 3.0, 36.0, &b, NULL) == MEASURE_EFLAT && isfinite(b.r2),
          "zero profile: EFLAT");
    for (int k = 0; k < N; k++) v[k] = zg[k] < 20 ? bagnold(A, H, zg[k] - zb) : NAN;
    CHECK(measure_bagnold(N, zg, v, zb, 19.85, 30.0, &b, NULL) == MEASURE_EFEW, "two finite points: EFEW");
    CHECK(strcmp(measure_strerror(MEASURE_EFLAT), "degenerate (flat) profile") == 0, "strerror");
}

static void test_plug(void)
{
    struct measure_opts o;
    measure_opts_default(&o);
    o.z_base = 2.0;
    const double zs = 30.0, zp = 22.0, a = 0.04, th = 29.0 * M_PI / 180;
    double g[N], tau[N], szz[N];
    for (int k = 0; k < N; k++) {
        g[k] = zg[k] < zp ? a * (zp - zg[k]) : 0.0;
        szz[k] = cos(th) * 0.6 * 6 / M_PI * fmax(zs - zg[k], 0);
        tau[k] = tan(th) * szz[k];
    }
    struct measure_plug p;
    char *cause = NULL;
    CHECK(measure_plug(N, zg, g, tau, szz, zs, &o, &p, &cause) == MEASURE_OK, "plug profile measured");
    free(cause);
    /* gdot_max over [5, 30] = 17a, threshold 0.85a, crossing at zp - 0.85 */
    CHECK_REL(p.gdot_max, 17 * a, 1e-12, "gdot_max over the flowing layer");
    CHECK_REL(p.z_y, zp - 0.85, 1e-9, "yield point at the threshold crossing");
    CHECK(p.has_plug, "plug found");
    CHECK_REL(p.h_c, zs - (zp - 0.85), 1e-9, "h_c = z_s - z_y");
    CHECK_REL(p.sigma_y, cos(th) * 0.6 * 6 / M_PI * (zs - p.z_y), 1e-9, "sigma_zz at the yield point");
    CHECK_REL(p.tau_y / p.sigma_y, tan(th), 1e-12, "tau_xz at the yield point");
    struct measure_opts o2 = o;
    o2.plug_frac = 0.02;
    measure_plug(N, zg, g, tau, szz, zs, &o2, &p, NULL);
    CHECK_REL(p.z_y, zp - 0.34, 1e-9, "threshold sensitivity: 2% moves the yield point to zp - 0.34");
    o2 = o;
    o2.plug_abs = 0.2;
    measure_plug(N, zg, g, tau, szz, zs, &o2, &p, NULL);
    CHECK_REL(p.z_y, zp - 5.0, 1e-9, "absolute floor 0.2 on the threshold");

    /* the same plug seen through a velocity profile and the grid shear rate */
    double v[N], gd[N];
    for (int k = 0; k < N; k++) v[k] = zg[k] < zp ? 5.0 - 0.5 * a * (zp - zg[k]) * (zp - zg[k]) : 5.0;
    cg_shear_rate(N, 0.1, v, gd);
    measure_plug(N, zg, gd, tau, szz, zs, &o, &p, NULL);
    CHECK(fabs(p.z_y - (zp - 0.85)) < 0.06, "plug from v_x via centred differences: z_y %g", p.z_y);

    /* Bagnold flow: no plug (h_c = 0), the yield point sits at the top of the sheared layer */
    const double A = 0.12, H = 28.3;
    for (int k = 0; k < N; k++) v[k] = zg[k] >= 2 ? bagnold(A, H, zg[k] - 2) : 0;
    cg_shear_rate(N, 0.1, v, gd);
    CHECK(measure_plug(N, zg, gd, tau, szz, 2 + H, &o, &p, NULL) == MEASURE_OK, "Bagnold: measured");
    CHECK(!p.has_plug && p.h_c == 0.0, "Bagnold: no plug, h_c = 0 (raw z_s - z_y = %g)", 2 + H - p.z_y);
    CHECK_REL(p.z_y, 2 + H - o.plug_skip, 1e-12, "Bagnold: z_y at the top of the scanned layer");
    CHECK_REL(p.sigma_y, cos(th) * 0.6 * 6 / M_PI * (zs - p.z_y), 1e-9, "Bagnold: stresses reported there");

    /* a spurious shear spike in the half-density fringe (saltating grains) does not hide a plug */
    for (int k = 0; k < N; k++) g[k] = zg[k] < zp ? a * (zp - zg[k]) : (fabs(zg[k] - (zs - 0.2)) < 0.15 ? 1.0 : 0);
    measure_plug(N, zg, g, tau, szz, zs, &o, &p, NULL);
    CHECK(p.has_plug && fabs(p.z_y - (zp - 0.85)) < 1e-9, "fringe spike skipped: z_y %g", p.z_y);
    struct measure_opts o3 = o;
    o3.plug_skip = 0;
    measure_plug(N, zg, g, tau, szz, zs, &o3, &p, NULL);
    CHECK(!p.has_plug, "without the skip the spike would read as no plug (z_y %g)", p.z_y);

    /* no shear at all (arrested): a clear code, finite outputs */
    memset(g, 0, sizeof g);
    cause = NULL;
    CHECK(measure_plug(N, zg, g, tau, szz, zs, &o, &p, &cause) == MEASURE_EFLAT && p.h_c == 0 && p.z_y == 0,
          "no shear: EFLAT (%s)", cause);
    free(cause);
    CHECK(measure_plug(N, zg, g, tau, szz, 45.0, &o, &p, NULL) == MEASURE_EINVAL, "z_s outside the grid refused");
}

static void test_steady(void)
{
    double ke[7] = {10, 5, 3, 2.02, 2.0, 2.01, 1.99};
    double sp;
    CHECK(measure_steady(7, ke, 4, 0.02, &sp) == 1, "last 4 windows within 2%% (spread %g)", sp);
    CHECK_REL(sp, 0.03 / 2.005, 1e-12, "spread = (max - min)/mean");
    CHECK(measure_steady(7, ke, 5, 0.02, &sp) == 0, "last 5 include a transient window");
    CHECK(measure_steady(3, ke, 4, 0.02, &sp) == 0, "fewer windows than asked: not steady");
    double zero[4] = {0, 0, 0, 0};
    CHECK(measure_steady(4, zero, 3, 0.02, &sp) == 1 && sp == 0, "arrested (all zero): steady");
    ke[6] = NAN;
    CHECK(measure_steady(7, ke, 4, 0.02, &sp) < 0, "NaN window: error");
    CHECK(measure_steady(7, ke, 1, 0.02, &sp) < 0, "k < 2: error");
}

/* A synthetic pile through the whole chain: horizontal sheets of grains every 0.25 d with phi 0.6 and a
 * Bagnold velocity, coarse-grained, then measured. */
static void test_chain(void)
{
    const double area = 20.0 * 20.0, zb = 2.0, H = 30.27, A = 0.1, sp = 0.25, top = 32.15;
    struct cg_config cfg;
    cg_config_default(&cfg);
    cfg.z0 = 0.0;
    cfg.dz = 0.1;
    cfg.nz = 401;
    cfg.area = area;
    struct cg *cg = cg_create(&cfg, NULL);
    int n = 0;
    double z[200], m[200], vol[200], vx[200];
    for (double zz = zb + sp / 2; zz <= top + 1e-9; zz += sp) {
        z[n] = zz;
        vol[n] = 0.6 * sp * area;
        m[n] = vol[n] * 6 / M_PI;
        vx[n] = bagnold(A, H, zz - zb);
        n++;
    }
    cg_add_grains(cg, (size_t)n, z, m, vol, vx, NULL, NULL, 0);
    cg_end_snapshot(cg);
    struct cg_profile *p = cg_profile_create(401);
    cg_get_profile(cg, 0, p);
    struct measure_opts o;
    measure_opts_default(&o);
    o.z_base = zb;
    struct measure_all r;
    char *cause = NULL;
    int rc = measure_profile(p, &o, &r, &cause);
    CHECK(rc == MEASURE_OK, "chain: measured (%s)", cause ? cause : "ok");
    free(cause);
    CHECK_REL(r.surf.phi_bulk, 0.6, 1e-6, "chain: phi_bulk");
    CHECK(fabs(r.surf.z_s - (top + sp / 2)) < 0.05, "chain: z_s %g at the top sheet + half a spacing", r.surf.z_s);
    CHECK(r.bagnold_status == MEASURE_OK && r.bag.r2 > 0.9999, "chain: Bagnold R^2 %g", r.bag.r2);
    CHECK(fabs(r.bag.H - H) < 0.1 && fabs(r.bag.A / A - 1) < 0.01, "chain: Bagnold A %g H %g", r.bag.A, r.bag.H);
    CHECK(!r.plug.has_plug && r.plug.h_c == 0, "chain: no plug (z_s - z_y = %g)", r.surf.z_s - r.plug.z_y);
    CHECK(fabs(r.surf.v_s - bagnold(A, H, H)) < 0.02 * bagnold(A, H, H), "chain: v_s %g", r.surf.v_s);
    cg_profile_destroy(p);
    cg_destroy(cg);
}

int main(void)
{
    grid();
    test_surface();
    test_bagnold();
    test_plug();
    test_steady();
    test_chain();
    return test_report();
}
