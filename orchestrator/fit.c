/* fit.c: see fit.h. Textbook weighted least squares (e.g. Press et al., Numerical Recipes §15.2, and any
 * regression text for the prediction variance), written with centred two-pass sums. */
#include "fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

const char *fit_status_name(int status)
{
    switch (status) {
    case FIT_OK:
        return "ok";
    case FIT_EXACT:
        return "exact_no_errors";
    case FIT_TOO_FEW:
        return "not_enough_data";
    case FIT_DEGENERATE:
        return "x_does_not_vary";
    }
    return "unknown";
}

static int usable(const double *x, const double *y, const double *w, size_t i)
{
    return isfinite(x[i]) && isfinite(y[i]) && (!w || (isfinite(w[i]) && w[i] > 0));
}

static void line_clear(struct fit_line *f, int proportional)
{
    f->status = FIT_TOO_FEW;
    f->n = 0;
    f->intercept = f->slope = f->se_intercept = f->se_slope = f->cov = NAN;
    f->r2 = f->s = f->rss = f->tss = NAN;
    f->wsum = 0;
    f->xbar = f->sxx = NAN;
    f->proportional = proportional;
}

/* residual and total sums of squares once intercept and slope are set; TSS about the weighted mean of y */
static void sums_of_squares(const double *x, const double *y, const double *w, size_t n, struct fit_line *f,
                            double ybar)
{
    double rss = 0, tss = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(x, y, w, i)) continue;
        double wi = w ? w[i] : 1.0;
        double r = y[i] - (f->intercept + f->slope * x[i]);
        rss += wi * r * r;
        tss += wi * (y[i] - ybar) * (y[i] - ybar);
    }
    f->rss = rss;
    f->tss = tss;
}

int fit_line(const double *x, const double *y, const double *w, size_t n, struct fit_line *f)
{
    line_clear(f, 0);
    double W = 0, sx = 0, sy = 0, xmax = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(x, y, w, i)) continue;
        double wi = w ? w[i] : 1.0;
        f->n++;
        W += wi;
        sx += wi * x[i];
        sy += wi * y[i];
        if (fabs(x[i]) > xmax) xmax = fabs(x[i]);
    }
    f->wsum = W;
    if (f->n < 2) return f->status = FIT_TOO_FEW;
    double xbar = sx / W, ybar = sy / W, sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(x, y, w, i)) continue;
        double wi = w ? w[i] : 1.0, dx = x[i] - xbar;
        sxx += wi * dx * dx;
        sxy += wi * dx * (y[i] - ybar);
    }
    f->xbar = xbar;
    f->sxx = sxx;
    /* all x equal up to rounding of the mean: relative test, so the units of x do not matter */
    double tiny = 1e-12 * xmax;
    if (!(sxx > W * tiny * tiny) || xmax == 0) return f->status = FIT_DEGENERATE;
    f->slope = sxy / sxx;
    f->intercept = ybar - f->slope * xbar;
    sums_of_squares(x, y, w, n, f, ybar);
    if (f->n == 2) {
        f->rss = f->tss = NAN;
        return f->status = FIT_EXACT;
    }
    double s2 = f->rss / (double)(f->n - 2);
    f->s = sqrt(s2);
    f->se_slope = sqrt(s2 / sxx);
    f->se_intercept = sqrt(s2 * (1.0 / W + xbar * xbar / sxx));
    f->cov = -xbar * s2 / sxx;
    f->r2 = f->tss > 0 ? 1.0 - f->rss / f->tss : NAN;
    return f->status = FIT_OK;
}

int fit_proportional(const double *x, const double *y, const double *w, size_t n, struct fit_line *f)
{
    line_clear(f, 1);
    double W = 0, sxx = 0, sxy = 0, sy = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(x, y, w, i)) continue;
        double wi = w ? w[i] : 1.0;
        f->n++;
        W += wi;
        sxx += wi * x[i] * x[i];
        sxy += wi * x[i] * y[i];
        sy += wi * y[i];
    }
    f->wsum = W;
    f->xbar = 0;
    f->sxx = sxx;
    if (f->n < 1) return f->status = FIT_TOO_FEW;
    if (!(sxx > 0)) return f->status = FIT_DEGENERATE;
    f->slope = sxy / sxx;
    f->intercept = 0;
    sums_of_squares(x, y, w, n, f, sy / W);
    if (f->n == 1) {
        f->rss = f->tss = NAN;
        return f->status = FIT_EXACT;
    }
    double s2 = f->rss / (double)(f->n - 1);
    f->s = sqrt(s2);
    f->se_slope = sqrt(s2 / sxx);
    f->se_intercept = 0;
    f->cov = 0;
    f->r2 = f->tss > 0 ? 1.0 - f->rss / f->tss : NAN;
    return f->status = FIT_OK;
}

double fit_line_eval(const struct fit_line *f, double x)
{
    return f->intercept + f->slope * x;
}

double fit_line_predict_se(const struct fit_line *f, double x, double w0)
{
    if (f->status != FIT_OK) return NAN;
    double s2 = f->s * f->s, inv_w0 = w0 > 0 ? 1.0 / w0 : 1.0;
    if (f->proportional) return sqrt(s2 * (inv_w0 + x * x / f->sxx));
    double dx = x - f->xbar;
    return sqrt(s2 * (inv_w0 + 1.0 / f->wsum + dx * dx / f->sxx));
}

int fit_power(const double *x, const double *y, size_t n, struct fit_power *p)
{
    double *lx = xcalloc(n ? n : 1, sizeof *lx), *ly = xcalloc(n ? n : 1, sizeof *ly);
    for (size_t i = 0; i < n; i++) {
        int ok = isfinite(x[i]) && isfinite(y[i]) && x[i] > 0 && y[i] > 0;
        lx[i] = ok ? log(x[i]) : NAN;
        ly[i] = ok ? log(y[i]) : NAN;
    }
    fit_line(lx, ly, NULL, n, &p->log);
    p->exponent = p->log.slope;
    p->prefactor = isfinite(p->log.intercept) ? exp(p->log.intercept) : NAN;
    free(lx);
    free(ly);
    return p->log.status;
}

void fit_trim_opts_default(struct fit_trim_opts *o)
{
    o->min_points = 3;
    o->k_sigma = 3.0;
    o->rel_floor = 0.03;
}

struct keyed {
    double key;
    size_t i;
};

static int by_key_desc(const void *a, const void *b)
{
    const struct keyed *p = a, *q = b;
    if (p->key != q->key) return p->key > q->key ? -1 : 1;
    return p->i < q->i ? -1 : p->i > q->i;
}

int fit_line_upper(const double *x, const double *y, size_t n, const struct fit_trim_opts *o,
                   unsigned char *used, struct fit_line *f)
{
    struct fit_trim_opts def;
    if (!o) {
        fit_trim_opts_default(&def);
        o = &def;
    }
    struct keyed *k = xcalloc(n ? n : 1, sizeof *k);
    double *xs = xcalloc(n ? n : 1, sizeof *xs), *ys = xcalloc(n ? n : 1, sizeof *ys);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        used[i] = 0;
        if (!usable(x, y, NULL, i)) continue;
        k[m].key = x[i];
        k[m].i = i;
        m++;
    }
    qsort(k, m, sizeof *k, by_key_desc);
    for (size_t j = 0; j < m; j++) {
        xs[j] = x[k[j].i];
        ys[j] = y[k[j].i];
    }
    size_t in = o->min_points < 1 ? 1 : o->min_points;
    if (in > m) in = m;
    fit_line(xs, ys, NULL, in, f);
    while (in < m) {
        double pred = fit_line_eval(f, xs[in]), tol;
        if (f->status == FIT_OK)
            tol = fmax(o->k_sigma * fit_line_predict_se(f, xs[in], 1.0), o->rel_floor * fabs(pred));
        else if (f->status == FIT_EXACT)
            tol = o->rel_floor * fabs(pred);
        else
            tol = INFINITY; /* no line yet (the points so far share one x): take the next one */
        if (!(fabs(ys[in] - pred) <= tol)) break;
        in++;
        fit_line(xs, ys, NULL, in, f);
    }
    for (size_t j = 0; j < in; j++)
        used[k[j].i] = 1;
    free(k);
    free(xs);
    free(ys);
    return f->status;
}

double fit_nc_eff_ab(double Nc, double kn, double Q, double a, double b)
{
    if (!(Nc >= 0) || !(kn > 0) || !(Q > 0) || !isfinite(Nc) || !isfinite(kn) || !isfinite(Q)) return NAN;
    if (Nc == 0) return 0;
    return Nc * pow(Nc / kn, a) / pow(Q, b);
}

/* fraction of the variance of t (centred) not in the span of the centred c1, c2 (either may be NULL or
 * constant); 0 when t itself is constant. Gram-Schmidt on centred copies. */
static double unexplained(const double *t, const double *c1, const double *c2, size_t n)
{
    double *e[2] = {NULL, NULL}, *r = xcalloc(n, sizeof *r);
    const double *cs[2] = {c1, c2};
    int ne = 0;
    double mt = 0, tmax = 0;
    for (size_t i = 0; i < n; i++) {
        mt += t[i] / (double)n;
        tmax = fmax(tmax, fabs(t[i]));
    }
    double tt = 0;
    for (size_t i = 0; i < n; i++) {
        r[i] = t[i] - mt;
        tt += r[i] * r[i];
    }
    double frac = 0, tiny = 1e-12 * tmax;
    if (!(tt > (double)n * tiny * tiny)) goto done; /* constant up to the rounding of its mean */
    for (int c = 0; c < 2; c++) {
        if (!cs[c]) continue;
        double *v = xcalloc(n, sizeof *v), mc = 0, vv0 = 0, vv = 0, cmax = 0;
        for (size_t i = 0; i < n; i++) {
            mc += cs[c][i] / (double)n;
            cmax = fmax(cmax, fabs(cs[c][i]));
        }
        for (size_t i = 0; i < n; i++) {
            v[i] = cs[c][i] - mc;
            vv0 += v[i] * v[i];
        }
        for (int k = 0; k < ne; k++) {
            double d = 0;
            for (size_t i = 0; i < n; i++)
                d += v[i] * e[k][i];
            for (size_t i = 0; i < n; i++)
                v[i] -= d * e[k][i];
        }
        for (size_t i = 0; i < n; i++)
            vv += v[i] * v[i];
        if (!(vv > 1e-18 * vv0) || !(vv0 > (double)n * 1e-24 * cmax * cmax)) {
            free(v);
            continue;
        }
        for (size_t i = 0; i < n; i++)
            v[i] /= sqrt(vv);
        e[ne++] = v;
    }
    for (int k = 0; k < ne; k++) {
        double d = 0;
        for (size_t i = 0; i < n; i++)
            d += r[i] * e[k][i];
        for (size_t i = 0; i < n; i++)
            r[i] -= d * e[k][i];
    }
    double rr = 0;
    for (size_t i = 0; i < n; i++)
        rr += r[i] * r[i];
    frac = rr / tt;
done:
    free(e[0]);
    free(e[1]);
    free(r);
    return frac;
}

/* the usable points of a collapse in log form */
struct logpts {
    size_t n;
    double *lnc, *lkn, *lq, *lvs, *lhc, *lx;
};

static void logpts_make(const double *Nc, const double *kn, const double *Q, const double *vs,
                        const double *hc, size_t n, struct logpts *p)
{
    size_t cap = n ? n : 1;
    p->n = 0;
    p->lnc = xcalloc(cap, sizeof(double));
    p->lkn = xcalloc(cap, sizeof(double));
    p->lq = xcalloc(cap, sizeof(double));
    p->lvs = xcalloc(cap, sizeof(double));
    p->lhc = xcalloc(cap, sizeof(double));
    p->lx = xcalloc(cap, sizeof(double));
    for (size_t i = 0; i < n; i++) {
        double v[5] = {Nc[i], kn[i], Q[i], vs[i], hc[i]};
        int ok = 1;
        for (int k = 0; k < 5; k++)
            ok = ok && isfinite(v[k]) && v[k] > 0;
        if (!ok) continue;
        p->lnc[p->n] = log(Nc[i]);
        p->lkn[p->n] = log(kn[i]);
        p->lq[p->n] = log(Q[i]);
        p->lvs[p->n] = log(vs[i]);
        p->lhc[p->n] = log(hc[i]);
        p->n++;
    }
}

static void logpts_free(struct logpts *p)
{
    free(p->lnc);
    free(p->lkn);
    free(p->lq);
    free(p->lvs);
    free(p->lhc);
    free(p->lx);
}

/* both log-space fits at (a, b): ln N_c^eff = ln N_c + a (ln N_c − ln k_n) − b ln Q */
static void fits_at(struct logpts *p, double a, double b, struct fit_line *fv, struct fit_line *fh)
{
    for (size_t i = 0; i < p->n; i++)
        p->lx[i] = p->lnc[i] + a * (p->lnc[i] - p->lkn[i]) - b * p->lq[i];
    fit_line(p->lx, p->lvs, NULL, p->n, fv);
    fit_line(p->lx, p->lhc, NULL, p->n, fh);
}

/* L(a, b) of fit.h from the two log-space fits; NaN when either is undefined */
static double loglik(const struct fit_line *fv, const struct fit_line *fh, size_t n)
{
    if (!isfinite(fv->r2) || !isfinite(fh->r2)) return NAN;
    double rv = fmax(fv->rss, 1e-12 * fv->tss), rh = fmax(fh->rss, 1e-12 * fh->tss);
    return (double)n * (log(rv) + log(rh));
}

void fit_collapse_at(const double *Nc, const double *kn, const double *Q, const double *vs, const double *hc,
                     size_t n, double a, double b, const struct fit_collapse *ref, struct fit_cell *cell)
{
    struct logpts p;
    struct fit_line fv, fh;
    logpts_make(Nc, kn, Q, vs, hc, n, &p);
    fits_at(&p, a, b, &fv, &fh);
    cell->a = a;
    cell->b = b;
    cell->r2_vs = fv.r2;
    cell->r2_hc = fh.r2;
    cell->r2_sum = fv.r2 + fh.r2;
    cell->lr = NAN;
    cell->in_region = 0;
    if (ref && ref->status == FIT_OK && p.n >= 3) {
        double L = loglik(&fv, &fh, p.n);
        cell->lr = isfinite(L) ? fmax(L - ref->L_min, 0.0) : NAN;
        cell->in_region = isfinite(cell->lr) && cell->lr <= ref->lr_crit; /* ref's threshold: NaN, none */
    }
    logpts_free(&p);
}

static double grid_at(double lo, double hi, int n, int i)
{
    return n > 1 ? lo + (hi - lo) * i / (n - 1) : lo;
}

int fit_collapse(const double *Nc, const double *kn, const double *Q, const double *vs, const double *hc,
                 size_t n, const struct fit_grid *g, double lr_crit, struct fit_collapse *c)
{
    memset(c, 0, sizeof *c);
    c->status = FIT_TOO_FEW;
    c->a = c->b = c->a_lo = c->a_hi = c->b_lo = c->b_hi = NAN;
    c->vs.prefactor = c->vs.exponent = c->hc.prefactor = c->hc.exponent = NAN;
    line_clear(&c->vs.log, 0);
    line_clear(&c->hc.log, 0);
    if (lr_crit <= 0) lr_crit = FIT_CHI2_2_95;
    struct logpts p;
    logpts_make(Nc, kn, Q, vs, hc, n, &p);
    c->n = p.n;
    if (p.n < 3 || g->na < 1 || g->nb < 1) goto done;
    c->a_identified = unexplained(p.lkn, p.lnc, p.lq, p.n) > 1e-9;
    c->b_identified = unexplained(p.lq, p.lnc, p.lkn, p.n) > 1e-9;
    c->na = g->na;
    c->nb = g->nb;
    c->cells = xcalloc((size_t)g->na * (size_t)g->nb, sizeof *c->cells);
    double *L = xcalloc((size_t)g->na * (size_t)g->nb, sizeof *L), Lmin = INFINITY, best = -INFINITY;
    size_t ibest = 0;
    for (int i = 0; i < g->na; i++)
        for (int j = 0; j < g->nb; j++) {
            size_t k = (size_t)i * (size_t)g->nb + (size_t)j;
            struct fit_cell *cell = &c->cells[k];
            struct fit_line fv, fh;
            cell->a = grid_at(g->a_min, g->a_max, g->na, i);
            cell->b = grid_at(g->b_min, g->b_max, g->nb, j);
            fits_at(&p, cell->a, cell->b, &fv, &fh);
            cell->r2_vs = fv.r2;
            cell->r2_hc = fh.r2;
            cell->r2_sum = fv.r2 + fh.r2;
            L[k] = loglik(&fv, &fh, p.n);
            if (isfinite(L[k])) {
                if (L[k] < Lmin) Lmin = L[k];
                if (cell->r2_sum > best) {
                    best = cell->r2_sum;
                    ibest = k;
                }
            }
        }
    if (!isfinite(best)) { /* N_c^eff or a response does not vary: nothing to rank */
        free(L);
        free(c->cells);
        c->cells = NULL;
        c->status = FIT_DEGENERATE;
        goto done;
    }
    /* the threshold with the small-sample factor (fit.h); no region below FIT_REGION_MIN_N points */
    const double crit =
        p.n >= FIT_REGION_MIN_N ? lr_crit * (double)p.n / ((double)p.n - FIT_REGION_PARAMS) : NAN;
    c->a_lo = c->b_lo = INFINITY;
    c->a_hi = c->b_hi = -INFINITY;
    for (size_t k = 0; k < (size_t)g->na * (size_t)g->nb; k++) {
        struct fit_cell *cell = &c->cells[k];
        cell->lr = isfinite(L[k]) ? L[k] - Lmin : NAN;
        cell->in_region = isfinite(cell->lr) && cell->lr <= crit; /* never with crit NaN */
        if (!cell->in_region) continue;
        c->n_region++;
        c->a_lo = fmin(c->a_lo, cell->a);
        c->a_hi = fmax(c->a_hi, cell->a);
        c->b_lo = fmin(c->b_lo, cell->b);
        c->b_hi = fmax(c->b_hi, cell->b);
    }
    free(L);
    if (c->n_region == 0) c->a_lo = c->a_hi = c->b_lo = c->b_hi = NAN;
    c->L_min = Lmin;
    c->lr_crit = crit;
    c->best = ibest;
    c->a = c->cells[ibest].a;
    c->b = c->cells[ibest].b;
    double *x = xcalloc(n, sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = fit_nc_eff_ab(Nc[i], kn[i], Q[i], c->a, c->b);
    /* same usable points as above: fit_power drops x, y ≤ 0; drop the rest of the unusable ones too */
    double *yv = xcalloc(n, sizeof *yv), *yh = xcalloc(n, sizeof *yh);
    for (size_t i = 0; i < n; i++) {
        int ok = isfinite(hc[i]) && hc[i] > 0 && isfinite(vs[i]) && vs[i] > 0;
        yv[i] = ok ? vs[i] : NAN;
        yh[i] = ok ? hc[i] : NAN;
    }
    fit_power(x, yv, n, &c->vs);
    fit_power(x, yh, n, &c->hc);
    free(x);
    free(yv);
    free(yh);
    c->status = FIT_OK;
done:
    logpts_free(&p);
    return c->status;
}

void fit_collapse_free(struct fit_collapse *c)
{
    if (!c) return;
    free(c->cells);
    c->cells = NULL;
}

void fit_stats_add(struct fit_stats *s, double v)
{
    if (!isfinite(v)) return;
    s->n++;
    double d = v - s->mean;
    s->mean += d / (double)s->n;
    s->m2 += d * (v - s->mean);
}

double fit_stats_mean(const struct fit_stats *s)
{
    return s->n ? s->mean : NAN;
}
double fit_stats_sd(const struct fit_stats *s)
{
    return s->n >= 2 ? sqrt(s->m2 / (double)(s->n - 1)) : NAN;
}
double fit_stats_se(const struct fit_stats *s)
{
    return s->n >= 2 ? fit_stats_sd(s) / sqrt((double)s->n) : NAN;
}

struct binkey {
    long ix, iy;
    size_t i;
};

static int by_bin(const void *a, const void *b)
{
    const struct binkey *p = a, *q = b;
    if (p->ix != q->ix) return p->ix < q->ix ? -1 : 1;
    if (p->iy != q->iy) return p->iy < q->iy ? -1 : 1;
    return p->i < q->i ? -1 : p->i > q->i;
}

int fit_bin2d(const double *x, const double *y, size_t n, double wx, double wy, const double *const *vals,
              int nv, struct fit_bin **out, size_t *nout)
{
    *out = NULL;
    *nout = 0;
    if (!(wx > 0) || !(wy > 0) || nv < 0 || nv > FIT_BIN_MAXV) return -1;
    struct binkey *k = xcalloc(n ? n : 1, sizeof *k);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        double fx = floor(x[i] / wx), fy = floor(y[i] / wy);
        if (!isfinite(fx) || !isfinite(fy) || fabs(fx) > 1e15 || fabs(fy) > 1e15) continue;
        k[m].ix = (long)fx;
        k[m].iy = (long)fy;
        k[m].i = i;
        m++;
    }
    qsort(k, m, sizeof *k, by_bin);
    struct fit_bin *b = NULL;
    size_t nb = 0;
    for (size_t j = 0; j < m; j++) {
        if (!nb || b[nb - 1].ix != k[j].ix || b[nb - 1].iy != k[j].iy) {
            b = xreallocarray(b, nb + 1, sizeof *b);
            memset(&b[nb], 0, sizeof *b);
            b[nb].ix = k[j].ix;
            b[nb].iy = k[j].iy;
            nb++;
        }
        struct fit_bin *cur = &b[nb - 1];
        cur->n++;
        for (int v = 0; v < nv; v++)
            fit_stats_add(&cur->v[v], vals[v][k[j].i]);
    }
    free(k);
    *out = b;
    *nout = nb;
    return 0;
}

/* ---- collapse of curves (fit_curves_collapse) ---- */

struct cpoint {
    long g, bin;
    double u, y;
};

static int by_group_u(const void *a, const void *b)
{
    const struct cpoint *p = a, *q = b;
    if (p->g != q->g) return p->g < q->g ? -1 : 1;
    return p->u < q->u ? -1 : p->u > q->u;
}

static int by_bin_group(const void *a, const void *b)
{
    const struct cpoint *p = a, *q = b;
    if (p->bin != q->bin) return p->bin < q->bin ? -1 : 1;
    if (p->g != q->g) return p->g < q->g ? -1 : 1;
    return p->u < q->u ? -1 : p->u > q->u;
}

/* the curve c[0..n) (sorted by u, u[0] < u[n-1]) at u in [u[0], u[n-1]], linear between its points (the mean
 * of equal-u neighbours at a tie) */
static double curve_at(const struct cpoint *c, size_t n, double u)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) { /* c[lo].u <= u <= c[hi].u */
        size_t mid = lo + (hi - lo) / 2;
        if (c[mid].u <= u)
            lo = mid;
        else
            hi = mid;
    }
    double du = c[hi].u - c[lo].u;
    if (!(du > 0)) return 0.5 * (c[lo].y + c[hi].y);
    double t = (u - c[lo].u) / du;
    return c[lo].y + t * (c[hi].y - c[lo].y);
}

/* the d of the points of a inside b's u range, signed sign (y_a − b(u)) */
static void pair_diffs(const struct cpoint *a, size_t na, const struct cpoint *b, size_t nb, double sign,
                       double *sum, double *sumsq, size_t *m)
{
    for (size_t i = 0; i < na; i++) {
        if (a[i].u < b[0].u || a[i].u > b[nb - 1].u) continue;
        double d = sign * (a[i].y - curve_at(b, nb, a[i].u));
        *sum += d;
        *sumsq += d * d;
        (*m)++;
    }
}

int fit_curves_collapse(const double *x, const double *y, const long *group, size_t n, double log_width,
                        struct fit_curves *c)
{
    memset(c, 0, sizeof *c);
    c->status = FIT_TOO_FEW;
    c->scatter = c->eta2 = c->offset_rms = c->offset_max = NAN;
    c->max_a = c->max_b = -1;
    if (!(log_width > 0)) return -1;
    struct cpoint *p = xcalloc(n ? n : 1, sizeof *p);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(isfinite(x[i]) && x[i] > 0 && isfinite(y[i]))) continue;
        double u = log10(x[i]), fb = floor(u / log_width);
        if (!isfinite(fb) || fabs(fb) > 1e15) continue;
        p[m++] = (struct cpoint){group[i], (long)fb, u, y[i]};
    }
    c->n = m;
    /* binned: bins shared by >= 2 groups */
    qsort(p, m, sizeof *p, by_bin_group);
    double ssw = 0, df = 0;
    struct fit_stats all = {0};
    for (size_t s = 0; s < m;) {
        size_t e = s, ng = 1;
        while (e < m && p[e].bin == p[s].bin) {
            if (e > s && p[e].g != p[e - 1].g) ng++;
            e++;
        }
        if (ng >= 2) {
            struct fit_stats b = {0};
            for (size_t k = s; k < e; k++)
                fit_stats_add(&b, p[k].y);
            ssw += b.m2;
            df += (double)(b.n - 1);
            for (size_t k = s; k < e; k++)
                fit_stats_add(&all, p[k].y);
            c->n_bins++;
            c->n_binned += e - s;
        }
        s = e;
    }
    if (df > 0) c->scatter = sqrt(ssw / df);
    if (c->n_bins && all.m2 > 0) c->eta2 = 1 - ssw / all.m2;
    /* pairwise: curves are the groups with two distinct u */
    qsort(p, m, sizeof *p, by_group_u);
    size_t *start = xcalloc(m + 1, sizeof *start), *len = xcalloc(m + 1, sizeof *len), ncur = 0;
    for (size_t s = 0; s < m;) {
        size_t e = s;
        while (e < m && p[e].g == p[s].g)
            e++;
        c->n_groups++;
        if (p[e - 1].u > p[s].u) {
            start[ncur] = s;
            len[ncur++] = e - s;
        }
        s = e;
    }
    c->n_curves = ncur;
    double sumsq = 0, best = -1;
    size_t mtot = 0;
    for (size_t i = 0; i < ncur; i++)
        for (size_t j = i + 1; j < ncur; j++) {
            const struct cpoint *a = p + start[i], *b = p + start[j];
            if (!(fmin(a[len[i] - 1].u, b[len[j] - 1].u) > fmax(a[0].u, b[0].u)))
                continue; /* disjoint/touching */
            double sum = 0, sq = 0;
            size_t k = 0;
            pair_diffs(a, len[i], b, len[j], 1.0, &sum, &sq, &k);
            pair_diffs(b, len[j], a, len[i], -1.0, &sum, &sq, &k);
            if (k < 2) continue; /* too short an overlap: not a pair */
            c->n_pairs++;
            sumsq += sq;
            mtot += k;
            double off = sum / (double)k;
            if (fabs(off) > best) {
                best = fabs(off);
                c->offset_max = fabs(off);
                c->max_a = off >= 0 ? a->g : b->g;
                c->max_b = off >= 0 ? b->g : a->g;
            }
        }
    free(start);
    free(len);
    free(p);
    if (c->n_pairs) {
        c->status = FIT_OK;
        c->offset_rms = sqrt(sumsq / (double)mtot);
    }
    return 0;
}
