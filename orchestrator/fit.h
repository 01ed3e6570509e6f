/* fit.h: the pure numerics of the analysis layer (aggregate.c): least-squares lines with standard errors
 * and R², power laws in log space, the thick-pile selection of a static yield locus, the (a, b) exponent
 * search for N_c^eff with its whole R² surface and a confidence region, and binned statistics.
 * Stateless functions over plain arrays; no I/O. Only fit_collapse and fit_bin2d allocate (xmalloc: abort
 * on exhaustion; the caller frees with fit_collapse_free / free).
 *
 * Conventions (docs/analysis.md gives the formulas):
 *  - Points with a non-finite x or y (or a weight that is not finite and > 0) are skipped, never an error.
 *  - Weights w_i are relative (w_i ∝ 1/σ_i²): the standard errors are scaled by the residual variance
 *    s² = Σ w r² / (n − p), so multiplying every weight by a constant changes nothing. w = NULL: all 1.
 *  - Every quantity that cannot be defined is NaN in the structures (the database layer stores NULL);
 *    `status` says why, and no function ever fails on degenerate data: it returns the status. */
#ifndef SWEEP_FIT_H
#define SWEEP_FIT_H
#include <stddef.h>

enum fit_status {
    FIT_OK = 0,         /* more points than parameters: estimates, standard errors, R² */
    FIT_EXACT = 1,      /* exactly as many points as parameters: estimates only (no errors, no R²) */
    FIT_TOO_FEW = 2,    /* fewer points than parameters: nothing */
    FIT_DEGENERATE = 3, /* x does not vary (a vertical yield locus, one σ for every point): nothing */
};
/* fit_status_name: "ok", "exact_no_errors", "not_enough_data", "x_does_not_vary" (the text stored in the
 * database's status columns). */
const char *fit_status_name(int status);

/* A fitted straight line y = intercept + slope x (intercept fixed at 0 by fit_proportional). */
struct fit_line {
    int status;
    size_t n;                      /* points used */
    double intercept, slope;       /* NaN unless status is FIT_OK or FIT_EXACT */
    double se_intercept, se_slope; /* standard errors (0 for the fixed intercept of fit_proportional); NaN
                                      unless FIT_OK */
    double cov;                    /* covariance of (intercept, slope); NaN unless FIT_OK */
    double r2;                     /* 1 − RSS/TSS with TSS about the weighted mean of y (also for
                                      fit_proportional, so it can be negative there); NaN when y does not vary
                                      or status is not FIT_OK */
    double s;                      /* residual standard deviation sqrt(RSS/(n − p)); NaN unless FIT_OK */
    double rss, tss;               /* weighted sums of squares (NaN when undefined) */
    double wsum, xbar, sxx; /* Σw, weighted mean of x, Σ w (x − x̄)² (or Σ w x² for fit_proportional) */
    int proportional;       /* 1: made by fit_proportional */
};

/* fit_line: weighted least squares y = α + β x (centred two-pass sums: exact for collinear data, stable for
 * large offsets). Needs 2 points for estimates, 3 for errors. Returns f->status. */
int fit_line(const double *x, const double *y, const double *w, size_t n, struct fit_line *f);
/* fit_proportional: y = β x through the origin. Needs 1 point for β, 2 for its error. FIT_DEGENERATE when
 * every x is 0. */
int fit_proportional(const double *x, const double *y, const double *w, size_t n, struct fit_line *f);
/* fit_line_eval: α + β x. fit_line_predict_se: standard error of a new observation at x with weight w0
 * (w0 ≤ 0: 1), s² (1/w0 + 1/Σw + (x − x̄)²/Sxx); NaN unless FIT_OK. */
double fit_line_eval(const struct fit_line *f, double x);
double fit_line_predict_se(const struct fit_line *f, double x, double w0);

/* Power law y = A x^k fitted as the line ln y = ln A + k ln x (unweighted); only x > 0, y > 0 are used.
 * R² and the errors are those of the log-space line (se of ln A, of k). */
struct fit_power {
    struct fit_line log; /* the line in log space */
    double prefactor;    /* A = exp(intercept), NaN when undefined */
    double exponent;     /* k */
};
int fit_power(const double *x, const double *y, size_t n, struct fit_power *p);

/* The thick-pile rule for a static yield locus (REFERENCE.md §6: fit only the linear, high-σ part; thin
 * piles give a non-linear tail). Points are taken from the largest x downwards: the min_points largest form
 * the core; each next point (next smaller x) joins when its residual from the line fitted to the points
 * already in is within max(k_sigma · fit_line_predict_se, rel_floor · |prediction|); the first point that
 * fails ends the linear part (it and every smaller-x point are the tail). While the points in do not yet
 * span two x values the next point joins unconditionally. */
struct fit_trim_opts {
    size_t min_points; /* core size, default 3 */
    double k_sigma;    /* default 3 */
    double rel_floor;  /* default 0.03: tolerance floor relative to the prediction (exact data has s = 0) */
};
void fit_trim_opts_default(struct fit_trim_opts *o);
/* fit_line_upper: the rule above on unweighted points; used[i] = 1 for the points of the final fit, 0 for
 * the tail and for skipped (non-finite) points. Returns f->status of the final fit. */
int fit_line_upper(const double *x, const double *y, size_t n, const struct fit_trim_opts *o,
                   unsigned char *used, struct fit_line *f);

/* N_c^eff(a, b) = N_c (N_c/(k_n d))^a / Q^b with d = 1 (paper Eq. 2; a = 1/2, b = 1/4 for Hookean-JKR).
 * NaN unless N_c ≥ 0, k_n > 0, Q > 0. */
double fit_nc_eff_ab(double Nc, double kn, double Q, double a, double b);

/* The exponent search (paper, text around Eq. 2 and SI Fig. S3): for each (a, b) of a regular grid, power
 * laws v^s(N_c^eff) and h_c(N_c^eff) are fitted over the plug-flow points and the grid point with the largest
 * R²_vs + R²_hc (log-space R²) is kept. Confidence region: with L(a, b) = n ln RSS_vs + n ln RSS_hc (the
 * Gaussian log-likelihood of both log-space fits, up to constants and sign) and L* its minimum over the grid,
 * a cell is in the region when lr = L − L* ≤ lr_crit n/(n − 4) (lr_crit: Wilks' χ²₂ at 95 %, 5.991,
 * FIT_CHI2_2_95; n/(n − 4): the small-sample correction for the n − 4 residual degrees of freedom of a curve
 * once its line and the two exponents are fitted), an approximate joint 95 % region for (a, b) at the grid's
 * resolution; none below FIT_REGION_MIN_N points. Measured coverage (5 % log-normal noise, random designs,
 * 400 each): n = 5, 6, 8, 10, 15 points: 98.8, 97.0, 95.5, 95.5, 95.0 %; without the correction 36.5, 62.2,
 * 79.5, 82.2, 91.2 % (docs/analysis.md). RSS is floored at 1e-12 TSS so that exact synthetic data give a
 * finite lr. */
#define FIT_CHI2_2_95 5.991464547107979
#define FIT_REGION_PARAMS 4 /* fitted per curve: its line's prefactor and exponent, and a and b */
#define FIT_REGION_MIN_N (FIT_REGION_PARAMS + 1)
struct fit_grid {
    double a_min, a_max;
    int na; /* ≥ 1; a_i = a_min + (a_max − a_min) i/(na − 1) */
    double b_min, b_max;
    int nb;
};
struct fit_cell {
    double a, b;
    double r2_vs, r2_hc, r2_sum; /* NaN when a fit is undefined (then never the best) */
    double lr;                   /* L − L*, ≥ 0 (NaN when undefined) */
    int in_region;
};
struct fit_collapse {
    int status;          /* FIT_OK, or FIT_TOO_FEW (< 3 usable points: no surface) */
    size_t n;            /* usable points: N_c, k_n, Q, v^s, h_c finite and > 0 */
    int a_identified;    /* 0: the design cannot move a (one k_n, or k_n tied to N_c): the surface is flat */
    int b_identified;    /* 0: likewise for b (one Q, or Q tied to N_c and k_n) */
    size_t best;         /* index in cells of the largest r2_sum */
    double a, b;         /* the best cell's exponents */
    struct fit_power vs; /* the fits at the best cell */
    struct fit_power hc;
    double a_lo, a_hi, b_lo, b_hi; /* bounding box of the region's cells (NaN: no region) */
    size_t n_region;                /* 0 when n < FIT_REGION_MIN_N: no region */
    struct fit_cell *cells; /* na × nb, cells[i * nb + j] is (a_i, b_j); owned, NULL unless FIT_OK */
    int na, nb;
    double L_min, lr_crit; /* L* and the threshold applied to lr (lr_crit n/(n − 4); NaN: no region) */
};
/* fit_collapse: the search above over the n points (N_c, k_n, Q, v^s, h_c). lr_crit ≤ 0 means
 * FIT_CHI2_2_95 (before the small-sample factor). Returns c->status; release with fit_collapse_free. */
int fit_collapse(const double *Nc, const double *kn, const double *Q, const double *vs, const double *hc,
                 size_t n, const struct fit_grid *g, double lr_crit, struct fit_collapse *c);
void fit_collapse_free(struct fit_collapse *c);
/* fit_collapse_at: one cell at any (a, b) (for the paper's exponents when they are off the grid): r2_vs,
 * r2_hc, r2_sum; with ref (a finished FIT_OK search over the same points) also lr against ref's L* and
 * in_region, else lr NaN and in_region 0. Fields are NaN when undefined. */
void fit_collapse_at(const double *Nc, const double *kn, const double *Q, const double *vs, const double *hc,
                     size_t n, double a, double b, const struct fit_collapse *ref, struct fit_cell *cell);

/* Running mean and variance (Welford). Zero-initialise. */
struct fit_stats {
    size_t n;
    double mean, m2;
};
void fit_stats_add(struct fit_stats *s, double v); /* non-finite v is ignored */
double fit_stats_mean(const struct fit_stats *s);  /* NaN when n = 0 */
double fit_stats_sd(const struct fit_stats *s);    /* sample standard deviation, NaN when n < 2 */
double fit_stats_se(const struct fit_stats *s);    /* sd/sqrt(n), NaN when n < 2 */

/* 2-D binning: point i falls in bin (floor(x_i/wx), floor(y_i/wy)); each bin accumulates the nv values
 * vals[k][i] (k < FIT_BIN_MAXV; a non-finite value is skipped for that value only). Points with a
 * non-finite x or y are skipped. */
#define FIT_BIN_MAXV 8
struct fit_bin {
    long ix, iy; /* bin [ix wx, (ix+1) wx) × [iy wy, (iy+1) wy) */
    size_t n;    /* points in the bin */
    struct fit_stats v[FIT_BIN_MAXV];
};
/* fit_bin2d: the non-empty bins sorted by (ix, iy) in fresh memory (*out, caller frees; NULL when none),
 * *nout their count. wx, wy must be > 0 and 0 ≤ nv ≤ FIT_BIN_MAXV: otherwise returns -1 with nothing
 * allocated; 0 on success. */
int fit_bin2d(const double *x, const double *y, size_t n, double wx, double wy, const double *const *vals,
              int nv, struct fit_bin **out, size_t *nout);

/* The collapse of several curves y_g(x) on one master curve (paper Fig. 6: phi against C^eff, one curve per
 * pile; ACCEPTANCE E9). The points (x_i, y_i) carry a group g_i (the pile); only finite x > 0 and finite y
 * are used, on u = log10 x. Two measures (docs/analysis.md):
 *  - Binned: u in bins of width log_width (bin floor(u / log_width)). A bin counts when it holds points of
 *    at least 2 groups. scatter = (SS_w / Σ(n_b − 1))^1/2, the pooled sd of y about the bin means, and
 *    eta2 = 1 − SS_w / SS_t (SS_t about the mean of the same points), the share of the variance of y that
 *    the bins of x explain (the correlation ratio).
 *  - Pairwise: a group with at least 2 distinct u is a curve, linear in u between its points. For each pair
 *    of curves, every point of one inside the u range of the other gives d = y − (the other curve at u),
 *    signed as (first group − second group); a pair overlaps when the two u ranges share an interval of
 *    positive length and there are at least 2 such d. Its offset is the mean
 *    of its d. offset_max = the largest |offset| over the pairs, offset_rms = (Σ d² / Σ m)^1/2 over every d
 *    of every pair. These do not depend on a bin width, nor on the slope of the curve inside a bin. */
struct fit_curves {
    int status;                    /* FIT_OK: at least one overlapping pair; FIT_TOO_FEW: none */
    size_t n, n_groups;            /* usable points and their groups */
    size_t n_bins;                 /* bins shared by >= 2 groups */
    size_t n_binned;               /* points in those bins */
    double scatter, eta2;          /* NaN when no bin counts (eta2 also when SS_t = 0) */
    size_t n_curves, n_pairs;      /* groups that are curves; overlapping pairs */
    double offset_rms, offset_max; /* NaN unless FIT_OK */
    long max_a, max_b;             /* the pair with offset_max: curve max_a lies above max_b; -1 when none */
};
/* fit_curves_collapse: the measures above; log_width must be > 0 (else -1 and *c is zeroed with status
 * FIT_TOO_FEW). Returns 0. Allocates only temporaries. */
int fit_curves_collapse(const double *x, const double *y, const long *group, size_t n, double log_width,
                        struct fit_curves *c);
#endif
