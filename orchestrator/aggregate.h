/* aggregate.h: the analysis layer of sweep (`sweep aggregate`, `sweep report`). Reads the job tables
 * (jobs, results, result_scalars, job_profiles: schema/002-results.sql) and the run directories' result.h5
 * (schema/result-h5.md), and writes the derived tables of schema/010-analysis.sql: per job, per material
 * (model, N_c, k_n, Q), across materials, the (a, b) exponent search, the binned rheology and the
 * compaction of poured piles (phi against C^eff, paper Fig. 6).
 * Functions over a struct db handle; errors as -1 with the message in *cause (never on stderr).
 * Definitions of every number: docs/analysis.md. */
#ifndef SWEEP_AGGREGATE_H
#define SWEEP_AGGREGATE_H
#include <stddef.h>
#include <stdio.h>

#include "db.h"
#include "fit.h"

/* What the analysis can be told; aggregate_opts_default gives the documented defaults. */
struct aggregate_opts {
    const char *campaign;    /* NULL: every done job; else only the jobs of this campaign */
    double sample_dz;        /* 1.0 d: rheology samples are the profile nodes nearest to one every
                                sample_dz above the base (the paper's "data points"); <= 0: every node */
    int edge_points;         /* 6: samples dropped next to the base and next to the free surface */
    double i_min;            /* 0.01: samples with I below it are dropped (the plug, near the yield point) */
    double c_width, i_width; /* 0.02, 0.01: bin widths in C_eff and I */
    double i_qs_max;         /* 0.1: I range of the quasi-static mu0 fit per C_eff bin */
    double trend_width;      /* 0.1: width of the bands of I of rheology_trends: [0, w), [w, 2w), [2w, 3w),
                                from 3w on */
    struct fit_trim_opts trim; /* the thick-pile rule of the static loci (fit.h) */
    double sigma_min_stat;     /* > 0: fit the static loci on sigma >= this instead of the rule; default 0 */
    struct fit_grid grid;      /* (a, b) grid: a 0..1, b 0..1, 41 x 41 (step 0.025) */
    double lr_crit;            /* 5.991: chi2(2 dof) at 95 % for the region */
    int pile_edge_points;      /* 3: pile samples (one every sample_dz) dropped next to the base and next to
                                  the free surface (paper Fig. 6: "neglecting the data points adjacent to the
                                  rough base and the free surface") */
    double pile_log_width;     /* 0.1: bin width in log10 C^eff and log10 C of the binned collapse measure */
};
void aggregate_opts_default(struct aggregate_opts *o);

/* What one aggregation did (for the caller's message). */
struct aggregate_counts {
    size_t n_jobs, n_materials;
    size_t n_dyn_ok, n_stat_ok; /* material fits with status ok */
    size_t n_profiles, n_profiles_missing;
    size_t n_samples, n_bins;
    size_t n_searches;              /* exponent searches with status ok */
    size_t n_piles, n_pile_samples; /* settled pile jobs with used samples; their samples (pile_samples) */
};

/* aggregate_run: recompute every analysis table. The inputs are read in one read transaction (a consistent
 * snapshot; result.h5 files are read then, never under the write lock), the tables are created if missing
 * (schema/010-analysis.sql, idempotent DDL) and replaced in one BEGIN IMMEDIATE transaction, so a reader
 * sees the old analysis or the new one, never a mix, and a failure leaves the old one. Safe beside a
 * running `sweep run` (it waits for the write lock up to the busy timeout). opts NULL: defaults; counts may
 * be NULL. A job whose profiles cannot be read is analysed without them (job_analysis.profile_note says
 * why); that is not an error. Call it outside any transaction of the handle. Returns 0, or -1 with *cause
 * set. */
int aggregate_run(struct db *db, const struct aggregate_opts *opts, struct aggregate_counts *counts,
                  char **cause);

/* aggregate_report: from the analysis tables (run aggregate_run first), writes into outdir (created if
 * missing) report.md and PNG plots through gnuplot, each with its .gp script beside it (self-contained:
 * `gnuplot NAME.gp` redraws it). Without gnuplot the plots are skipped and the report says so. log (may be
 * NULL) gets one line per file written. Reads only. Returns 0, or -1 with *cause set (no analysis yet,
 * outdir not writable, a plot that gnuplot rejected). */
int aggregate_report(struct db *db, const char *outdir, FILE *log, char **cause);

/* aggregate_schema_sql: the text of schema/010-analysis.sql (embedded at build time). */
const char *aggregate_schema_sql(void);
#endif
