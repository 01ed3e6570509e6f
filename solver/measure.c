/* measure.c: see measure.h for the definitions; docs/coarse-graining.md for the reasoning behind them. */
#include "measure.h"

#include "cg.h"
#include "util.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

const char *measure_strerror(int code)
{
    switch (code) {
    case MEASURE_OK: return "ok";
    case MEASURE_EINVAL: return "invalid argument";
    case MEASURE_ENOSURF: return "no free surface";
    case MEASURE_ETHIN: return "bulk window empty";
    case MEASURE_EFLAT: return "degenerate (flat) profile";
    case MEASURE_EFEW: return "too few points";
    default: return "unknown measure status";
    }
}

void measure_opts_default(struct measure_opts *o)
{
    o->z_base = 0.0;
    o->excl_base = 3.0;
    o->excl_surf = 3.0;
    o->plug_frac = 0.05;
    o->plug_abs = 0.0;
    o->plug_hmin = 1.0;
    o->plug_skip = 0.5;
}

void measure_opts_flow(struct measure_opts *o, double base_top, double H)
{
    measure_opts_default(o);
    o->z_base = base_top;
    o->excl_base = o->excl_surf = fmin(o->excl_base, 0.2 * H);
}

static int fail(char **cause, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char **cause, int code, const char *fmt, ...)
{
    if (cause) {
        va_list ap;
        va_start(ap, fmt);
        char *s = NULL;
        if (vasprintf(&s, fmt, ap) < 0) s = NULL;
        va_end(ap);
        *cause = s ? s : xstrdup(measure_strerror(code));
    }
    return code;
}

/* z strictly increasing and finite. */
static int grid_ok(size_t n, const double *z)
{
    if (!z || n < 3) return 0;
    for (size_t k = 0; k < n; k++)
        if (!isfinite(z[k]) || (k > 0 && !(z[k] > z[k - 1]))) return 0;
    return 1;
}

int measure_interp(size_t n, const double *z, const double *f, double zq, double *out)
{
    if (!z || !f || n < 2 || !(zq >= z[0] && zq <= z[n - 1])) return MEASURE_EINVAL;
    size_t k = 0;
    while (k + 2 < n && z[k + 1] <= zq) k++; /* z[k] <= zq <= z[k+1] */
    double a = f[k], b = f[k + 1];
    if (isfinite(a) && isfinite(b)) {
        double t = (zq - z[k]) / (z[k + 1] - z[k]);
        *out = a + t * (b - a);
    } else if (isfinite(a))
        *out = a;
    else if (isfinite(b))
        *out = b;
    else
        return MEASURE_EINVAL;
    return MEASURE_OK;
}

/* ---- free surface ------------------------------------------------------------------------------------- */

/* Highest crossing of phi = half: first node from the top with phi >= half, above z_base. Returns 0 if
 * none, -1 if the top node itself is >= half (surface beyond the grid), 1 with *zs set. */
static int half_point(size_t n, const double *z, const double *phi, double zb, double half, double *zs)
{
    for (size_t j = n; j-- > 0;) {
        if (z[j] < zb) break;
        if (!(phi[j] >= half)) continue;
        if (j == n - 1) return -1;
        double a = phi[j], b = isfinite(phi[j + 1]) ? phi[j + 1] : 0.0;
        *zs = a > b ? z[j] + (a - half) / (a - b) * (z[j + 1] - z[j]) : z[j];
        return 1;
    }
    return 0;
}

int measure_surface(size_t n, const double *z, const double *phi, const double *vx, const struct measure_opts *o,
                    struct measure_surface *out, char **cause)
{
    *out = (struct measure_surface){0};
    if (!grid_ok(n, z) || !phi || !o) return fail(cause, MEASURE_EINVAL, "measure_surface: bad grid or arguments");
    double ref = 0;
    for (size_t k = 0; k < n; k++)
        if (z[k] >= o->z_base && isfinite(phi[k]) && phi[k] > ref) ref = phi[k];
    if (!(ref > 0)) return fail(cause, MEASURE_ENOSURF, "measure_surface: phi is nowhere positive above z_base %g", o->z_base);

    double zs = 0, pb = ref;
    int nb = 0, it = 0, conv = 0;
    for (it = 1; it <= 50; it++) {
        double zs_new;
        int h = half_point(n, z, phi, o->z_base, 0.5 * pb, &zs_new);
        if (h < 0)
            return fail(cause, MEASURE_ENOSURF, "measure_surface: phi >= phi_bulk/2 at the top node z = %g: the grid "
                        "does not reach the free surface", z[n - 1]);
        if (h == 0) return fail(cause, MEASURE_ENOSURF, "measure_surface: no node with phi >= %g", 0.5 * pb);
        double lo = o->z_base + o->excl_base, hi = zs_new - o->excl_surf, sum = 0;
        nb = 0;
        for (size_t k = 0; k < n; k++)
            if (z[k] >= lo && z[k] <= hi && isfinite(phi[k])) {
                sum += phi[k];
                nb++;
            }
        if (nb == 0)
            return fail(cause, MEASURE_ETHIN, "measure_surface: no node in the bulk window [%g, %g] (z_s %g)", lo, hi,
                        zs_new);
        double pb_new = sum / nb;
        int done = it > 1 && fabs(zs_new - zs) < 1e-12;
        zs = zs_new;
        if (done) {
            conv = 1;
            break;
        }
        pb = pb_new;
    }
    if (it > 50) it = 50;
    out->z_s = zs;
    out->phi_bulk = pb;
    out->n_bulk = nb;
    out->iterations = it;
    out->converged = conv;
    out->v_s = 0;
    if (vx && measure_interp(n, z, vx, zs, &out->v_s) != MEASURE_OK) {
        *out = (struct measure_surface){0};
        return fail(cause, MEASURE_EINVAL, "measure_surface: v_x undefined at z_s");
    }
    return MEASURE_OK;
}

/* ---- plug --------------------------------------------------------------------------------------------- */

int measure_plug(size_t n, const double *z, const double *gdot, const double *tau, const double *szz, double z_s,
                 const struct measure_opts *o, struct measure_plug *out, char **cause)
{
    *out = (struct measure_plug){0};
    if (!grid_ok(n, z) || !gdot || !tau || !szz || !o || !(z_s >= z[0] && z_s <= z[n - 1]) ||
        !(o->plug_frac >= 0) || !(o->plug_abs >= 0) || !isfinite(o->plug_hmin) || !(o->plug_skip >= 0))
        return fail(cause, MEASURE_EINVAL, "measure_plug: bad grid, arguments or z_s %g", z_s);
    double ztop = z_s - o->plug_skip > z[0] ? z_s - o->plug_skip : z[0];
    double gmax = 0;
    for (int pass = 0; pass < 2 && !(gmax > 0); pass++) {
        double lo = pass == 0 ? o->z_base + o->excl_base : o->z_base; /* thin layers: whole layer */
        for (size_t k = 0; k < n; k++)
            if (z[k] >= lo && z[k] <= ztop && isfinite(gdot[k]) && gdot[k] > gmax) gmax = gdot[k];
    }
    if (!(gmax > 0)) return fail(cause, MEASURE_EFLAT, "measure_plug: no positive shear rate below z = %g", ztop);
    double th = fmax(o->plug_frac * gmax, o->plug_abs);

    double zprev = ztop, gprev = NAN, zy = NAN;
    if (measure_interp(n, z, gdot, ztop, &gprev) != MEASURE_OK) gprev = NAN;
    if (isfinite(gprev) && gprev > th) zy = ztop;
    for (size_t j = n; isnan(zy) && j-- > 0;) {
        if (z[j] >= ztop || !isfinite(gdot[j])) continue;
        if (z[j] < o->z_base) break;
        if (gdot[j] > th) {
            zy = isfinite(gprev) ? z[j] + (gdot[j] - th) / (gdot[j] - gprev) * (zprev - z[j]) : z[j];
            break;
        }
        zprev = z[j];
        gprev = gdot[j];
    }
    if (isnan(zy))
        return fail(cause, MEASURE_EFLAT, "measure_plug: shear rate never exceeds %g between z_base and z_s", th);
    out->gdot_max = gmax;
    out->gdot_th = th;
    out->z_y = zy;
    out->h_c = z_s - zy;
    out->has_plug = out->h_c >= o->plug_hmin;
    if (!out->has_plug) out->h_c = 0;
    if (measure_interp(n, z, tau, zy, &out->tau_y) != MEASURE_OK ||
        measure_interp(n, z, szz, zy, &out->sigma_y) != MEASURE_OK) {
        *out = (struct measure_plug){0};
        return fail(cause, MEASURE_EINVAL, "measure_plug: stresses undefined at the yield point z = %g", zy);
    }
    return MEASURE_OK;
}

/* ---- Bagnold fit -------------------------------------------------------------------------------------- */

struct fitpts {
    size_t n;
    const double *zeta, *v;
    double svv;
};

static double bag_g(double H, double zeta)
{
    double r = H - zeta;
    return H * sqrt(H) - (r > 0 ? r * sqrt(r) : 0.0);
}

/* Residual sum of squares at H with the optimal A (returned in *A). */
static double bag_sse(const struct fitpts *p, double H, double *A)
{
    double sgg = 0, svg = 0;
    for (size_t i = 0; i < p->n; i++) {
        double g = bag_g(H, p->zeta[i]);
        sgg += g * g;
        svg += p->v[i] * g;
    }
    double a = sgg > 0 ? svg / sgg : 0.0;
    if (A) *A = a;
    double sse = 0;
    for (size_t i = 0; i < p->n; i++) {
        double r = p->v[i] - a * bag_g(H, p->zeta[i]);
        sse += r * r;
    }
    return sse;
}

int measure_bagnold(size_t n, const double *z, const double *vx, double z_b, double z_lo, double z_hi,
                    struct measure_bagnold *out, char **cause)
{
    *out = (struct measure_bagnold){0};
    if (!grid_ok(n, z) || !vx || !isfinite(z_b) || !(z_lo <= z_hi))
        return fail(cause, MEASURE_EINVAL, "measure_bagnold: bad grid or window [%g, %g]", z_lo, z_hi);
    double *zeta = xmalloc(2 * n * sizeof *zeta), *v = zeta + n;
    size_t m = 0;
    double ztop = -INFINITY, mean = 0, svv = 0;
    for (size_t k = 0; k < n; k++)
        if (z[k] >= z_lo && z[k] <= z_hi && isfinite(vx[k])) {
            zeta[m] = z[k] - z_b;
            v[m] = vx[k];
            ztop = fmax(ztop, zeta[m]);
            mean += v[m];
            svv += v[m] * v[m];
            m++;
        }
    int rc = MEASURE_OK;
    if (m < 3) {
        rc = fail(cause, MEASURE_EFEW, "measure_bagnold: %zu finite points in [%g, %g]", m, z_lo, z_hi);
        goto done;
    }
    if (!(ztop > 0)) {
        rc = fail(cause, MEASURE_EINVAL, "measure_bagnold: window [%g, %g] lies below z_b %g", z_lo, z_hi, z_b);
        goto done;
    }
    mean /= (double)m;
    double sst = 0;
    for (size_t i = 0; i < m; i++) sst += (v[i] - mean) * (v[i] - mean);
    if (!(svv > 0) || sst <= 1e-24 * svv) {
        rc = fail(cause, MEASURE_EFLAT, "measure_bagnold: flat profile (variance %g), no fit", sst / (double)m);
        goto done;
    }
    struct fitpts P = {m, zeta, v, svv};
    enum { NS = 400 };
    double hlo = 0.5 * ztop, hhi = 20.0 * ztop, q = pow(hhi / hlo, 1.0 / (NS - 1));
    int best = 0;
    double bsse = INFINITY;
    for (int i = 0; i < NS; i++) {
        double s = bag_sse(&P, hlo * pow(q, i), NULL);
        if (s < bsse) {
            bsse = s;
            best = i;
        }
    }
    /* golden section on [H_{best-1}, H_{best+1}] */
    double a = hlo * pow(q, best > 0 ? best - 1 : 0), b = hlo * pow(q, best < NS - 1 ? best + 1 : NS - 1);
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - gr * (b - a), d = a + gr * (b - a);
    double fc = bag_sse(&P, c, NULL), fd = bag_sse(&P, d, NULL);
    for (int it = 0; it < 200 && (b - a) > 1e-10 * b; it++) {
        if (fc < fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = bag_sse(&P, c, NULL);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = bag_sse(&P, d, NULL);
        }
    }
    double H = 0.5 * (a + b), A;
    double sse = bag_sse(&P, H, &A);
    if (sse > bsse) { /* refinement cannot lose to the scan, but be sure */
        H = hlo * pow(q, best);
        sse = bag_sse(&P, H, &A);
    }
    out->A = A;
    out->H = H;
    out->r2 = 1.0 - sse / sst;
    out->n_points = (int)m;
    out->at_bound = best == 0 || best == NS - 1;
done:
    free(zeta);
    return rc;
}

/* ---- steadiness --------------------------------------------------------------------------------------- */

int measure_steady(size_t n, const double *x, size_t k, double rtol, double *spread)
{
    if (spread) *spread = INFINITY;
    if (!x || k < 2 || !(rtol >= 0)) return -1;
    if (n < k) return 0;
    double lo = INFINITY, hi = -INFINITY, mean = 0;
    for (size_t i = n - k; i < n; i++) {
        if (!isfinite(x[i])) return -1;
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
        mean += x[i];
    }
    mean /= (double)k;
    double sp = hi == lo ? 0.0 : (mean != 0 ? (hi - lo) / fabs(mean) : INFINITY);
    if (spread) *spread = sp;
    return sp <= rtol;
}

/* ---- all together ------------------------------------------------------------------------------------- */

int measure_profile(const struct cg_profile *p, const struct measure_opts *o, struct measure_all *out,
                    char **cause)
{
    *out = (struct measure_all){0};
    out->bagnold_status = MEASURE_EINVAL;
    if (!p || !o) return fail(cause, MEASURE_EINVAL, "measure_profile: no profile or options");
    int rc = measure_surface(p->nz, p->z, p->phi, p->vx, o, &out->surf, cause);
    if (rc != MEASURE_OK) return rc;
    double zs = out->surf.z_s;
    out->bagnold_status = measure_bagnold(p->nz, p->z, p->vx, o->z_base, o->z_base + o->excl_base,
                                          zs - o->excl_surf, &out->bag, NULL);
    return measure_plug(p->nz, p->z, p->gdot, p->tau, p->szz, zs, o, &out->plug, cause);
}
