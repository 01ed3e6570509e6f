/* cg.c: depth coarse-graining (see cg.h for the contract, docs/coarse-graining.md for the derivations).
 *
 * Method. Every grid value is a cell average of a kernel-smoothed field. For a point quantity q at height
 * z_i the cell-k average of q w(z - z_i) is q [Phi(e_{k+1} - z_i) - Phi(e_k - z_i)] / dz, with e_k the cell
 * faces and Phi the kernel's cumulative. Quantities that are themselves cumulatives (the contact stress of
 * the method of planes, the mass below a height) need the cell average of Phi, i.e. differences of
 * Psi(u) = int_{-inf}^u Phi. Psi is split as Psi = ramp + Psit, ramp(u) = max(u, 0) (the point-grain part)
 * and Psit a compact, even, bounded correction (zero outside the support): contributions outside the
 * union of the supports are then exactly zero and no large numbers cancel.
 *
 * Sums are raw (no 1/A, 1/dz, 1/snapshots): acc[k][ch] holds, per node, q * (Phi difference) or
 * q * (Psi difference); step[k][s] holds q * dz for quantities that are constant (equal to q per cell) in
 * every cell above a grain's support, so a grain costs O(support) instead of O(nz): the profile takes the
 * running sum of step. cg_get_profile divides by A dz N_snapshots.
 *
 * Layout: node-major, channels contiguous, so one grain touches one short run of memory per cell.
 */
#include "cg.h"

#include "util.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Accumulated channels per node. */
enum {
    CH_M,   /* m dPhi                     -> rho */
    CH_V,   /* V dPhi (caps for slabs)    -> phi */
    CH_JX,  /* m vx dPhi                  -> j_x */
    CH_JY,
    CH_JZ,
    CH_KXX, /* m vx vx dPhi               -> <sum m v v w> */
    CH_KYY,
    CH_KZZ,
    CH_KXZ,
    CH_KYZ,
    CH_B,   /* m dPsi                     -> smoothed mass below the node */
    CH_CX,  /* f_x (dPsi_j - dPsi_i)      -> sigma^c_xz */
    CH_CY,
    CH_CZ,
    NCH
};
/* Step channels (value * dz added at the first cell above a support, running-summed at output). */
enum { ST_B, ST_CX, ST_CY, ST_CZ, NST };

#define STATE_MAGIC 1128726321.0 /* "CG01" as an integer-valued double */
#define STATE_VERSION 1.0
#define STATE_HEADER 14

struct kern;
/* face_fn: for faces f = f0..f1 (inclusive) at e_f = e0 + f dz, with u = e_f - z, write phi[f] = Phi(u)
 * (if phi != NULL) and psit[f] = Psit(u) = Psi(u) - max(u, 0). */
typedef void (*face_fn)(const struct kern *k, double e0, double dz, double z, int f0, int f1, double *phi,
                        double *psit);

/* Gauss: Chebyshev interpolants on s = x^2 in [0, 9/2] (x = u/(sqrt2 c), the truncated support),
 * y = s/2.25 - 1, of P(s) = erf(x)/x and G(s) = exp(-s). Both are entire in s and their coefficients fall
 * like 1.125^n/n!: with NCHEB = 20 nodes the truncation (~1e-20) is below the rounding of the fit itself
 * (~1e-16, the level of libm's erf and exp). The series is branch-free, so the face loop vectorises:
 * about 3x faster than calling erf and exp per face. */
#define NCHEB 20

struct kern {
    enum cg_kernel type;
    double c;     /* width */
    double s;     /* half support: 3c (Gauss), c (Lucy), 0 (slab) */
    double a;     /* Gauss: 1/(sqrt 2 c) */
    double h;     /* Gauss: 1/(2 erf(3/sqrt 2)) */
    double e45;   /* Gauss: exp(-9/2) */
    double cp[NCHEB], cgs[NCHEB]; /* Gauss: Chebyshev coefficients of P and G */
    face_fn faces;
};

struct cg {
    struct cg_config cfg;
    struct kern kern;
    double e0;          /* face 0: z0 - dz/2 */
    double *acc;        /* [nz][NCH] */
    double *step;       /* [nz][NST] */
    double *phi_a;      /* scratch [nz+1] */
    double *psi_a;      /* scratch [nz+1] */
    double *psi_b;      /* scratch [nz+1] */
    long nsnap;         /* closed snapshots */
    double mtot;        /* sum over snapshots of counted mass */
    double mlost;       /* sum over snapshots of counted mass outside the grid */
    int open;           /* data added since the last cg_end_snapshot */
    char err[256];
};

/* ---- kernels ------------------------------------------------------------------------------------------ */

/* Truncated Gaussian (support |u| < 3c), renormalised by E = erf(3/sqrt 2); x = u/(sqrt2 c), s = x^2:
 *   Phi(u)  = 1/2 + erf(x) / (2E)                                  = 1/2 + h x P(s)
 *   Psit(u) = -|u|/2 + [u erf(x) + c sqrt(2/pi) (exp(-s) - exp(-9/2))] / (2E)
 *           = -|u|/2 + sqrt2 c h [s P(s) + (G(s) - exp(-9/2)) / sqrt(pi)]
 * (Psi from int erf = u erf + sqrt(2/pi) c exp(-u^2/2c^2); Psit(+-3c) = 0, so Psi is continuous.) */
static void cheb_fit(double (*f)(double), double *coef)
{
    double val[NCHEB];
    for (int j = 0; j < NCHEB; j++) {
        double y = cos(M_PI * (j + 0.5) / NCHEB);
        val[j] = f(2.25 * (1.0 + y));
    }
    for (int k = 0; k < NCHEB; k++) {
        double sum = 0;
        for (int j = 0; j < NCHEB; j++) sum += val[j] * cos(M_PI * k * (j + 0.5) / NCHEB);
        coef[k] = (k == 0 ? 1.0 : 2.0) * sum / NCHEB;
    }
}
static double erf_over_x(double s) { return erf(sqrt(s)) / sqrt(s); } /* nodes never hit s = 0 */
static double exp_minus(double s) { return exp(-s); }

/* Faces are processed in blocks of up to GBLK, the Clenshaw recurrences of P and G run across the block:
 * the inner loops over the block vectorise and keep several independent chains in flight (the recurrence
 * itself is serial in n). */
#define GBLK 32

static void faces_gauss(const struct kern *k, double e0, double dz, double z, int f0, int f1, double *phi,
                        double *psit)
{
    const double sup = k->s, a = k->a, h = k->h, ch = sqrt(2.0) * k->c * h, e45 = k->e45;
    const double rpi = 1.0 / sqrt(M_PI);
    for (int fb = f0; fb <= f1; fb += GBLK) {
        /* all GBLK lanes are computed (constant trip counts keep the block in registers); m are kept */
        const int m = f1 - fb + 1 < GBLK ? f1 - fb + 1 : GBLK;
        double u[GBLK], x[GBLK], s[GBLK], y2[GBLK], p1[GBLK], p2[GBLK], g1[GBLK], g2[GBLK];
        for (int j = 0; j < GBLK; j++) {
            u[j] = e0 + (fb + j) * dz - z;
            x[j] = u[j] * a;
            s[j] = x[j] * x[j] < 4.5 ? x[j] * x[j] : 4.5;
            y2[j] = 2.0 * (s[j] * (1.0 / 2.25) - 1.0);
            p1[j] = p2[j] = g1[j] = g2[j] = 0.0;
        }
        for (int n = NCHEB - 1; n >= 1; n--) {
            const double cpn = k->cp[n], cgn = k->cgs[n];
            for (int j = 0; j < GBLK; j++) {
                double p0 = y2[j] * p1[j] - p2[j] + cpn, g0 = y2[j] * g1[j] - g2[j] + cgn;
                p2[j] = p1[j];
                p1[j] = p0;
                g2[j] = g1[j];
                g1[j] = g0;
            }
        }
        for (int j = 0; j < m; j++) {
            double P = 0.5 * y2[j] * p1[j] - p2[j] + k->cp[0], G = 0.5 * y2[j] * g1[j] - g2[j] + k->cgs[0];
            int in = fabs(u[j]) < sup;
            double ph = 0.5 + h * x[j] * P, ps = -0.5 * fabs(u[j]) + ch * (s[j] * P + (G - e45) * rpi);
            if (phi) phi[fb + j] = in ? ph : (u[j] > 0 ? 1.0 : 0.0);
            psit[fb + j] = in ? ps : 0.0;
        }
    }
}

/* Lucy, t = |u|/c < 1: w = (5/4c)(1 + 3t)(1 - t)^3 = (5/4c)(1 - 6t^2 + 8t^3 - 3t^4),
 *   Phi(u)  = 1/2 + sgn(u) P(t),  P(t) = (5/4)(t - 2t^3 + 2t^4 - 3t^5/5),           P(1) = 1/2
 *   Psit(u) = c [1/8 - t/2 + Q(t)], Q(t) = (5/4)(t^2/2 - t^4/2 + 2t^5/5 - t^6/10),  Q(1) = 3/8. */
static void faces_lucy(const struct kern *k, double e0, double dz, double z, int f0, int f1, double *phi,
                       double *psit)
{
    for (int f = f0; f <= f1; f++) {
        double u = e0 + f * dz - z;
        if (u <= -k->s || u >= k->s) {
            if (phi) phi[f] = u > 0 ? 1.0 : 0.0;
            psit[f] = 0.0;
            continue;
        }
        double t = fabs(u) / k->c, t2 = t * t;
        if (phi) {
            double p = 1.25 * t * (1.0 + t2 * (-2.0 + t * (2.0 - 0.6 * t)));
            phi[f] = u >= 0 ? 0.5 + p : 0.5 - p;
        }
        double q = 1.25 * t2 * (0.5 + t2 * (-0.5 + t * (0.4 - 0.1 * t)));
        psit[f] = k->c * (0.125 - 0.5 * t + q);
    }
}

/* Slab (point grain): Phi = step, Psi = ramp, Psit = 0. The cell of a grain is (e_k, e_{k+1}]. */
static void faces_slab(const struct kern *k, double e0, double dz, double z, int f0, int f1, double *phi,
                       double *psit)
{
    (void)k;
    for (int f = f0; f <= f1; f++) {
        if (phi) phi[f] = (e0 + f * dz - z >= 0) ? 1.0 : 0.0;
        psit[f] = 0.0;
    }
}

/* Sphere of radius R (volume fraction in slab mode): fraction of the ball's volume below u,
 *   Phi_s(u) = h^2 (3R - h) / (4 R^3),  h = u + R in [0, 2R]  (spherical cap). */
static void faces_cap(double R, double e0, double dz, double z, int f0, int f1, double *phi)
{
    for (int f = f0; f <= f1; f++) {
        double u = e0 + f * dz - z;
        if (u <= -R)
            phi[f] = 0.0;
        else if (u >= R)
            phi[f] = 1.0;
        else {
            double h = u + R;
            phi[f] = h * h * (3.0 * R - h) / (4.0 * R * R * R);
        }
    }
}

/* Face index range [*f0, *f1] covering [lo, hi] with one face of margin, clamped to [0, nz]. Works for
 * any finite lo <= hi (far outside the grid both ends collapse onto 0 or nz). */
static void face_range(const struct cg *cg, double lo, double hi, int *f0, int *f1)
{
    double nz = cg->cfg.nz;
    double a = floor((lo - cg->e0) / cg->cfg.dz) - 1.0;
    double b = ceil((hi - cg->e0) / cg->cfg.dz) + 1.0;
    *f0 = a <= 0 ? 0 : (a >= nz ? (int)nz : (int)a);
    *f1 = b <= 0 ? 0 : (b >= nz ? (int)nz : (int)b);
}

/* ramp difference: length of cell c above height z, max(e_{c+1} - z, 0) - max(e_c - z, 0). */
static inline double ramp_diff(const struct cg *cg, int c, double z)
{
    double lo = cg->e0 + c * cg->cfg.dz - z, hi = cg->e0 + (c + 1) * cg->cfg.dz - z;
    return (hi > 0 ? hi : 0.0) - (lo > 0 ? lo : 0.0);
}
static inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* ---- lifecycle ---------------------------------------------------------------------------------------- */

static void set_err(struct cg *cg, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void set_err(struct cg *cg, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cg->err, sizeof cg->err, fmt, ap);
    va_end(ap);
}

void cg_config_default(struct cg_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->z0 = 0.0;
    cfg->dz = 0.1;
    cfg->nz = 0;
    cfg->kernel = CG_GAUSS;
    cfg->width = 0.5;
    cfg->area = 400.0;
    cfg->rho_p = 6.0 / M_PI;
    cfg->d = 1.0;
    cfg->include_base = 0;
}

struct cg *cg_create(const struct cg_config *cfg, char **cause)
{
    const char *bad = NULL;
    if (!cfg)
        bad = "no configuration";
    else if (!isfinite(cfg->z0))
        bad = "z0 must be finite";
    else if (!(cfg->dz > 0) || !isfinite(cfg->dz))
        bad = "dz must be > 0";
    else if (cfg->nz < 3 || cfg->nz > 100000000)
        bad = "nz must be in [3, 1e8]";
    else if (cfg->kernel != CG_GAUSS && cfg->kernel != CG_LUCY && cfg->kernel != CG_SLAB)
        bad = "kernel must be CG_GAUSS, CG_LUCY or CG_SLAB";
    else if (cfg->kernel != CG_SLAB && (!(cfg->width > 0) || !isfinite(cfg->width)))
        bad = "width must be > 0 for the Gaussian and Lucy kernels";
    else if (!(cfg->area > 0) || !isfinite(cfg->area))
        bad = "area must be > 0";
    else if (!(cfg->rho_p > 0) || !isfinite(cfg->rho_p))
        bad = "rho_p must be > 0";
    else if (!(cfg->d > 0) || !isfinite(cfg->d))
        bad = "d must be > 0";
    else if (cfg->include_base != 0 && cfg->include_base != 1)
        bad = "include_base must be 0 or 1";
    if (bad) {
        if (cause) *cause = xasprintf("cg: bad configuration: %s", bad);
        return NULL;
    }

    struct cg *cg = xcalloc(1, sizeof *cg);
    cg->cfg = *cfg;
    cg->e0 = cfg->z0 - 0.5 * cfg->dz;
    struct kern *k = &cg->kern;
    k->type = cfg->kernel;
    k->c = cfg->kernel == CG_SLAB ? 0.0 : cfg->width;
    switch (cfg->kernel) {
    case CG_GAUSS:
        k->s = 3.0 * k->c;
        k->a = 1.0 / (sqrt(2.0) * k->c);
        k->h = 1.0 / (2.0 * erf(3.0 / sqrt(2.0)));
        k->e45 = exp(-4.5);
        cheb_fit(erf_over_x, k->cp);
        cheb_fit(exp_minus, k->cgs);
        k->faces = faces_gauss;
        break;
    case CG_LUCY:
        k->s = k->c;
        k->faces = faces_lucy;
        break;
    case CG_SLAB:
        k->s = 0.0;
        k->faces = faces_slab;
        break;
    }
    size_t nz = (size_t)cfg->nz;
    cg->acc = xcalloc(nz * NCH, sizeof *cg->acc);
    cg->step = xcalloc(nz * NST, sizeof *cg->step);
    cg->phi_a = xcalloc(nz + 1, sizeof(double));
    cg->psi_a = xcalloc(nz + 1, sizeof(double));
    cg->psi_b = xcalloc(nz + 1, sizeof(double));
    return cg;
}

void cg_destroy(struct cg *cg)
{
    if (!cg) return;
    free(cg->psi_b);
    free(cg->psi_a);
    free(cg->phi_a);
    free(cg->step);
    free(cg->acc);
    free(cg);
}

const struct cg_config *cg_config_of(const struct cg *cg) { return &cg->cfg; }
const char *cg_errmsg(const struct cg *cg) { return cg->err; }
long cg_snapshots(const struct cg *cg) { return cg->nsnap; }
double cg_lost_fraction(const struct cg *cg) { return cg->mtot > 0 ? cg->mlost / cg->mtot : 0.0; }

void cg_end_snapshot(struct cg *cg)
{
    cg->nsnap++;
    cg->open = 0;
}

void cg_reset(struct cg *cg)
{
    size_t nz = (size_t)cg->cfg.nz;
    memset(cg->acc, 0, nz * NCH * sizeof *cg->acc);
    memset(cg->step, 0, nz * NST * sizeof *cg->step);
    cg->nsnap = 0;
    cg->mtot = cg->mlost = 0.0;
    cg->open = 0;
    cg->err[0] = '\0';
}

/* ---- accumulation ------------------------------------------------------------------------------------- */

/* One grain: mass, momentum, kinetic, mass-below channels; volume too unless slab mode (caps, below). */
static void add_grain(struct cg *cg, double z, double m, double vol, double vx, double vy, double vz)
{
    const struct kern *k = &cg->kern;
    const double dz = cg->cfg.dz;
    const int nz = cg->cfg.nz;
    int f0, f1;
    face_range(cg, z - k->s, z + k->s, &f0, &f1);
    double *phi = cg->phi_a, *psit = cg->psi_a;
    k->faces(k, cg->e0, dz, z, f0, f1, phi, psit);

    cg->mtot += m;
    cg->mlost += m * (phi[f0] + (1.0 - phi[f1]));
    const double volw = k->type == CG_SLAB ? 0.0 : vol;
    const double mx = m * vx, my = m * vy, mz = m * vz;
    for (int c = f0; c < f1; c++) {
        double w = phi[c + 1] - phi[c];
        double p = (psit[c + 1] - psit[c]) + ramp_diff(cg, c, z);
        double *a = cg->acc + (size_t)c * NCH;
        a[CH_M] += m * w;
        a[CH_V] += volw * w;
        a[CH_JX] += mx * w;
        a[CH_JY] += my * w;
        a[CH_JZ] += mz * w;
        a[CH_KXX] += mx * vx * w;
        a[CH_KYY] += my * vy * w;
        a[CH_KZZ] += mz * vz * w;
        a[CH_KXZ] += mx * vz * w;
        a[CH_KYZ] += my * vz * w;
        a[CH_B] += m * p;
    }
    if (f1 < nz) cg->step[(size_t)f1 * NST + ST_B] += m * dz;

    if (k->type == CG_SLAB && vol > 0) {
        double R = cbrt(3.0 * vol / (4.0 * M_PI));
        face_range(cg, z - R, z + R, &f0, &f1);
        faces_cap(R, cg->e0, dz, z, f0, f1, phi);
        for (int c = f0; c < f1; c++) cg->acc[(size_t)c * NCH + CH_V] += vol * (phi[c + 1] - phi[c]);
    }
}

int cg_add_grains(struct cg *cg, size_t n, const double *z, const double *m, const double *vol, const double *vx,
                  const double *vy, const double *vz, unsigned flags)
{
    if (n == 0) return CG_OK;
    if (!z || !m || !vol) {
        set_err(cg, "cg_add_grains: z, m and vol are required");
        return CG_EINVAL;
    }
    if ((flags & CG_BASE) && !cg->cfg.include_base) return CG_OK;
    for (size_t i = 0; i < n; i++) {
        int ok = isfinite(z[i]) && isfinite(m[i]) && m[i] >= 0 && isfinite(vol[i]) && vol[i] >= 0 &&
                 (!vx || isfinite(vx[i])) && (!vy || isfinite(vy[i])) && (!vz || isfinite(vz[i]));
        if (!ok) {
            set_err(cg, "cg_add_grains: grain %zu has a non-finite or negative value (z %g, m %g, vol %g)", i,
                    z[i], m[i], vol[i]);
            return CG_EINVAL;
        }
    }
    cg->open = 1;
    for (size_t i = 0; i < n; i++)
        add_grain(cg, z[i], m[i], vol[i], vx ? vx[i] : 0.0, vy ? vy[i] : 0.0, vz ? vz[i] : 0.0);
    return CG_OK;
}

/* One pair: sigma^c_az cell sums += f_a [dPsi(e - z_j) - dPsi(e - z_i)] over the union of the supports.
 * dPsi = dPsit + d ramp; the ramp parts combine into the signed length of the segment [z_j, z_i] inside
 * the cell (the slab formula), computed by clamping so that it is exactly zero outside the segment. */
static void add_pair(struct cg *cg, double zi, double zj, double fx, double fy, double fz)
{
    const struct kern *k = &cg->kern;
    const double dz = cg->cfg.dz, e0 = cg->e0;
    double lo = fmin(zi, zj), hi = fmax(zi, zj), sgn = zi > zj ? 1.0 : -1.0;
    if (lo == hi) return; /* a horizontal pair transmits nothing across horizontal planes */
    int f0, f1;
    face_range(cg, lo - k->s, hi + k->s, &f0, &f1);
    if (f0 >= f1) return;
    double *pi = cg->psi_a, *pj = cg->psi_b;
    if (k->type != CG_SLAB) {
        k->faces(k, e0, dz, zi, f0, f1, NULL, pi);
        k->faces(k, e0, dz, zj, f0, f1, NULL, pj);
    }
    for (int c = f0; c < f1; c++) {
        double a = clamp(e0 + c * dz, lo, hi), b = clamp(e0 + (c + 1) * dz, lo, hi);
        double p = sgn * (b - a);
        if (k->type != CG_SLAB) p += (pj[c + 1] - pj[c]) - (pi[c + 1] - pi[c]);
        double *acc = cg->acc + (size_t)c * NCH;
        acc[CH_CX] += fx * p;
        acc[CH_CY] += fy * p;
        acc[CH_CZ] += fz * p;
    }
}

static int pair_ok(double zi, double zj, const double *f)
{
    return isfinite(zi) && isfinite(zj) && isfinite(f[0]) && isfinite(f[1]) && isfinite(f[2]);
}

int cg_add_contact(struct cg *cg, double zi, double zj, const double f[3])
{
    if (!f || !pair_ok(zi, zj, f)) {
        set_err(cg, "cg_add_contact: non-finite height or force");
        return CG_EINVAL;
    }
    cg->open = 1;
    add_pair(cg, zi, zj, f[0], f[1], f[2]);
    return CG_OK;
}

int cg_add_contacts(struct cg *cg, size_t n, const double *zi, const double *zj, const double *f)
{
    if (n == 0) return CG_OK;
    if (!zi || !zj || !f) {
        set_err(cg, "cg_add_contacts: zi, zj and f are required");
        return CG_EINVAL;
    }
    for (size_t p = 0; p < n; p++)
        if (!pair_ok(zi[p], zj[p], f + 3 * p)) {
            set_err(cg, "cg_add_contacts: pair %zu has a non-finite height or force", p);
            return CG_EINVAL;
        }
    cg->open = 1;
    for (size_t p = 0; p < n; p++) add_pair(cg, zi[p], zj[p], f[3 * p], f[3 * p + 1], f[3 * p + 2]);
    return CG_OK;
}

/* Net force route: sigma^c(z) = -(1/A) sum_i F_i Phi(z - z_i); cell average of Phi = dPsi/dz, and every
 * cell above the support gets -F_i (step channels). */
int cg_add_net_forces(struct cg *cg, size_t n, const double *z, const double *F)
{
    if (n == 0) return CG_OK;
    if (!z || !F) {
        set_err(cg, "cg_add_net_forces: z and F are required");
        return CG_EINVAL;
    }
    for (size_t i = 0; i < n; i++)
        if (!pair_ok(z[i], z[i], F + 3 * i)) {
            set_err(cg, "cg_add_net_forces: grain %zu has a non-finite height or force", i);
            return CG_EINVAL;
        }
    cg->open = 1;
    const struct kern *k = &cg->kern;
    const double dz = cg->cfg.dz;
    const int nz = cg->cfg.nz;
    double *psit = cg->psi_a;
    for (size_t i = 0; i < n; i++) {
        double fx = -F[3 * i], fy = -F[3 * i + 1], fz = -F[3 * i + 2];
        int f0, f1;
        face_range(cg, z[i] - k->s, z[i] + k->s, &f0, &f1);
        k->faces(k, cg->e0, dz, z[i], f0, f1, NULL, psit);
        for (int c = f0; c < f1; c++) {
            double p = (psit[c + 1] - psit[c]) + ramp_diff(cg, c, z[i]);
            double *a = cg->acc + (size_t)c * NCH;
            a[CH_CX] += fx * p;
            a[CH_CY] += fy * p;
            a[CH_CZ] += fz * p;
        }
        if (f1 < nz) {
            double *s = cg->step + (size_t)f1 * NST;
            s[ST_CX] += fx * dz;
            s[ST_CY] += fy * dz;
            s[ST_CZ] += fz * dz;
        }
    }
    return CG_OK;
}

/* ---- output ------------------------------------------------------------------------------------------- */

#define FIELD(nm, un, wh, mem) {nm, un, wh, offsetof(struct cg_profile, mem)}
static const struct cg_field fields[] = {
    FIELD("z", "d", "node height (cell centre)", z),
    FIELD("rho", "m/d^3", "mass density, cell average of the smoothed field", rho),
    FIELD("phi", "1", "volume fraction", phi),
    FIELD("v_x", "(g d)^1/2", "mass-weighted mean velocity <j_x>/<rho>", vx),
    FIELD("v_y", "(g d)^1/2", "mass-weighted mean velocity <j_y>/<rho>", vy),
    FIELD("v_z", "(g d)^1/2", "mass-weighted mean velocity <j_z>/<rho>", vz),
    FIELD("m_above", "m/d^2", "smoothed mass per unit area above z", m_above),
    FIELD("sigma_xz_c", "m g/d^2", "contact stress, method of planes, compressive positive", sxz_c),
    FIELD("sigma_yz_c", "m g/d^2", "contact stress, method of planes, compressive positive", syz_c),
    FIELD("sigma_zz_c", "m g/d^2", "contact stress, method of planes, compressive positive", szz_c),
    FIELD("sigma_xz_k", "m g/d^2", "kinetic stress about the time-averaged velocity", sxz_k),
    FIELD("sigma_yz_k", "m g/d^2", "kinetic stress about the time-averaged velocity", syz_k),
    FIELD("sigma_zz_k", "m g/d^2", "kinetic stress about the time-averaged velocity", szz_k),
    FIELD("sigma_zz", "m g/d^2", "total normal stress (contact + kinetic)", szz),
    FIELD("sigma_yz", "m g/d^2", "total transverse shear stress (should vanish)", syz),
    FIELD("tau_xz_c", "m g/d^2", "contact shear stress -sigma_xz_c", tau_c),
    FIELD("tau_xz_k", "m g/d^2", "kinetic shear stress -sigma_xz_k", tau_k),
    FIELD("tau_xz", "m g/d^2", "total shear stress -sigma_xz, positive downslope", tau),
    FIELD("gamma_dot", "(g/d)^1/2", "shear rate dv_x/dz, centred differences", gdot),
    FIELD("mu", "1", "tau_xz / sigma_zz", mu),
    FIELD("I", "1", "inertial number |gamma_dot| d / sqrt(sigma_zz / rho_p)", inertial),
    FIELD("C_eff", "1", "effective cohesion number Nc_eff / (sigma_zz d^2)", c_eff),
    FIELD("v_rms_x", "(g d)^1/2", "r.m.s. velocity fluctuation about v_x", vrms_x),
    FIELD("v_rms_y", "(g d)^1/2", "r.m.s. velocity fluctuation about v_y", vrms_y),
    FIELD("v_rms_z", "(g d)^1/2", "r.m.s. velocity fluctuation about v_z", vrms_z),
};
#undef FIELD
#define NFIELD (sizeof fields / sizeof fields[0])

const struct cg_field *cg_fields(size_t *n)
{
    *n = NFIELD;
    return fields;
}

double *cg_field_data(const struct cg_profile *p, const struct cg_field *f)
{
    double *const *slot = (double *const *)((const char *)p + f->offset);
    return *slot;
}

struct cg_profile *cg_profile_create(size_t nz)
{
    struct cg_profile *p = xcalloc(1, sizeof *p);
    double *block = xcalloc(NFIELD * (nz ? nz : 1), sizeof(double));
    p->nz = nz;
    for (size_t i = 0; i < NFIELD; i++) {
        double **slot = (double **)((char *)p + fields[i].offset);
        *slot = block + i * nz;
    }
    return p;
}

void cg_profile_destroy(struct cg_profile *p)
{
    if (!p) return;
    free(p->z); /* fields[0] is z, at the start of the block: it owns the block */
    free(p);
}

void cg_shear_rate(size_t n, double dz, const double *v, double *gdot)
{
    for (size_t k = 0; k < n; k++) {
        int has_lo = k > 0 && isfinite(v[k - 1]), has_hi = k + 1 < n && isfinite(v[k + 1]);
        if (!isfinite(v[k]))
            gdot[k] = NAN;
        else if (has_lo && has_hi)
            gdot[k] = (v[k + 1] - v[k - 1]) / (2.0 * dz);
        else if (has_hi)
            gdot[k] = (v[k + 1] - v[k]) / dz;
        else if (has_lo)
            gdot[k] = (v[k] - v[k - 1]) / dz;
        else
            gdot[k] = NAN;
    }
}

int cg_get_profile(struct cg *cg, double nc_eff, struct cg_profile *p)
{
    const struct cg_config *cfg = &cg->cfg;
    size_t nz = (size_t)cfg->nz;
    if (!p || p->nz != nz) {
        set_err(cg, "cg_get_profile: profile has %zu nodes, the grid %zu", p ? p->nz : 0, nz);
        return CG_EINVAL;
    }
    if (cg->open) {
        set_err(cg, "cg_get_profile: a snapshot is open; call cg_end_snapshot first");
        return CG_EOPEN;
    }
    if (cg->nsnap <= 0) {
        set_err(cg, "cg_get_profile: no closed snapshot to average");
        return CG_EEMPTY;
    }
    if (!isfinite(nc_eff)) {
        set_err(cg, "cg_get_profile: Nc_eff is not finite");
        return CG_EINVAL;
    }
    const double ns = (double)cg->nsnap;
    const double inv = 1.0 / (cfg->area * cfg->dz * ns);
    const double mtot = cg->mtot / (cfg->area * ns);
    double sb = 0, sx = 0, sy = 0, szc = 0; /* running sums of the step channels */
    for (size_t k = 0; k < nz; k++) {
        const double *a = cg->acc + k * NCH, *s = cg->step + k * NST;
        sb += s[ST_B];
        sx += s[ST_CX];
        sy += s[ST_CY];
        szc += s[ST_CZ];
        p->z[k] = cfg->z0 + (double)k * cfg->dz;
        double rho = a[CH_M] * inv;
        p->rho[k] = rho;
        p->phi[k] = a[CH_V] * inv;
        p->m_above[k] = mtot - (a[CH_B] + sb) * inv;
        p->sxz_c[k] = (a[CH_CX] + sx) * inv;
        p->syz_c[k] = (a[CH_CY] + sy) * inv;
        p->szz_c[k] = (a[CH_CZ] + szc) * inv;
        if (rho > 0) {
            double jx = a[CH_JX] * inv, jy = a[CH_JY] * inv, jz = a[CH_JZ] * inv;
            p->vx[k] = jx / rho;
            p->vy[k] = jy / rho;
            p->vz[k] = jz / rho;
            double kxx = a[CH_KXX] * inv - jx * jx / rho;
            double kyy = a[CH_KYY] * inv - jy * jy / rho;
            double kzz = a[CH_KZZ] * inv - jz * jz / rho;
            p->sxz_k[k] = a[CH_KXZ] * inv - jx * jz / rho;
            p->syz_k[k] = a[CH_KYZ] * inv - jy * jz / rho;
            p->szz_k[k] = kzz;
            p->vrms_x[k] = sqrt(fmax(kxx, 0.0) / rho);
            p->vrms_y[k] = sqrt(fmax(kyy, 0.0) / rho);
            p->vrms_z[k] = sqrt(fmax(kzz, 0.0) / rho);
        } else {
            p->vx[k] = p->vy[k] = p->vz[k] = NAN;
            p->sxz_k[k] = p->syz_k[k] = p->szz_k[k] = 0.0;
            p->vrms_x[k] = p->vrms_y[k] = p->vrms_z[k] = NAN;
        }
        p->szz[k] = p->szz_c[k] + p->szz_k[k];
        p->syz[k] = p->syz_c[k] + p->syz_k[k];
        p->tau_c[k] = -p->sxz_c[k];
        p->tau_k[k] = -p->sxz_k[k];
        p->tau[k] = p->tau_c[k] + p->tau_k[k];
    }
    cg_shear_rate(nz, cfg->dz, p->vx, p->gdot);
    for (size_t k = 0; k < nz; k++) {
        double szz = p->szz[k];
        if (szz > 0) {
            p->mu[k] = p->tau[k] / szz;
            p->inertial[k] = fabs(p->gdot[k]) * cfg->d / sqrt(szz / cfg->rho_p);
            p->c_eff[k] = nc_eff / (szz * cfg->d * cfg->d);
        } else {
            p->mu[k] = p->inertial[k] = p->c_eff[k] = NAN;
        }
    }
    p->snapshots = cg->nsnap;
    p->nc_eff = nc_eff;
    return CG_OK;
}

/* ---- state -------------------------------------------------------------------------------------------- */

size_t cg_state_size(const struct cg *cg) { return STATE_HEADER + (size_t)cg->cfg.nz * (NCH + NST); }

static void header(const struct cg *cg, double *h)
{
    const struct cg_config *c = &cg->cfg;
    h[0] = STATE_MAGIC;
    h[1] = STATE_VERSION;
    h[2] = c->nz;
    h[3] = c->z0;
    h[4] = c->dz;
    h[5] = (double)c->kernel;
    h[6] = c->width;
    h[7] = c->area;
    h[8] = c->rho_p;
    h[9] = c->d;
    h[10] = c->include_base;
    h[11] = (double)cg->nsnap;
    h[12] = cg->mtot;
    h[13] = cg->mlost;
}

int cg_state_export(struct cg *cg, double *buf, size_t n)
{
    if (n != cg_state_size(cg) || !buf) {
        set_err(cg, "cg_state_export: buffer of %zu doubles, need %zu", n, cg_state_size(cg));
        return CG_ESTATE;
    }
    if (cg->open) {
        set_err(cg, "cg_state_export: a snapshot is open; call cg_end_snapshot first");
        return CG_EOPEN;
    }
    size_t nz = (size_t)cg->cfg.nz;
    header(cg, buf);
    memcpy(buf + STATE_HEADER, cg->acc, nz * NCH * sizeof(double));
    memcpy(buf + STATE_HEADER + nz * NCH, cg->step, nz * NST * sizeof(double));
    return CG_OK;
}

int cg_state_import(struct cg *cg, const double *buf, size_t n)
{
    static const char *names[] = {"magic", "version", "nz", "z0", "dz", "kernel", "width", "area", "rho_p", "d",
                                  "include_base"};
    if (!buf || n != cg_state_size(cg)) {
        set_err(cg, "cg_state_import: state of %zu doubles, this grid needs %zu", n, cg_state_size(cg));
        return CG_ESTATE;
    }
    double h[STATE_HEADER];
    header(cg, h);
    for (int i = 0; i <= 10; i++)
        if (memcmp(&h[i], &buf[i], sizeof(double)) != 0) {
            set_err(cg, "cg_state_import: %s differs (state %.17g, handle %.17g)", names[i], buf[i], h[i]);
            return CG_ESTATE;
        }
    double ns = buf[11];
    if (!(ns >= 0) || ns != floor(ns) || ns > 9e15 || !isfinite(buf[12]) || !isfinite(buf[13])) {
        set_err(cg, "cg_state_import: corrupt counters (snapshots %g)", ns);
        return CG_ESTATE;
    }
    size_t nz = (size_t)cg->cfg.nz;
    for (size_t i = STATE_HEADER; i < n; i++)
        if (!isfinite(buf[i])) {
            set_err(cg, "cg_state_import: non-finite sum at position %zu", i);
            return CG_ESTATE;
        }
    cg->nsnap = (long)ns;
    cg->mtot = buf[12];
    cg->mlost = buf[13];
    memcpy(cg->acc, buf + STATE_HEADER, nz * NCH * sizeof(double));
    memcpy(cg->step, buf + STATE_HEADER + nz * NCH, nz * NST * sizeof(double));
    cg->open = 0;
    return CG_OK;
}
