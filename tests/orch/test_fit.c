/* test_fit.c: the numerics of orchestrator/fit.h on synthetic data of known answer: lines (plain, weighted,
 * through the origin) recover their parameters within the stated errors, and the stated errors are right
 * (Monte-Carlo coverage and spread); power laws; the thick-pile rule drops a known tail; the (a, b) search
 * finds a known collapse and its confidence region covers the truth at about the stated rate; binning; the
 * collapse measures of several curves (known offsets of parallel lines); and
 * every degenerate case (no point, one point, two points, a vertical locus, no plug points) gives a status
 * and NaN fields, never a crash. Deterministic (fixed seeds). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "harness.h"

/* splitmix64 and Box-Muller: a fixed, portable stream of N(0, 1) deviates */
static uint64_t rng_state;
static double urand(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}
static double nrand(void)
{
    return sqrt(-2.0 * log(urand())) * cos(2.0 * M_PI * urand());
}

static void test_exact_line(void)
{
    double x[10], y[10];
    for (int i = 0; i < 10; i++) {
        x[i] = i;
        y[i] = 2.0 + 3.0 * i;
    }
    struct fit_line f;
    CHECK(fit_line(x, y, NULL, 10, &f) == FIT_OK, "status %d", f.status);
    CHECK_REL(f.intercept, 2.0, 1e-12, "exact line: intercept");
    CHECK_REL(f.slope, 3.0, 1e-12, "exact line: slope");
    CHECK(f.r2 == 1.0 || fabs(f.r2 - 1.0) < 1e-14, "exact line: R2 = %.17g", f.r2);
    CHECK(f.se_slope < 1e-12 && f.n == 10, "exact line: se %g, n %zu", f.se_slope, f.n);
    /* a large offset in x and y must not cost precision (centred sums) */
    for (int i = 0; i < 10; i++) {
        x[i] = 1e6 + i;
        y[i] = 1e6 + 0.5 * i;
    }
    fit_line(x, y, NULL, 10, &f);
    CHECK_REL(f.slope, 0.5, 1e-9, "offset line: slope");
}

/* one noisy line: estimates within 3 standard errors of the truth */
static void test_noisy_line(void)
{
    rng_state = 42;
    enum { N = 20 };
    double x[N], y[N];
    for (int i = 0; i < N; i++) {
        x[i] = 5.0 + 2.5 * i; /* σ_zz-like values 5..52.5 */
        y[i] = 1.5 + 0.44 * x[i] + 0.5 * nrand();
    }
    struct fit_line f;
    fit_line(x, y, NULL, N, &f);
    CHECK(f.status == FIT_OK, "status");
    CHECK(fabs(f.intercept - 1.5) <= 3 * f.se_intercept, "intercept %g +- %g, true 1.5", f.intercept,
          f.se_intercept);
    CHECK(fabs(f.slope - 0.44) <= 3 * f.se_slope, "slope %g +- %g, true 0.44", f.slope, f.se_slope);
    CHECK(f.r2 > 0.9 && f.r2 < 1.0, "R2 %g", f.r2);
    CHECK(f.cov < 0, "positive x: intercept and slope anti-correlated (cov %g)", f.cov);
    printf("noisy line: tau_c %.4f +- %.4f (1.5), mu %.4f +- %.4f (0.44), R2 %.4f\n", f.intercept,
           f.se_intercept, f.slope, f.se_slope, f.r2);
}

/* the stated standard errors are the real spread: many replicates of a 10-point line. |β̂ − β| ≤ se has
 * probability P(|t_8| ≤ 1) = 0.6534; the spread of β̂ is σ/sqrt(Sxx). Weighted, and through the origin, too.
 */
static void test_coverage(void)
{
    enum { N = 10, R = 4000 };
    double x[N], y[N], w[N], sig[N];
    for (int pass = 0; pass < 3; pass++) { /* 0 plain, 1 weighted, 2 proportional */
        rng_state = 7 + (uint64_t)pass;
        int inside_b = 0, inside_a = 0;
        double sum = 0, sum2 = 0, sxx = 0, xbar = 0, W = 0;
        for (int i = 0; i < N; i++) {
            x[i] = 1.0 + i;
            sig[i] = pass == 1 ? 0.1 * (1 + i) : 0.3; /* heteroscedastic in the weighted pass */
            w[i] = 1.0 / (sig[i] * sig[i]);
            W += pass == 1 ? w[i] : 1.0;
            xbar += (pass == 1 ? w[i] : 1.0) * x[i];
        }
        xbar /= W;
        for (int i = 0; i < N; i++) {
            double wi = pass == 1 ? w[i] : 1.0;
            sxx += pass == 2 ? x[i] * x[i] : wi * (x[i] - xbar) * (x[i] - xbar);
        }
        for (int r = 0; r < R; r++) {
            for (int i = 0; i < N; i++)
                y[i] = (pass == 2 ? 0.0 : 0.8) + 1.31 * x[i] + sig[i] * nrand();
            struct fit_line f;
            if (pass == 2)
                fit_proportional(x, y, NULL, N, &f);
            else
                fit_line(x, y, pass == 1 ? w : NULL, N, &f);
            inside_b += fabs(f.slope - 1.31) <= f.se_slope;
            if (pass < 2) inside_a += fabs(f.intercept - 0.8) <= f.se_intercept;
            sum += f.slope;
            sum2 += f.slope * f.slope;
        }
        double mean = sum / R, sd = sqrt(sum2 / R - mean * mean);
        /* known-variance spread: σ/sqrt(Sxx) (weighted: 1/sqrt(Σ w (x − x̄)²) with w = 1/σ²) */
        double want_sd = pass == 1 ? 1.0 / sqrt(sxx) : 0.3 / sqrt(sxx);
        double p_t = pass == 2 ? 0.6567 : 0.6534; /* P(|t_9| ≤ 1), P(|t_8| ≤ 1) */
        const char *name[] = {"plain", "weighted", "proportional"};
        printf("coverage %s: slope within 1 se %.4f (t: %.4f), spread %.5f (want %.5f), mean %.5f\n",
               name[pass], (double)inside_b / R, p_t, sd, want_sd, mean);
        CHECK(fabs((double)inside_b / R - p_t) < 0.03, "%s: slope 1-se coverage %.3f, want %.3f", name[pass],
              (double)inside_b / R, p_t);
        if (pass < 2)
            CHECK(fabs((double)inside_a / R - p_t) < 0.03, "%s: intercept 1-se coverage %.3f, want %.3f",
                  name[pass], (double)inside_a / R, p_t);
        CHECK_REL(sd, want_sd, 0.06, "slope spread equals the stated error");
        CHECK(fabs(mean - 1.31) < 4 * want_sd / sqrt((double)R), "%s: unbiased slope (mean %g)", name[pass],
              mean);
    }
    /* relative weights: scaling them changes nothing */
    rng_state = 99;
    for (int i = 0; i < N; i++) {
        x[i] = i;
        y[i] = 1 + 2 * x[i] + 0.1 * (1 + i) * nrand();
        w[i] = 1.0 / ((1 + i) * (1 + i));
    }
    struct fit_line f1, f2;
    fit_line(x, y, w, N, &f1);
    for (int i = 0; i < N; i++)
        w[i] *= 1000;
    fit_line(x, y, w, N, &f2);
    CHECK_REL(f2.se_slope, f1.se_slope, 1e-12, "weights are relative: se unchanged when scaled");
    CHECK_REL(f2.slope, f1.slope, 1e-12, "weights are relative: slope unchanged when scaled");
}

static void test_degenerate(void)
{
    struct fit_line f;
    double x[4] = {0.1, 0.1, 0.1, 0.1}, y[4] = {1, 2, 3, 4};
    /* 0.3/3 is not exactly 0.1: the vertical test must be relative, not == 0 */
    for (int i = 0; i < 3; i++)
        x[i] = 0.3 / 3.0;
    CHECK(fit_line(x, y, NULL, 4, &f) == FIT_DEGENERATE, "vertical locus: status %d", f.status);
    CHECK(isnan(f.slope) && isnan(f.intercept) && isnan(f.r2) && isnan(f.se_slope), "vertical: NaN fields");
    CHECK(!strcmp(fit_status_name(f.status), "x_does_not_vary"), "name %s", fit_status_name(f.status));
    CHECK(fit_line(x, y, NULL, 1, &f) == FIT_TOO_FEW && f.n == 1, "one point: not enough data");
    CHECK(isnan(f.slope) && isnan(f.se_intercept), "one point: NaN fields");
    CHECK(!strcmp(fit_status_name(f.status), "not_enough_data"), "name %s", fit_status_name(f.status));
    CHECK(fit_line(NULL, NULL, NULL, 0, &f) == FIT_TOO_FEW && f.n == 0, "no point");
    double x2[2] = {1, 3}, y2[2] = {2, 6};
    CHECK(fit_line(x2, y2, NULL, 2, &f) == FIT_EXACT, "two points: exact");
    CHECK_REL(f.slope, 2.0, 1e-15, "two points: slope");
    CHECK(isnan(f.se_slope) && isnan(f.r2), "two points: no errors, no R2");
    double x3[5] = {1, NAN, 2, 3, INFINITY}, y3[5] = {1, 5, 2, NAN, 7};
    CHECK(fit_line(x3, y3, NULL, 5, &f) == FIT_EXACT && f.n == 2, "non-finite points skipped (n %zu)", f.n);
    double w3[5] = {1, 1, 0, 1, 1};
    CHECK(fit_line(x3, y3, w3, 5, &f) == FIT_TOO_FEW && f.n == 1, "zero weight skipped");
    double xz[3] = {0, 0, 0}, yz[3] = {1, 2, 3};
    CHECK(fit_proportional(xz, yz, NULL, 3, &f) == FIT_DEGENERATE, "proportional, all x = 0");
    CHECK(fit_proportional(x2, y2, NULL, 1, &f) == FIT_EXACT && f.slope == 2.0, "proportional, one point");
    double yc[3] = {5, 5, 5}, xc[3] = {1, 2, 3};
    CHECK(fit_line(xc, yc, NULL, 3, &f) == FIT_OK && isnan(f.r2) && f.slope == 0, "constant y: R2 undefined");
    struct fit_power p;
    double xp[3] = {-1, 0, 2}, yp[3] = {1, 1, 1};
    CHECK(fit_power(xp, yp, 3, &p) == FIT_TOO_FEW && isnan(p.prefactor), "power law: x <= 0 dropped");
}

static void test_power(void)
{
    double x[12], y[12];
    for (int i = 0; i < 12; i++) {
        x[i] = 0.3 * pow(1.4, i);
        y[i] = 2.0 * pow(x[i], -0.7);
    }
    struct fit_power p;
    CHECK(fit_power(x, y, 12, &p) == FIT_OK, "power status");
    CHECK_REL(p.prefactor, 2.0, 1e-12, "power law: prefactor");
    CHECK_REL(p.exponent, -0.7, 1e-12, "power law: exponent");
    rng_state = 5;
    for (int i = 0; i < 12; i++)
        y[i] = 2.0 * pow(x[i], 0.9) * exp(0.05 * nrand());
    fit_power(x, y, 12, &p);
    CHECK(fabs(p.exponent - 0.9) <= 3 * p.log.se_slope, "noisy power: exponent %g +- %g", p.exponent,
          p.log.se_slope);
    CHECK(fabs(log(p.prefactor / 2.0)) <= 3 * p.log.se_intercept, "noisy power: prefactor %g", p.prefactor);
}

/* static locus: linear for thick piles (σ ≥ 10), a strong tail for thin ones */
static void test_trim(void)
{
    enum { NL = 11, NT = 4, N = NL + NT };
    double x[N], y[N], yx[N];
    unsigned char used[N];
    const double tail_s[NT] = {2, 4, 6, 8}, tail_excess[NT] = {4.0, 2.5, 1.2, 0.6};
    rng_state = 11;
    for (int i = 0; i < NT; i++) { /* tail first: order of the input must not matter */
        x[i] = tail_s[i];
        yx[i] = 3.0 + 0.48 * x[i] + tail_excess[i];
    }
    for (int i = 0; i < NL; i++) {
        x[NT + i] = 10.0 + 5.0 * i;
        yx[NT + i] = 3.0 + 0.48 * x[NT + i];
    }
    for (int i = 0; i < N; i++)
        y[i] = yx[i] * (1.0 + 0.01 * nrand());
    struct fit_trim_opts o;
    fit_trim_opts_default(&o);
    struct fit_line f, all;
    CHECK(fit_line_upper(x, y, N, &o, used, &f) == FIT_OK, "trim status");
    int lin_in = 0, tail_in = 0;
    for (int i = 0; i < N; i++) {
        if (i < NT)
            tail_in += used[i];
        else
            lin_in += used[i];
    }
    printf("trim: %d of %d linear points in, %d of %d tail points in; tau_c %.3f +- %.3f, mu %.4f +- %.4f\n",
           lin_in, NL, tail_in, NT, f.intercept, f.se_intercept, f.slope, f.se_slope);
    CHECK(lin_in == NL, "every thick-pile point kept (%d of %d)", lin_in, NL);
    CHECK(!used[0] && !used[1] && !used[2], "the strong tail is dropped");
    CHECK(fabs(f.slope - 0.48) <= 3 * f.se_slope, "trimmed mu %g +- %g", f.slope, f.se_slope);
    CHECK(fabs(f.intercept - 3.0) <= 3 * f.se_intercept, "trimmed tau_c %g +- %g", f.intercept,
          f.se_intercept);
    fit_line(x, y, NULL, N, &all);
    CHECK(fabs(all.slope - 0.48) > 3 * f.se_slope,
          "without the rule the tail biases mu (%g, trimmed %g +- %g)", all.slope, f.slope, f.se_slope);
    /* exact data: the floor makes the tolerance finite, a point 10 % off still ends the part */
    for (int i = 0; i < N; i++)
        y[i] = yx[i];
    y[3] = (3.0 + 0.48 * 8) * 1.10;
    fit_line_upper(x, y, N, &o, used, &f);
    CHECK(used[4] && !used[3] && f.n == NL, "exact data: tail starts at the 10 %% point (n %zu)", f.n);
    CHECK_REL(f.slope, 0.48, 1e-9, "exact data: slope");
    /* too few points: everything is used, status says so */
    fit_line_upper(x, y, 1, &o, used, &f);
    CHECK(f.status == FIT_TOO_FEW && used[0], "one point: not enough data");
    double xs[3] = {5, 5, 5}, ys[3] = {1, 2, 3};
    fit_line_upper(xs, ys, 3, &o, used, &f);
    CHECK(f.status == FIT_DEGENERATE, "one H repeated: vertical locus (%d)", f.status);
}

static void test_nc_eff(void)
{
    /* ACCEPTANCE.md E1 */
    const double t[][4] = {{50, 2e5, 8.7, 0.460},  {100, 2e5, 8.7, 1.302}, {200, 2e5, 8.7, 3.683},
                           {200, 2e6, 8.7, 1.165}, {200, 2e7, 8.7, 0.368}, {200, 2e6, 0.94, 2.031}};
    for (size_t i = 0; i < sizeof t / sizeof *t; i++) {
        char what[64];
        snprintf(what, sizeof what, "E1 Nc_eff(%g, %g, %g)", t[i][0], t[i][1], t[i][2]);
        CHECK_REL(fit_nc_eff_ab(t[i][0], t[i][1], t[i][2], 0.5, 0.25), t[i][3], 1e-3, what);
    }
    CHECK(fit_nc_eff_ab(0, 2e5, 8.7, 0.5, 0.25) == 0, "Nc = 0");
    CHECK(isnan(fit_nc_eff_ab(10, 0, 8.7, 0.5, 0.25)) && isnan(fit_nc_eff_ab(10, 2e5, -1, 0.5, 0.25)),
          "undefined for kn, Q <= 0");
}

/* synthetic plug-flow jobs: v^s = 1.2 x^-0.8, h_c = 4 x^0.9 with x = N_c^eff(1/2, 1/4), log-normal noise */
enum { NJ = 45 };
static double jNc[NJ], jkn[NJ], jQ[NJ], jvs[NJ], jhc[NJ];
static void make_jobs(double noise, int one_kn)
{
    const double Nc[5] = {60, 100, 150, 200, 300}, kn[3] = {2e5, 2e6, 2e7}, Q[3] = {0.94, 2.5, 8.7};
    int k = 0;
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 3; c++, k++) {
                jNc[k] = Nc[a];
                jkn[k] = one_kn ? 2e5 : kn[b];
                jQ[k] = Q[c];
                double x = fit_nc_eff_ab(jNc[k], jkn[k], jQ[k], 0.5, 0.25);
                jvs[k] = 1.2 * pow(x, -0.8) * exp(noise * nrand());
                jhc[k] = 4.0 * pow(x, 0.9) * exp(noise * nrand());
            }
}

static void test_collapse(void)
{
    struct fit_grid g = {0, 1, 41, 0, 1, 41};
    struct fit_collapse c;
    rng_state = 2020;
    make_jobs(0.03, 0);
    CHECK(fit_collapse(jNc, jkn, jQ, jvs, jhc, NJ, &g, 0, &c) == FIT_OK, "collapse status");
    printf("collapse: best a %.3f b %.3f, R2 %.5f + %.5f, region a [%.3f, %.3f] b [%.3f, %.3f] (%zu cells)\n",
           c.a, c.b, c.cells[c.best].r2_vs, c.cells[c.best].r2_hc, c.a_lo, c.a_hi, c.b_lo, c.b_hi,
           c.n_region);
    CHECK(c.n == NJ && c.a_identified && c.b_identified, "n %zu, identified %d %d", c.n, c.a_identified,
          c.b_identified);
    CHECK(fabs(c.a - 0.5) <= 0.025 + 1e-12, "best a %g (true 0.5)", c.a);
    CHECK(fabs(c.b - 0.25) <= 0.05 + 1e-12, "best b %g (true 0.25)", c.b);
    size_t truth = 20 * 41 + 10; /* (a, b) = (0.5, 0.25) on this grid */
    CHECK(fabs(c.cells[truth].a - 0.5) < 1e-15 && fabs(c.cells[truth].b - 0.25) < 1e-15,
          "grid holds the truth");
    CHECK(c.cells[truth].in_region, "truth in the 95%% region (lr %g)", c.cells[truth].lr);
    CHECK(c.n_region < 41 * 41 / 10, "region is small (%zu cells)", c.n_region);
    CHECK(c.a_lo <= 0.5 && c.a_hi >= 0.5 && c.b_lo <= 0.25 && c.b_hi >= 0.25, "bounding box holds the truth");
    struct fit_cell at;
    fit_collapse_at(jNc, jkn, jQ, jvs, jhc, NJ, 0.5, 0.25, &c, &at);
    CHECK(c.cells[c.best].r2_sum >= at.r2_sum - 1e-12, "best is the maximum (%g >= %g)",
          c.cells[c.best].r2_sum, at.r2_sum);
    CHECK_REL(c.cells[truth].r2_sum, at.r2_sum, 1e-12, "fit_collapse_at agrees with the grid (R2)");
    CHECK(at.in_region == c.cells[truth].in_region && fabs(at.lr - c.cells[truth].lr) < 1e-9,
          "fit_collapse_at agrees with the grid (lr %g, %g)", at.lr, c.cells[truth].lr);
    fit_collapse_at(jNc, jkn, jQ, jvs, jhc, NJ, 0.9, 0.9, &c, &at);
    CHECK(!at.in_region && at.lr > FIT_CHI2_2_95, "a far point is outside (lr %g)", at.lr);
    CHECK(fabs(c.vs.exponent + 0.8) <= 3 * c.vs.log.se_slope + 0.05, "v^s exponent %g +- %g", c.vs.exponent,
          c.vs.log.se_slope);
    CHECK(fabs(c.hc.exponent - 0.9) <= 3 * c.hc.log.se_slope + 0.05, "h_c exponent %g +- %g", c.hc.exponent,
          c.hc.log.se_slope);
    double lrmin = INFINITY;
    for (size_t k = 0; k < 41 * 41; k++)
        lrmin = fmin(lrmin, c.cells[k].lr);
    CHECK(lrmin == 0, "lr is 0 at its minimum");
    fit_collapse_free(&c);

    /* coverage of the region: truth inside in about 95 % of replicates (grid and asymptotics: accept 85 %) */
    int inside = 0, R = 200;
    for (int r = 0; r < R; r++) {
        make_jobs(0.05, 0);
        fit_collapse(jNc, jkn, jQ, jvs, jhc, NJ, &g, 0, &c);
        inside += c.status == FIT_OK && c.cells[truth].in_region;
        fit_collapse_free(&c);
    }
    printf("collapse region coverage: %d of %d\n", inside, R);
    CHECK(inside >= 0.85 * R && inside < R, "95%% region covers the truth in %d of %d replicates", inside, R);

    /* small designs: n random materials (N_c 60..300, k_n 2e5..2e7, Q 0.94..8.7, 5 % noise), 200 each. With
     * n/(n - 4) on the threshold the region covers the truth at the stated 95 % (measured 97 % at n = 6);
     * the plain chi-square threshold covered it in 62 % (fit.h). Below FIT_REGION_MIN_N points: no region. */
    for (int n = 4; n <= 6; n += 2) {
        int cover = 0, searches = 0, none = 1;
        rng_state = 600 + (uint64_t)n;
        for (int r = 0; r < R; r++) {
            for (int i = 0; i < n; i++) {
                jNc[i] = 60 * pow(5, urand()), jkn[i] = 2e5 * pow(100, urand());
                jQ[i] = 0.94 * pow(9.3, urand());
                double x = fit_nc_eff_ab(jNc[i], jkn[i], jQ[i], 0.5, 0.25);
                jvs[i] = 1.2 * pow(x, -0.8) * exp(0.05 * nrand());
                jhc[i] = 4.0 * pow(x, 0.9) * exp(0.05 * nrand());
            }
            if (fit_collapse(jNc, jkn, jQ, jvs, jhc, (size_t)n, &g, 0, &c) == FIT_OK) {
                searches++;
                cover += c.cells[truth].in_region;
                none &= c.n_region == 0 && isnan(c.a_lo) && isnan(c.b_hi) && isnan(c.lr_crit);
            }
            fit_collapse_free(&c);
        }
        printf("collapse region, %d random materials: %d searches, truth inside %d\n", n, searches, cover);
        if (n < FIT_REGION_MIN_N)
            CHECK(searches == R && none && cover == 0, "%d points: a search, but no region (%d of %d)", n,
                  searches, R);
        else
            CHECK(searches == R && cover >= 0.9 * R && cover < R,
                  "%d points: the region covers the truth in %d of %d", n, cover, R);
    }

    /* one k_n: a cannot be identified, the flag says so and the surface is flat along a at b = 0 */
    make_jobs(0.03, 1);
    fit_collapse(jNc, jkn, jQ, jvs, jhc, NJ, &g, 0, &c);
    CHECK(c.status == FIT_OK && !c.a_identified && c.b_identified, "one kn: a not identified (%d %d)",
          c.a_identified, c.b_identified);
    CHECK(fabs(c.cells[0].r2_sum - c.cells[40 * 41].r2_sum) < 1e-9, "flat along a at b = 0");
    fit_collapse_free(&c);

    /* degenerate: no plug (h_c = 0 everywhere), two points, nothing */
    double hc0[NJ];
    for (int i = 0; i < NJ; i++)
        hc0[i] = 0;
    CHECK(fit_collapse(jNc, jkn, jQ, jvs, hc0, NJ, &g, 0, &c) == FIT_TOO_FEW && !c.cells && c.n == 0,
          "no plug points: not enough data");
    CHECK(isnan(c.a) && isnan(c.vs.exponent), "no plug points: NaN results");
    fit_collapse_free(&c);
    CHECK(fit_collapse(jNc, jkn, jQ, jvs, jhc, 2, &g, 0, &c) == FIT_TOO_FEW, "two points: not enough data");
    fit_collapse_free(&c);
    fit_collapse_free(NULL);
}

static void test_bins(void)
{
    /* I in bins of 0.01, C in bins of 0.02 */
    double I[7] = {0.012, 0.018, 0.015, 0.031, NAN, 0.012, 0.013};
    double C[7] = {0.001, 0.019, 0.005, 0.001, 0.01, 0.05, INFINITY};
    double mu[7] = {0.5, 0.6, NAN, 0.7, 1, 0.9, 1};
    const double *vals[2] = {I, mu};
    struct fit_bin *b;
    size_t nb;
    CHECK(fit_bin2d(C, I, 7, 0.02, 0.01, vals, 2, &b, &nb) == 0, "bin2d rc");
    CHECK(nb == 3, "three bins (%zu)", nb);
    if (nb == 3) {
        CHECK(b[0].ix == 0 && b[0].iy == 1 && b[0].n == 3, "bin (0,1): n %zu", b[0].n);
        CHECK(b[0].v[1].n == 2, "NaN value skipped for that value only (%zu)", b[0].v[1].n);
        CHECK_REL(fit_stats_mean(&b[0].v[1]), 0.55, 1e-12, "bin (0,1) mean mu");
        CHECK_REL(fit_stats_mean(&b[0].v[0]), 0.015, 1e-12, "bin (0,1) mean I");
        CHECK(b[1].ix == 0 && b[1].iy == 3 && b[2].ix == 2 && b[2].iy == 1, "sorted by (C bin, I bin)");
        CHECK(isnan(fit_stats_sd(&b[1].v[1])), "one point: sd undefined");
    }
    free(b);
    CHECK(fit_bin2d(C, I, 7, 0, 0.01, vals, 2, &b, &nb) == -1 && !b, "width 0 refused");
    struct fit_stats s = {0};
    double v[5] = {2, 4, 4, 4, 6};
    for (int i = 0; i < 5; i++)
        fit_stats_add(&s, v[i]);
    CHECK_REL(fit_stats_mean(&s), 4.0, 1e-15, "stats mean");
    CHECK_REL(fit_stats_sd(&s), sqrt(2.0), 1e-15, "stats sd");
    CHECK_REL(fit_stats_se(&s), sqrt(2.0 / 5.0), 1e-15, "stats se");
}

/* fit_curves_collapse: parallel lines in u = log10 x with known offsets (linear interpolation is exact on
 * them), a disjoint pair, identical curves, two constant curves for the binned measure, skipped points */
static void test_curves(void)
{
    /* group 0: u = -1 + 0.1 i (i = 0..20), y = 0.5 - 0.05 u; group 1: u = -0.55 + 0.13 j (j = 0..15), 0.01
     * higher; group 2: u = 1.05 + 0.1 k (k = 0..14), 0.03 higher: 0-1 and 1-2 overlap, 0-2 do not */
    double x[60], y[60];
    long g[60];
    size_t n = 0;
    const double c[3] = {0, 0.01, 0.03}, u0[3] = {-1, -0.55, 1.05}, du[3] = {0.1, 0.13, 0.1};
    const int np[3] = {21, 16, 15};
    for (int q = 0; q < 3; q++)
        for (int i = 0; i < np[q]; i++) {
            double u = u0[q] + du[q] * i;
            x[n] = pow(10, u);
            y[n] = 0.5 - 0.05 * u + c[q];
            g[n++] = 10 + q;
        }
    /* the d of each pair, counted from the definition: points of one inside the other's range */
    double ssq = 0;
    size_t m = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            if (a == b || (a + b == 2 && a != 1)) continue; /* the 0-2 pair does not overlap */
            double lo = u0[b], hi = u0[b] + du[b] * (np[b] - 1);
            for (int i = 0; i < np[a]; i++) {
                double u = u0[a] + du[a] * i;
                if (u >= lo && u <= hi) {
                    ssq += (c[a] - c[b]) * (c[a] - c[b]);
                    m++;
                }
            }
        }
    x[n] = -1; /* skipped: x <= 0, NaN y */
    y[n] = 0.5;
    g[n++] = 10;
    x[n] = 1;
    y[n] = NAN;
    g[n++] = 11;
    struct fit_curves fc;
    CHECK(fit_curves_collapse(x, y, g, n, 0.25, &fc) == 0, "curves rc");
    CHECK(fc.status == FIT_OK && fc.n == 52 && fc.n_groups == 3 && fc.n_curves == 3,
          "curves: %d n %zu groups %zu", fc.status, fc.n, fc.n_groups);
    CHECK(fc.n_pairs == 2, "two overlapping pairs (%zu)", fc.n_pairs);
    CHECK(fabs(fc.offset_max - 0.02) < 1e-12, "largest offset 0.02 (%.15g)", fc.offset_max);
    CHECK(fc.max_a == 12 && fc.max_b == 11, "group 12 above group 11 (%ld, %ld)", fc.max_a, fc.max_b);
    CHECK(m == 35 && fabs(fc.offset_rms - sqrt(ssq / (double)m)) < 1e-12, "rms offset %.15g over %zu d",
          fc.offset_rms, m);
    /* the same curve sampled twice at shifted points: no offset, the bins explain nearly all variance */
    n = 0;
    for (int q = 0; q < 2; q++)
        for (int i = 0; i < 30; i++) {
            double u = -1 + 0.1 * i + 0.05 * q;
            x[n] = pow(10, u);
            y[n] = 0.6 - 0.1 * u;
            g[n++] = q;
        }
    CHECK(fit_curves_collapse(x, y, g, n, 0.1, &fc) == 0 && fc.status == FIT_OK, "one curve");
    CHECK(fc.offset_max < 1e-12 && fc.offset_rms < 1e-12, "one curve: offsets %g %g", fc.offset_max,
          fc.offset_rms);
    CHECK(fc.eta2 > 0.99 && fc.scatter < 0.01, "one curve: eta2 %g, scatter %g", fc.eta2, fc.scatter);
    /* two constant curves 0.02 apart at the same u: each bin has one point of each, sd 0.02/sqrt(2) */
    n = 0;
    for (int q = 0; q < 2; q++)
        for (int i = 0; i < 10; i++) {
            x[n] = pow(10, 0.1 * i + 0.05);
            y[n] = 0.5 + 0.02 * q;
            g[n++] = q;
        }
    CHECK(fit_curves_collapse(x, y, g, n, 0.1, &fc) == 0, "constants rc");
    CHECK(fc.n_bins == 10 && fc.n_binned == 20, "ten shared bins (%zu, %zu points)", fc.n_bins, fc.n_binned);
    CHECK(fabs(fc.scatter - 0.02 / sqrt(2.0)) < 1e-12, "pooled scatter %.15g", fc.scatter);
    CHECK(fabs(fc.eta2) < 1e-9, "bins explain nothing: eta2 %g", fc.eta2);
    CHECK(fabs(fc.offset_max - 0.02) < 1e-12 && fc.max_a == 1, "constant offset %g", fc.offset_max);
    /* nothing to compare: one group, or no usable point; a bad width */
    CHECK(fit_curves_collapse(x, y, g, 10, 0.1, &fc) == 0 && fc.status == FIT_TOO_FEW && fc.n_pairs == 0 &&
              isnan(fc.offset_max) && isnan(fc.scatter) && fc.max_a == -1,
          "one group: not enough data");
    CHECK(fit_curves_collapse(x, y, g, 0, 0.1, &fc) == 0 && fc.status == FIT_TOO_FEW && fc.n == 0,
          "no point");
    CHECK(fit_curves_collapse(x, y, g, n, 0, &fc) == -1 && fc.status == FIT_TOO_FEW, "width 0 refused");
}

int main(void)
{
    test_exact_line();
    test_noisy_line();
    test_coverage();
    test_degenerate();
    test_power();
    test_trim();
    test_nc_eff();
    test_collapse();
    test_bins();
    test_curves();
    return test_report();
}
