/* test_cg.c: the coarse-graining module against exact identities (ACCEPTANCE C1, C2, a static column for C3)
 * and its bookkeeping (kinetic stress definition, shear rate, restart state, error paths).
 * Deterministic: a fixed-seed xorshift generator; every reference value is computed here independently of
 * the code under test (own kernel formulas, Gauss-Legendre cell integrals, exact geometry). */
#include "cg.h"
#include "cg_fixture.h"
#include "harness.h"
#include "util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void) /* uniform in [0, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static double urange(double a, double b) { return a + (b - a) * urand(); }

static const char *kname[] = {"gauss", "lucy", "slab"};

/* Independent point kernels (REFERENCE 9.2). */
static double w_point(enum cg_kernel k, double c, double u)
{
    if (k == CG_GAUSS) {
        if (fabs(u) > 3 * c) return 0;
        return exp(-u * u / (2 * c * c)) / (sqrt(2 * M_PI) * c * erf(3 / sqrt(2.0)));
    }
    double r = fabs(u) / c;
    if (r >= 1) return 0;
    return 5.0 / (4.0 * c) * (1 + 3 * r) * pow(1 - r, 3);
}

/* Cell integral of w over [a, b] by 8-point Gauss-Legendre on each piece between breakpoints. */
static double w_cell(enum cg_kernel k, double c, double zi, double a, double b)
{
    static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static const double wt[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    double s = k == CG_GAUSS ? 3 * c : c;
    double bp[5] = {a, zi - s, zi, zi + s, b};
    double sum = 0;
    double lo = a;
    for (int p = 1; p < 5; p++) {
        double hi = p < 4 ? fmin(fmax(bp[p], a), b) : b;
        if (hi > lo) {
            double m = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
            for (int q = 0; q < 4; q++)
                sum += wt[q] * h * (w_point(k, c, m + h * x[q] - zi) + w_point(k, c, m - h * x[q] - zi));
            lo = hi;
        }
    }
    return sum;
}

/* ---- C1: mass normalisation ---------------------------------------------------------------------------- */
static void test_mass_normalisation(void)
{
    for (int k = 0; k < 3; k++) {
        double c = 0.37, s = k == 0 ? 3 * c : (k == 1 ? c : 0.62); /* slab: cap radius up to 0.62 */
        double zlo = 1.3, zhi = 9.1, dz = 0.0731, area = 13.7;
        double z0 = zlo - s - 2 * dz;
        int nz = (int)ceil((zhi + s + 2 * dz - z0) / dz) + 1;
        struct cg *cg = make_cg((enum cg_kernel)k, c, z0, dz, nz, area);
        enum { N = 300 };
        double z[N], m[N], vol[N], vx[N];
        double msum = 0, vsum = 0;
        for (int i = 0; i < N; i++) {
            z[i] = i == 0 ? zlo : (i == 1 ? zhi : urange(zlo, zhi));
            double dia = urange(0.8, 1.2);
            vol[i] = M_PI / 6 * dia * dia * dia;
            m[i] = vol[i] * 6 / M_PI;
            vx[i] = urange(-1, 1);
            msum += m[i];
            vsum += vol[i];
        }
        CHECK(cg_add_grains(cg, N, z, m, vol, vx, NULL, NULL, 0) == CG_OK, "add");
        cg_end_snapshot(cg);
        struct cg_profile *p = cg_profile_create((size_t)nz);
        CHECK(cg_get_profile(cg, 0, p) == CG_OK, "profile");
        double im = 0, iv = 0;
        for (int j = 0; j < nz; j++) {
            im += p->rho[j] * dz;
            iv += p->phi[j] * dz;
        }
        char what[80];
        snprintf(what, sizeof what, "C1 %s: int rho dz = sum m / A", kname[k]);
        CHECK_REL(im, msum / area, 1e-10, what);
        snprintf(what, sizeof what, "C1 %s: int phi dz = sum V / A", kname[k]);
        CHECK_REL(iv, vsum / area, 1e-10, what);
        if (k < 2) { /* every node against the independent quadrature of the point kernel */
            double err = 0, top = 0;
            for (int j = 0; j < nz; j++) {
                double zk = z0 + j * dz, ref = 0;
                for (int i = 0; i < N; i++)
                    if (fabs(zk - z[i]) < s + dz) ref += m[i] * w_cell((enum cg_kernel)k, c, z[i], zk - dz / 2, zk + dz / 2);
                ref /= area * dz;
                err = fmax(err, fabs(p->rho[j] - ref));
                top = fmax(top, ref);
            }
            snprintf(what, sizeof what, "%s: rho_k = cell average of sum m w / A, every node (rel to max)", kname[k]);
            CHECK_REL(err / top, 0.0, 1e-13, what);
        }
        CHECK(cg_lost_fraction(cg) < 1e-15, "%s: grid covers the supports (lost %g)", kname[k],
              cg_lost_fraction(cg));
        /* m_above runs from the whole mass (bottom node, below every support) to 0 (top node). */
        CHECK_REL(p->m_above[0], msum / area, 1e-12, "m_above at the bottom = sum m / A");
        CHECK(fabs(p->m_above[nz - 1]) < 1e-12 * msum / area, "m_above at the top = 0 (got %g)", p->m_above[nz - 1]);
        /* m_above is minus the integral of rho: its cell differences bracket rho (monotone non-increasing). */
        int mono = 1;
        for (int j = 1; j < nz; j++)
            if (p->m_above[j] > p->m_above[j - 1] + 1e-12) mono = 0;
        CHECK(mono, "%s: m_above is non-increasing", kname[k]);
        cg_profile_destroy(p);
        cg_destroy(cg);
    }
    /* A grain cut by the grid end: exactly its outside part is reported lost (Gaussian, centre on face 0:
     * half the mass), and the in-grid values are untouched. */
    struct cg *cg = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, 60, 1.0);
    double z = -0.05, m = 2.0, vol = 1.0; /* -0.05 = face 0 */
    cg_add_grains(cg, 1, &z, &m, &vol, NULL, NULL, NULL, 0);
    cg_end_snapshot(cg);
    CHECK_REL(cg_lost_fraction(cg), 0.5, 1e-12, "grain centred on the bottom face: half its mass lost");
    cg_destroy(cg);
}

/* ---- C2: stress identity ------------------------------------------------------------------------------- */
enum { NG = 48, NP = 90 };
struct pairs {
    double z[NG];        /* grain heights; grains 0..5 are "base" grains */
    int i[NP], j[NP];
    double f[3 * NP];    /* force on i from j */
    double F[3 * NG];    /* net contact force per grain */
    double zi[NP], zj[NP];
};

static void make_pairs(struct pairs *P, double zlo, double zhi)
{
    for (int g = 0; g < NG; g++) P->z[g] = g < 6 ? zlo + 0.1 * g : urange(zlo + 0.5, zhi);
    memset(P->F, 0, sizeof P->F);
    int n = 0;
    while (n < NP) {
        int a = (int)(urand() * NG), b = (int)(urand() * NG);
        if (a == b || fabs(P->z[a] - P->z[b]) > 1.2) continue;
        P->i[n] = a;
        P->j[n] = b;
        P->zi[n] = P->z[a];
        P->zj[n] = P->z[b];
        for (int d = 0; d < 3; d++) {
            double f = urange(-60, 60); /* both signs: repulsive and adhesive */
            P->f[3 * n + d] = f;
            P->F[3 * a + d] += f;
            P->F[3 * b + d] -= f;
        }
        n++;
    }
}

static void test_stress_identity(void)
{
    struct pairs P;
    make_pairs(&P, 2.0, 7.0);
    double area = 7.3;
    for (int k = 0; k < 2; k++) {
        double c = k == 0 ? 0.4 : 0.9;
        double dz = 1e-3, z0 = 0.0;
        int nz = 10001;
        struct cg *cg = make_cg((enum cg_kernel)k, c, z0, dz, nz, area);
        CHECK(cg_add_contacts(cg, NP, P.zi, P.zj, P.f) == CG_OK, "add contacts");
        cg_end_snapshot(cg);
        struct cg_profile *p = cg_profile_create((size_t)nz);
        cg_get_profile(cg, 0, p);
        double s = k == 0 ? 3 * c : c;
        double *comp[3] = {p->sxz_c, p->syz_c, p->szz_c};
        /* -(1/A) sum_i F_i wbar_k(z_i), wbar by quadrature of the point kernel over each cell */
        double *rhs_all = xcalloc(3 * (size_t)nz, sizeof(double));
        for (int n = 2; n < nz - 2; n++) {
            double zk = z0 + n * dz;
            for (int g = 0; g < NG; g++) {
                if (fabs(zk - P.z[g]) > s + dz) continue;
                double wc = w_cell((enum cg_kernel)k, c, P.z[g], zk - dz / 2, zk + dz / 2) / dz;
                for (int d = 0; d < 3; d++) rhs_all[3 * n + d] -= P.F[3 * g + d] * wc / area;
            }
        }
        for (int d = 0; d < 3; d++) {
            double maxerr = 0, maxrhs = 0;
            int used = 0;
            for (int n = 2; n < nz - 2; n++) {
                double zk = z0 + n * dz;
                int near = 0;
                for (int g = 0; g < NG && !near; g++)
                    if (k == 0 && fabs(fabs(zk - P.z[g]) - s) < 3 * dz) near = 1; /* truncation jump */
                double rhs = rhs_all[3 * n + d];
                maxrhs = fmax(maxrhs, fabs(rhs));
                if (near) continue;
                const double *S = comp[d];
                double der = (-S[n + 2] + 8 * S[n + 1] - 8 * S[n - 1] + S[n - 2]) / (12 * dz);
                maxerr = fmax(maxerr, fabs(der - rhs));
                used++;
            }
            char what[96];
            snprintf(what, sizeof what, "C2 %s component %c: |dsigma/dz + sum F w / A| / max", kname[k], "xyz"[d]);
            CHECK(used > nz / 2, "%s: enough nodes (%d)", what, used);
            CHECK_REL(maxerr / maxrhs, 0.0, 1e-8, what);
        }
        free(rhs_all);
        cg_profile_destroy(p);
        cg_destroy(cg);
    }

    /* Integrated identity, every kernel: pair route == net-force route (base grains included), and the
     * slab kernel against the exact segment/slab overlap of REFERENCE 9.2. */
    for (int k = 0; k < 3; k++) {
        double dz = 0.05;
        int nz = 200;
        struct cg *a = make_cg((enum cg_kernel)k, 0.45, 0.0, dz, nz, area);
        struct cg *b = make_cg((enum cg_kernel)k, 0.45, 0.0, dz, nz, area);
        int bad = 0;
        for (int n = 0; n < NP; n++) bad += cg_add_contact(a, P.zi[n], P.zj[n], P.f + 3 * n) != CG_OK;
        CHECK(bad == 0, "single-pair calls accepted");
        CHECK(cg_add_net_forces(b, NG, P.z, P.F) == CG_OK, "net forces");
        cg_end_snapshot(a);
        cg_end_snapshot(b);
        struct cg_profile *pa = cg_profile_create((size_t)nz), *pb = cg_profile_create((size_t)nz);
        cg_get_profile(a, 0, pa);
        cg_get_profile(b, 0, pb);
        double err = 0, scale = 0, gerr = 0;
        for (int n = 0; n < nz; n++) {
            double va[3] = {pa->sxz_c[n], pa->syz_c[n], pa->szz_c[n]};
            double vb[3] = {pb->sxz_c[n], pb->syz_c[n], pb->szz_c[n]};
            for (int d = 0; d < 3; d++) {
                err = fmax(err, fabs(va[d] - vb[d]));
                scale = fmax(scale, fabs(va[d]));
            }
            if (k == 2) { /* exact method of planes averaged over the slab */
                double lo = (n - 0.5) * dz, hi = (n + 0.5) * dz, ref[3] = {0, 0, 0};
                for (int q = 0; q < NP; q++) {
                    double top = fmax(P.zi[q], P.zj[q]), bot = fmin(P.zi[q], P.zj[q]);
                    double len = fmax(0.0, fmin(hi, top) - fmax(lo, bot));
                    double sg = P.zi[q] > P.zj[q] ? 1 : -1;
                    for (int d = 0; d < 3; d++) ref[d] += P.f[3 * q + d] * sg * len / (area * dz);
                }
                for (int d = 0; d < 3; d++) gerr = fmax(gerr, fabs(va[d] - ref[d]));
            }
        }
        char what[96];
        snprintf(what, sizeof what, "C2 integrated %s: pair route = -sum F Phi / A (rel to max)", kname[k]);
        CHECK_REL(err / scale, 0.0, 1e-12, what);
        if (k == 2) CHECK_REL(gerr / scale, 0.0, 1e-12, "slab: exact segment-in-slab fraction");
        /* Outside every support (the pile's top) the contact stress is exactly zero on the pair route. */
        CHECK(pa->szz_c[nz - 1] == 0.0 && pa->sxz_c[nz - 1] == 0.0, "%s: exactly zero above all pairs", kname[k]);
        cg_profile_destroy(pa);
        cg_profile_destroy(pb);
        cg_destroy(a);
        cg_destroy(b);
    }
}

/* ---- static column on a slope (C3 and the sign convention) --------------------------------------------- */
static void test_static_column(void)
{
    const double theta = 25.0 * M_PI / 180.0, area = 9.0;
    enum { M = 7, L = 12 };
    double z[M * L], m[M * L], vol[M * L], zb[M];
    double zi[M * L], zj[M * L], f[3 * M * L];
    int np = 0;
    double mass = 0;
    for (int c = 0; c < M; c++) {
        zb[c] = 1.0;
        for (int l = 0; l < L; l++) {
            int g = c * L + l;
            z[g] = 2.0 + l + urange(-0.05, 0.05);
            m[g] = urange(0.6, 1.5);
            vol[g] = m[g] * M_PI / 6;
            mass += m[g];
        }
        /* chain: the grain at layer l is held by the one below (or the base grain) with the weight of
         * itself and everything above it: f(on l from below) = W_l (-sin, 0, cos). */
        for (int l = 0; l < L; l++) {
            double W = 0;
            for (int q = l; q < L; q++) W += m[c * L + q];
            zi[np] = z[c * L + l];
            zj[np] = l == 0 ? zb[c] : z[c * L + l - 1];
            f[3 * np] = -W * sin(theta);
            f[3 * np + 1] = 0;
            f[3 * np + 2] = W * cos(theta);
            np++;
        }
    }
    for (int k = 0; k < 3; k++) {
        double c = k == 0 ? 0.1 : 0.35, dz = 0.05; /* supports 0.3, 0.35 (slab 0) < half the 0.9 gap */
        int nz = 320;
        struct cg *cg = make_cg((enum cg_kernel)k, c, 0.0, dz, nz, area);
        cg_add_grains(cg, M * L, z, m, vol, NULL, NULL, NULL, 0);
        cg_add_contacts(cg, np, zi, zj, f);
        cg_end_snapshot(cg);
        struct cg_profile *p = cg_profile_create((size_t)nz);
        cg_get_profile(cg, 0, p);
        double s = k == 0 ? 3 * c : (k == 1 ? c : 0.0);
        double err_n = 0, err_t = 0, maxyz = 0, err_w = 0, err_mu = 0;
        int nw = 0;
        for (int n = 0; n < nz; n++) {
            double zk = p->z[n];
            if (zk < 1.0 + s + dz) continue; /* base grain support: its reaction is not in m_above */
            err_n = fmax(err_n, fabs(p->szz_c[n] - cos(theta) * p->m_above[n]));
            err_t = fmax(err_t, fabs(p->tau_c[n] - sin(theta) * p->m_above[n]));
            maxyz = fmax(maxyz, fabs(p->syz_c[n]));
            /* away from every grain's support the smoothing does nothing: the raw weight above */
            int clear = 1;
            double wab = 0;
            for (int g = 0; g < M * L; g++) {
                if (fabs(z[g] - zk) < s + dz) clear = 0;
                if (z[g] > zk) wab += m[g];
            }
            if (clear && wab > 0) {
                err_w = fmax(err_w, fabs(p->szz_c[n] / (cos(theta) * wab / area) - 1));
                err_mu = fmax(err_mu, fabs(p->mu[n] - tan(theta)));
                nw++;
            }
        }
        double scale = cos(theta) * mass / area;
        char what[96];
        snprintf(what, sizeof what, "column %s: sigma_zz = cos(theta) m_above (rel)", kname[k]);
        CHECK_REL(err_n / scale, 0.0, 1e-12, what);
        snprintf(what, sizeof what, "column %s: tau_xz = sin(theta) m_above (rel)", kname[k]);
        CHECK_REL(err_t / scale, 0.0, 1e-12, what);
        CHECK(maxyz == 0.0, "%s: sigma_yz = 0", kname[k]);
        CHECK(nw >= 5, "%s: %d nodes clear of every support", kname[k], nw);
        snprintf(what, sizeof what, "column %s: sigma_zz = raw weight above between layers", kname[k]);
        CHECK_REL(err_w, 0.0, 1e-12, what);
        snprintf(what, sizeof what, "column %s: mu = tan(theta) > 0 (tau positive downslope)", kname[k]);
        CHECK_REL(err_mu, 0.0, 1e-12, what);
        int n_mid = (int)(z[5] / dz + 0.5); /* the node at a grain in the middle of the pile */
        CHECK(p->tau[n_mid] > 0 && p->szz[n_mid] > 0, "%s: compressive sigma_zz %g and positive tau %g",
              kname[k], p->szz[n_mid], p->tau[n_mid]);
        /* static: no kinetic stress, zero velocity, I = 0 where defined */
        CHECK(p->szz_k[n_mid] == 0.0 && p->vx[n_mid] == 0.0 && p->inertial[n_mid] == 0.0, "%s: static", kname[k]);
        cg_profile_destroy(p);
        cg_destroy(cg);
    }
}

/* ---- kinetic stress, r.m.s., derived fields ------------------------------------------------------------ */
static void test_kinetic(void)
{
    /* Three grains at one height, two snapshots: every node has the same weight for all of them, so the
     * profile equals the hand-computed mass-weighted averages at every node inside the support. */
    double z[3] = {4.0, 4.0, 4.0}, m[3] = {1.0, 2.0, 0.5}, vol[3] = {0.5, 1.0, 0.25};
    double v1[3][3] = {{1.0, 0.2, 0.5}, {-1.0, 0.3, -0.5}, {0.5, 0.0, 2.0}};
    double v2[3][3] = {{2.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1.5, -0.4, 1.0}};
    struct cg *cg = make_cg(CG_LUCY, 0.6, 0.0, 0.1, 81, 3.0);
    for (int s = 0; s < 2; s++) {
        double vx[3], vy[3], vz[3];
        for (int i = 0; i < 3; i++) {
            vx[i] = s ? v2[i][0] : v1[i][0];
            vy[i] = s ? v2[i][1] : v1[i][1];
            vz[i] = s ? v2[i][2] : v1[i][2];
        }
        cg_add_grains(cg, 3, z, m, vol, vx, vy, vz, 0);
        cg_end_snapshot(cg);
    }
    double M = 0, J[3] = {0, 0, 0}, K[3][3] = {{0}};
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 3; i++) {
            const double *v = s ? v2[i] : v1[i];
            M += m[i];
            for (int a = 0; a < 3; a++) {
                J[a] += m[i] * v[a];
                for (int b = 0; b < 3; b++) K[a][b] += m[i] * v[a] * v[b];
            }
        }
    struct cg_profile *p = cg_profile_create(81);
    cg_get_profile(cg, 2.5, p);
    int n = 40; /* z = 4: the node at the grains */
    double V[3] = {J[0] / M, J[1] / M, J[2] / M};
    double rho = p->rho[n];
    CHECK_REL(p->vx[n], V[0], 1e-13, "V_x mass weighted over grains and snapshots");
    CHECK_REL(p->vz[n], V[2], 1e-13, "V_z");
    /* sigma^k_az = <sum m v_a v_z w> - rho V_a V_z: in units of rho, (K/M - V V) */
    CHECK_REL(p->sxz_k[n], rho * (K[0][2] / M - V[0] * V[2]), 1e-12, "sigma^k_xz about the averaged V");
    CHECK_REL(p->syz_k[n], rho * (K[1][2] / M - V[1] * V[2]), 1e-12, "sigma^k_yz");
    CHECK_REL(p->szz_k[n], rho * (K[2][2] / M - V[2] * V[2]), 1e-12, "sigma^k_zz");
    CHECK_REL(p->vrms_x[n], sqrt(K[0][0] / M - V[0] * V[0]), 1e-12, "v_rms_x");
    CHECK_REL(p->vrms_y[n], sqrt(K[1][1] / M - V[1] * V[1]), 1e-12, "v_rms_y");
    CHECK_REL(p->tau_k[n], -p->sxz_k[n], 0, "tau_k = -sigma^k_xz");
    CHECK_REL(p->szz[n], p->szz_k[n] + p->szz_c[n], 1e-15, "sigma_zz total");
    CHECK_REL(p->mu[n], p->tau[n] / p->szz[n], 1e-15, "mu = tau / sigma_zz");
    CHECK_REL(p->c_eff[n], 2.5 / p->szz[n], 1e-15, "C_eff = Nc_eff / (sigma_zz d^2)");
    CHECK_REL(p->inertial[n], fabs(p->gdot[n]) / sqrt(p->szz[n] / (6 / M_PI)), 1e-14,
              "I = |gdot| d / sqrt(sigma_zz / rho_p)");
    CHECK_REL(p->phi[n] / rho, (vol[0] + vol[1] + vol[2]) / (m[0] + m[1] + m[2]), 1e-13, "phi / rho = V / m");
    CHECK(isnan(p->vx[0]) && isnan(p->mu[0]) && p->rho[0] == 0.0 && p->szz_k[0] == 0.0,
          "empty node: V and mu undefined (NaN), rho and kinetic stress 0");
    CHECK(p->snapshots == 2 && cg_snapshots(cg) == 2, "two snapshots");
    cg_profile_destroy(p);
    cg_destroy(cg);

    /* Rigid translation at a velocity that changes between snapshots: fluctuations are measured about the
     * time-averaged V, so v_rms_x = half the difference (they would vanish about the instantaneous V). */
    cg = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, 101, 4.0);
    double zz[4] = {4.8, 5.0, 5.1, 5.3}, mm[4] = {1, 1, 1, 1}, vv[4] = {0.52, 0.52, 0.52, 0.52};
    for (int s = 0; s < 2; s++) {
        double u[4];
        for (int i = 0; i < 4; i++) u[i] = s ? 3.0 : 1.0;
        cg_add_grains(cg, 4, zz, mm, vv, u, NULL, NULL, 0);
        cg_end_snapshot(cg);
    }
    p = cg_profile_create(101);
    cg_get_profile(cg, 0, p);
    CHECK_REL(p->vx[50], 2.0, 1e-14, "translation: V = mean of the snapshots");
    CHECK_REL(p->vrms_x[50], 1.0, 1e-12, "translation: v_rms about the time-averaged V");
    cg_profile_destroy(p);
    cg_destroy(cg);
}

static void test_shear_rate(void)
{
    enum { N = 12 };
    double v[N], g[N], dz = 0.25;
    for (int k = 0; k < N; k++) v[k] = (k * dz) * (k * dz);
    cg_shear_rate(N, dz, v, g);
    double err = 0;
    for (int k = 1; k < N - 1; k++) err = fmax(err, fabs(g[k] - 2 * k * dz));
    CHECK(err < 1e-13, "centred difference exact on a quadratic (err %g)", err);
    CHECK_REL(g[0], (v[1] - v[0]) / dz, 1e-15, "one-sided at the bottom end");
    CHECK_REL(g[N - 1], (v[N - 1] - v[N - 2]) / dz, 1e-15, "one-sided at the top end");
    v[6] = NAN;
    cg_shear_rate(N, dz, v, g);
    CHECK_REL(g[5], (v[5] - v[4]) / dz, 1e-15, "one-sided next to an undefined node");
    CHECK(isnan(g[6]), "undefined where V is undefined on both sides");
}

/* ---- restart state ------------------------------------------------------------------------------------- */
static void feed(struct cg *cg, int snap)
{
    uint64_t keep = rng_state;
    rng_state = 0x1234567ull + 977ull * (uint64_t)snap; /* snapshot data depends on the index only */
    enum { N = 40, NPAIR = 60 };
    double z[N], m[N], vol[N], vx[N], vy[N], vz[N], zi[NPAIR], zj[NPAIR], f[3 * NPAIR];
    for (int i = 0; i < N; i++) {
        z[i] = urange(1, 9);
        m[i] = urange(0.5, 1.5);
        vol[i] = m[i] * M_PI / 6;
        vx[i] = urange(0, 3);
        vy[i] = urange(-1, 1);
        vz[i] = urange(-1, 1);
    }
    for (int q = 0; q < NPAIR; q++) {
        zi[q] = urange(1, 9);
        zj[q] = zi[q] + urange(-1, 1);
        for (int d = 0; d < 3; d++) f[3 * q + d] = urange(-20, 20);
    }
    cg_add_grains(cg, N, z, m, vol, vx, vy, vz, 0);
    cg_add_contacts(cg, NPAIR, zi, zj, f);
    cg_end_snapshot(cg);
    rng_state = keep;
}

static int profiles_identical(const struct cg_profile *a, const struct cg_profile *b)
{
    size_t nf;
    const struct cg_field *fl = cg_fields(&nf);
    for (size_t i = 0; i < nf; i++)
        if (memcmp(cg_field_data(a, &fl[i]), cg_field_data(b, &fl[i]), a->nz * sizeof(double)) != 0) return 0;
    return a->snapshots == b->snapshots;
}

static void test_state(void)
{
    int nz = 101;
    struct cg *straight = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, nz, 20.0);
    struct cg *first = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, nz, 20.0);
    for (int s = 0; s < 6; s++) feed(straight, s);
    for (int s = 0; s < 3; s++) feed(first, s);
    size_t n = cg_state_size(first);
    double *buf = xmalloc(n * sizeof *buf);
    CHECK(cg_state_export(first, buf, n) == CG_OK, "export");
    CHECK(cg_state_export(first, buf, n - 1) == CG_ESTATE, "export into a short buffer refused");
    double zz = 5, mm = 1, vv = 0.5;
    cg_add_grains(first, 1, &zz, &mm, &vv, NULL, NULL, NULL, 0);
    CHECK(cg_state_export(first, buf + 0, n) == CG_EOPEN, "export with an open snapshot refused: %s",
          cg_errmsg(first));
    struct cg_profile *po = cg_profile_create((size_t)nz);
    CHECK(cg_get_profile(first, 0, po) == CG_EOPEN, "profile with an open snapshot refused");
    cg_profile_destroy(po);
    cg_destroy(first);

    struct cg *resumed = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, nz, 20.0);
    CHECK(cg_state_import(resumed, buf, n) == CG_OK, "import: %s", cg_errmsg(resumed));
    CHECK(cg_snapshots(resumed) == 3, "import restores the snapshot count");
    for (int s = 3; s < 6; s++) feed(resumed, s);
    struct cg_profile *pa = cg_profile_create((size_t)nz), *pb = cg_profile_create((size_t)nz);
    cg_get_profile(straight, 0.3, pa);
    cg_get_profile(resumed, 0.3, pb);
    CHECK(profiles_identical(pa, pb), "3 + export/import + 3 snapshots = 6 straight, bit for bit");
    double *b2 = xmalloc(n * sizeof *b2), *b3 = xmalloc(n * sizeof *b3);
    cg_state_export(straight, b2, n);
    cg_state_export(resumed, b3, n);
    CHECK(memcmp(b2, b3, n * sizeof *b2) == 0, "states identical bit for bit");

    struct cg *other = make_cg(CG_GAUSS, 0.5, 0.0, 0.11, nz, 20.0);
    CHECK(cg_state_import(other, b2, n) == CG_ESTATE && strstr(cg_errmsg(other), "dz"),
          "import into another grid refused, naming the field: %s", cg_errmsg(other));
    struct cg *lucy = make_cg(CG_LUCY, 0.5, 0.0, 0.1, nz, 20.0);
    CHECK(cg_state_import(lucy, b2, n) == CG_ESTATE && strstr(cg_errmsg(lucy), "kernel"),
          "import into another kernel refused: %s", cg_errmsg(lucy));
    CHECK(cg_state_import(lucy, b2, n - 3) == CG_ESTATE, "import of a truncated state refused");
    b2[n - 1] = NAN; /* the last sum */
    CHECK(cg_state_import(straight, b2, n) == CG_ESTATE, "import of a corrupt state refused");

    cg_reset(straight);
    CHECK(cg_snapshots(straight) == 0 && cg_get_profile(straight, 0, pa) == CG_EEMPTY,
          "reset forgets the average; no snapshot -> CG_EEMPTY");
    cg_profile_destroy(pa);
    cg_profile_destroy(pb);
    free(buf);
    free(b2);
    free(b3);
    cg_destroy(straight);
    cg_destroy(resumed);
    cg_destroy(other);
    cg_destroy(lucy);
}

/* ---- error paths, base flag, field table --------------------------------------------------------------- */
static void test_errors(void)
{
    struct cg_config cfg;
    cg_config_default(&cfg);
    char *cause = NULL;
    CHECK(cg_create(&cfg, &cause) == NULL && cause && strstr(cause, "nz"), "nz = 0 refused: %s", cause);
    free(cause);
    cause = NULL;
    cfg.nz = 50;
    cfg.width = -1;
    CHECK(cg_create(&cfg, &cause) == NULL && cause && strstr(cause, "width"), "negative width refused");
    free(cause);
    cause = NULL;
    cfg.width = 0.5;
    cfg.area = 0;
    CHECK(cg_create(&cfg, &cause) == NULL && cause && strstr(cause, "area"), "zero area refused");
    free(cause);
    cg_destroy(NULL);
    cg_profile_destroy(NULL);

    struct cg *cg = make_cg(CG_GAUSS, 0.5, 0.0, 0.1, 100, 4.0);
    double z[2] = {3.0, NAN}, m[2] = {1, 1}, vol[2] = {0.5, 0.5};
    CHECK(cg_add_grains(cg, 2, z, m, vol, NULL, NULL, NULL, 0) == CG_EINVAL, "NaN height refused: %s",
          cg_errmsg(cg));
    double zi = 2.0, zj = INFINITY, f[3] = {1, 2, 3};
    CHECK(cg_add_contact(cg, zi, zj, f) == CG_EINVAL, "infinite height refused");
    cg_end_snapshot(cg);
    struct cg_profile *p = cg_profile_create(100), *small = cg_profile_create(10);
    CHECK(cg_get_profile(cg, 0, small) == CG_EINVAL, "profile of the wrong size refused");
    cg_get_profile(cg, 0, p);
    double tot = 0;
    for (int k = 0; k < 100; k++) tot += fabs(p->rho[k]) + fabs(p->szz_c[k]);
    CHECK(tot == 0.0, "a refused call adds nothing (the valid grain of that call included)");

    /* base flag: ignored without include_base */
    z[1] = 3.5;
    cg_add_grains(cg, 2, z, m, vol, NULL, NULL, NULL, CG_BASE);
    cg_end_snapshot(cg);
    cg_get_profile(cg, 0, p);
    tot = 0;
    for (int k = 0; k < 100; k++) tot += p->rho[k];
    CHECK(tot == 0.0, "base grains ignored when include_base = 0");
    cg_destroy(cg);
    cg_config_default(&cfg);
    cfg.nz = 100;
    cfg.area = 4.0;
    cfg.include_base = 1;
    cg = cg_create(&cfg, NULL);
    cg_add_grains(cg, 2, z, m, vol, NULL, NULL, NULL, CG_BASE);
    cg_end_snapshot(cg);
    cg_get_profile(cg, 0, p);
    tot = 0;
    for (int k = 0; k < 100; k++) tot += p->rho[k] * 0.1;
    CHECK_REL(tot, 2.0 / 4.0, 1e-12, "base grains counted when include_base = 1");
    CHECK(p->vx[30] == 0.0, "base grains without velocities have V = 0");
    cg_destroy(cg);

    size_t nf;
    const struct cg_field *fl = cg_fields(&nf);
    int uniq = 1, named = 0;
    for (size_t i = 0; i < nf; i++) {
        for (size_t j = i + 1; j < nf; j++)
            if (strcmp(fl[i].name, fl[j].name) == 0) uniq = 0;
        if (!strcmp(fl[i].name, "v_x") && cg_field_data(p, &fl[i]) == p->vx) named++;
        if (!strcmp(fl[i].name, "tau_xz") && cg_field_data(p, &fl[i]) == p->tau) named++;
    }
    CHECK(uniq && named == 2 && nf >= 20, "field table: %zu unique names mapping onto the profile", nf);
    cg_profile_destroy(p);
    cg_profile_destroy(small);
}

int main(void)
{
    test_mass_normalisation();
    test_stress_identity();
    test_static_column();
    test_kinetic();
    test_shear_rate();
    test_state();
    test_errors();
    return test_report();
}
