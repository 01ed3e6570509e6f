/* aggregate.c: see aggregate.h. Three phases:
 *   read     one read transaction over jobs/results/result_scalars/job_profiles/attempts, plus the result.h5
 *            of incline and pile jobs whose profiles are not in the database (HDF5 C API, checksums
 *            verified);
 *   compute  in memory, with fit.h: flags, per-material loci fits, pooled static fits, fits across
 *            materials, plug onset, exponent search, rheology selection and bins, pile samples and their
 *            collapse against C_eff and C, paper comparison;
 *   write    one BEGIN IMMEDIATE transaction: the analysis DDL (idempotent), DELETE of every analysis
 *            table, INSERT of the new rows, one analysis_runs row; COMMIT. Any failure rolls back.
 * Statements are prepared here with sqlite3_prepare_v2 and finalized here (not the handle's cache: the
 * cache evicts, and these are used once per aggregation). Definitions: docs/analysis.md. */
#include "aggregate.h"

#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jobs.h"
#include "measure.h" /* solver/measure.h: dem's own yield point, measured again on stored profiles */
#include "plot.h"
#include "xalloc.h"

/* schema/010-analysis.sql, embedded like schema_sql.c embeds the migrations (path relative to the
 * repository root where make runs) */
__asm__(".section .rodata\n"
        ".global sweep_schema_analysis\n"
        ".type sweep_schema_analysis, @object\n"
        "sweep_schema_analysis:\n"
        ".incbin \"schema/010-analysis.sql\"\n"
        ".byte 0\n"
        ".previous\n");
extern const char sweep_schema_analysis[];

const char *aggregate_schema_sql(void)
{
    return sweep_schema_analysis;
}

void aggregate_opts_default(struct aggregate_opts *o)
{
    memset(o, 0, sizeof *o);
    o->campaign = NULL;
    o->sample_dz = 1.0;
    o->edge_points = 6;
    o->i_min = 0.01;
    o->c_width = 0.02;
    o->i_width = 0.01;
    o->i_qs_max = 0.1;
    o->trend_width = 0.1;
    fit_trim_opts_default(&o->trim);
    o->sigma_min_stat = 0;
    o->grid = (struct fit_grid){0.0, 1.0, 41, 0.0, 1.0, 41};
    o->lr_crit = FIT_CHI2_2_95;
    o->pile_edge_points = 3;
    o->pile_log_width = 0.1;
}

/* ---- data read from the database ---- */

enum { Q_VX, Q_PHI, Q_GD, Q_I, Q_CEFF, Q_MU, Q_SZZ, Q_TXZ, NQ };
static const char *const qname[NQ] = {"v_x", "phi", "gamma_dot", "I", "C_eff", "mu", "sigma_zz", "tau_xz"};
/* the profile quantities an incline job needs (its rheology), and those a pile job needs (phi, C_eff, C) */
static const int qrequired[NQ] = {1, 1, 0, 1, 1, 1, 1, 1};
static const int prequired[NQ] = {0, 1, 0, 0, 1, 0, 1, 0};

struct profile {
    size_t nz;
    double *z, *q[NQ];   /* owned, nz each; NaN where undefined */
    unsigned char *keep; /* stored in profile_samples (granular nodes) */
    unsigned char *used; /* in the rheology pool (incline), in the compaction curves (pile) */
    const char **reason; /* static strings; NULL when used */
};

struct job {
    long long id;
    char *scene, *model, *run_dir;
    char *prepare; /* ramp: how the pile was brought to rest (params.prepare; NULL: the default, settle) */
    double Nc, kn, Q, theta, H, seed, replica;
    double nc_eff;
    const char *nc_eff_source;
    double v_s, h_c, phi_bulk, yield_z, yield_tau, yield_sigma;
    double has_plug, steady, arrested; /* 0/1, NaN when unknown */
    double theta_start, base_sigma, base_tau, flow_started, settled, z_surface, base_top;
    double wall_s, wall_s_attempts, sim_time, steps, pss, n_grains;
    int plug_flow;
    int have_prof;
    struct profile prof;
    const char *prof_source;
    char *prof_note;
    size_t rheo_samples;
    int material; /* has model, Nc, kn, Q */
    /* locus bookkeeping: used flag and reason (static strings) */
    int dyn_used, stat_used, pool_used;
    const char *dyn_reason, *stat_reason, *pool_reason;
};

static int is_scene(const struct job *j, const char *s)
{
    return j->scene && !strcmp(j->scene, s);
}
static int flag_is(double v, int want)
{
    return isfinite(v) && (v != 0) == want;
}

static double col_d(sqlite3_stmt *st, int i)
{
    int t = sqlite3_column_type(st, i);
    return t == SQLITE_INTEGER || t == SQLITE_FLOAT ? sqlite3_column_double(st, i) : NAN;
}

static char *col_s(sqlite3_stmt *st, int i)
{
    const unsigned char *s = sqlite3_column_text(st, i);
    return s && sqlite3_column_type(st, i) == SQLITE_TEXT ? xstrdup((const char *)s) : NULL;
}

static void profile_free(struct profile *p)
{
    free(p->z);
    for (int k = 0; k < NQ; k++)
        free(p->q[k]);
    free(p->keep);
    free(p->used);
    free(p->reason);
    memset(p, 0, sizeof *p);
}

static void profile_alloc(struct profile *p, size_t nz)
{
    p->nz = nz;
    p->z = xcalloc(nz ? nz : 1, sizeof *p->z);
    for (int k = 0; k < NQ; k++) {
        p->q[k] = xcalloc(nz ? nz : 1, sizeof(double));
        for (size_t i = 0; i < nz; i++)
            p->q[k][i] = NAN;
    }
    for (size_t i = 0; i < nz; i++)
        p->z[i] = NAN;
}

/* ---- result.h5 (schema/result-h5.md), read with the HDF5 C API; the solver's h5io is not linked ---- */

/* 64-bit FNV-1a (Fowler, Noll, Vo; constants from the public specification) of n doubles taken as
 * little-endian bytes: the `fnv1a64` attribute of every dataset of a dem file */
static uint64_t fnv1a64_le(const double *v, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    const unsigned char *p = (const unsigned char *)v;
    for (size_t i = 0; i < n; i++)
        for (size_t b = 0; b < sizeof(double); b++) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
            h ^= p[i * sizeof(double) + sizeof(double) - 1 - b];
#else
            h ^= p[i * sizeof(double) + b];
#endif
            h *= 0x100000001b3ULL;
        }
    return h;
}

static int h5_attr_str(hid_t obj, const char *name, char *buf, size_t n)
{
    int rc = -1;
    hid_t a = -1, t = -1, mt = -1;
    if (H5Aexists(obj, name) <= 0 || (a = H5Aopen(obj, name, H5P_DEFAULT)) < 0) goto done;
    if ((t = H5Aget_type(a)) < 0 || H5Tget_class(t) != H5T_STRING) goto done;
    if (H5Tis_variable_str(t) > 0) {
        char *s = NULL;
        mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, H5T_VARIABLE);
        if (H5Aread(a, mt, &s) < 0 || !s) goto done;
        snprintf(buf, n, "%s", s);
        H5free_memory(s);
    } else {
        size_t sz = H5Tget_size(t);
        char *s = xcalloc(sz + 1, 1);
        mt = H5Tcopy(t);
        if (H5Aread(a, mt, s) < 0) {
            free(s);
            goto done;
        }
        snprintf(buf, n, "%s", s);
        free(s);
    }
    rc = 0;
done:
    if (mt >= 0) H5Tclose(mt);
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    return rc;
}

static int h5_attr_num(hid_t obj, const char *name, hid_t mem_type, void *out)
{
    hid_t a = -1;
    int rc = -1;
    if (H5Aexists(obj, name) > 0 && (a = H5Aopen(obj, name, H5P_DEFAULT)) >= 0 &&
        H5Aread(a, mem_type, out) >= 0)
        rc = 0;
    if (a >= 0) H5Aclose(a);
    return rc;
}

/* one 1-D float dataset with its checksum: 0 read, 1 absent, -1 bad (*cause) */
static int h5_dataset(hid_t f, const char *path, double **out, size_t *n, char **cause)
{
    hid_t d = -1, s = -1, t = -1;
    int rc = -1;
    *out = NULL;
    if (H5Lexists(f, "/profiles", H5P_DEFAULT) <= 0 || H5Lexists(f, path, H5P_DEFAULT) <= 0) return 1;
    if ((d = H5Dopen2(f, path, H5P_DEFAULT)) < 0) {
        set_cause(cause, "%s: cannot open", path);
        goto done;
    }
    hsize_t dims[2] = {0, 0};
    if ((t = H5Dget_type(d)) < 0 || H5Tget_class(t) != H5T_FLOAT || (s = H5Dget_space(d)) < 0 ||
        H5Sget_simple_extent_ndims(s) != 1 || H5Sget_simple_extent_dims(s, dims, NULL) != 1) {
        set_cause(cause, "%s: not a 1-D float dataset", path);
        goto done;
    }
    *n = (size_t)dims[0];
    *out = xcalloc(*n ? *n : 1, sizeof **out);
    if (*n && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, *out) < 0) {
        set_cause(cause, "%s: cannot read", path);
        goto done;
    }
    uint64_t stored = 0;
    if (h5_attr_num(d, "fnv1a64", H5T_NATIVE_UINT64, &stored) != 0) {
        set_cause(cause, "%s: no fnv1a64 checksum attribute", path);
        goto done;
    }
    if (stored != fnv1a64_le(*out, *n)) {
        set_cause(cause, "%s: checksum mismatch (file corrupt)", path);
        goto done;
    }
    rc = 0;
done:
    if (rc != 0) {
        free(*out);
        *out = NULL;
    }
    if (t >= 0) H5Tclose(t);
    if (s >= 0) H5Sclose(s);
    if (d >= 0) H5Dclose(d);
    return rc;
}

/* the profiles of path into p, with the quantities req[] marks required: 0, or -1 with *cause (the job is
 * then analysed without profiles) */
static int h5_profiles(const char *path, const int *req, struct profile *p, char **cause)
{
    H5E_auto2_t efn = NULL;
    void *edata = NULL;
    H5Eget_auto2(H5E_DEFAULT, &efn, &edata);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* failures are reported through *cause, not on stderr */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS), f = -1;
    int rc = -1;
    double *arr[NQ + 1] = {0};
    size_t len[NQ + 1] = {0};
    H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
#if H5_VERSION_GE(1, 10, 7)
    H5Pset_file_locking(fapl, 0, 1); /* read-only, never written in place: no locks (cluster file systems) */
#endif
    if (access(path, R_OK) != 0) {
        set_cause(cause, "%s: %s", path, strerror(errno));
        goto done;
    }
    if ((f = H5Fopen(path, H5F_ACC_RDONLY, fapl)) < 0) {
        set_cause(cause, "%s: not a readable HDF5 file", path);
        goto done;
    }
    char lay[64] = "";
    long long ver = 0, complete = 0;
    if (h5_attr_str(f, "layout", lay, sizeof lay) != 0 || strcmp(lay, "cohesim-result") != 0) {
        set_cause(cause, "%s: layout '%s', expected cohesim-result", path, lay);
        goto done;
    }
    if (h5_attr_num(f, "layout_version", H5T_NATIVE_LLONG, &ver) != 0 || ver < 1 || ver > 1) {
        set_cause(cause, "%s: layout version %lld, this sweep reads 1", path, ver);
        goto done;
    }
    if (h5_attr_num(f, "complete", H5T_NATIVE_LLONG, &complete) != 0 || complete != 1) {
        set_cause(cause, "%s: incomplete file (no complete marker)", path);
        goto done;
    }
    int r = h5_dataset(f, "/profiles/z", &arr[NQ], &len[NQ], cause);
    if (r != 0) {
        if (r == 1) set_cause(cause, "%s: no /profiles (the run never reached an averaging stage)", path);
        goto done;
    }
    for (int k = 0; k < NQ; k++) {
        char *dp = xasprintf("/profiles/%s", qname[k]);
        r = h5_dataset(f, dp, &arr[k], &len[k], cause);
        if (r == 1 && req[k]) set_cause(cause, "%s: no dataset %s", path, dp);
        free(dp);
        if (r < 0 || (r == 1 && req[k])) goto done;
        if (r == 0 && len[k] != len[NQ]) {
            set_cause(cause, "%s: /profiles/%s has %zu values, z has %zu", path, qname[k], len[k], len[NQ]);
            goto done;
        }
    }
    profile_alloc(p, len[NQ]);
    memcpy(p->z, arr[NQ], len[NQ] * sizeof(double));
    for (int k = 0; k < NQ; k++)
        if (arr[k]) memcpy(p->q[k], arr[k], len[NQ] * sizeof(double));
    rc = 0;
done:
    for (int k = 0; k <= NQ; k++)
        free(arr[k]);
    if (f >= 0) H5Fclose(f);
    H5Pclose(fapl);
    H5Eset_auto2(H5E_DEFAULT, efn, edata);
    return rc;
}

/* profiles from job_profiles with the quantities req[] marks required: 1 loaded, 0 none there (or one
 * required quantity missing), -1 database error */
static int db_profiles(sqlite3 *h, long long job_id, const int *req, struct profile *p, char **cause)
{
    sqlite3_stmt *st = NULL;
    int rc = -1;
    if (sqlite3_prepare_v2(h, "SELECT quantity, i, z, value FROM job_profiles WHERE job_id = ? ORDER BY i",
                           -1, &st, NULL) != SQLITE_OK) {
        set_cause(cause, "cannot read job_profiles: %s", sqlite3_errmsg(h));
        return -1;
    }
    sqlite3_bind_int64(st, 1, job_id);
    long long imax = -1;
    int s;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        long long i = sqlite3_column_int64(st, 1);
        if (i > imax) imax = i;
    }
    if (s != SQLITE_DONE) {
        set_cause(cause, "cannot read job_profiles: %s", sqlite3_errmsg(h));
        goto done;
    }
    if (imax < 0 || imax > 10000000) {
        rc = 0;
        goto done;
    }
    profile_alloc(p, (size_t)imax + 1);
    int have[NQ] = {0};
    sqlite3_reset(st);
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        const char *q = (const char *)sqlite3_column_text(st, 0);
        long long i = sqlite3_column_int64(st, 1);
        if (i < 0 || !q) continue;
        p->z[i] = col_d(st, 2);
        for (int k = 0; k < NQ; k++)
            if (!strcmp(q, qname[k])) {
                p->q[k][i] = col_d(st, 3);
                have[k] = 1;
            }
    }
    rc = 1;
    for (int k = 0; k < NQ; k++)
        if (req[k] && !have[k]) rc = 0; /* incomplete: fall back on result.h5 */
    if (rc == 0) profile_free(p);
done:
    sqlite3_finalize(st);
    return rc;
}

struct input {
    struct job *j;
    size_t nj;
    size_t n_profiles, n_missing, n_no_material;
};

static void input_free(struct input *in)
{
    for (size_t i = 0; i < in->nj; i++) {
        struct job *j = &in->j[i];
        free(j->scene);
        free(j->model);
        free(j->run_dir);
        free(j->prepare);
        free(j->prof_note);
        profile_free(&j->prof);
    }
    free(in->j);
    memset(in, 0, sizeof *in);
}

static const char read_sql[] =
    "SELECT j.id, j.scene, j.model, j.Nc, j.kn, j.Q, j.theta, j.H, j.seed, j.replica, j.Nc_eff, j.run_dir, "
    "r.v_s, r.h_c, r.phi_bulk, r.yield_z, r.yield_tau, r.yield_sigma, r.steady, r.arrested, r.theta_start, "
    "r.base_sigma, r.base_tau, r.wall_s, r.sim_time, r.steps, r.particle_steps_per_s, r.n_grains, "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'has_plug'), "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'flow_started'), "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'settled'), "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'z_surface'), "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'base_top'), "
    "(SELECT value FROM result_scalars s WHERE s.job_id = j.id AND s.key = 'Nc_eff'), "
    "(SELECT sum(a.wall_s) FROM attempts a WHERE a.job_id = j.id), "
    "json_extract(j.params, '$.params.prepare') "
    "FROM jobs j JOIN results r ON r.job_id = j.id "
    "WHERE j.state = 'done' AND j.scene IN ('incline', 'ramp', 'pile') AND (?1 IS NULL OR EXISTS ("
    "SELECT 1 FROM campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id "
    "WHERE cj.job_id = j.id AND c.name = ?1)) ORDER BY j.id";

static void job_from_row(sqlite3_stmt *st, struct job *j)
{
    memset(j, 0, sizeof *j);
    j->id = sqlite3_column_int64(st, 0);
    j->scene = col_s(st, 1);
    j->model = col_s(st, 2);
    double *dst[] = {&j->Nc, &j->kn, &j->Q, &j->theta, &j->H, &j->seed, &j->replica, &j->nc_eff};
    for (int k = 0; k < 8; k++)
        *dst[k] = col_d(st, 3 + k);
    j->run_dir = col_s(st, 11);
    double *res[] = {&j->v_s,         &j->h_c,      &j->phi_bulk,     &j->yield_z,     &j->yield_tau,
                     &j->yield_sigma, &j->steady,   &j->arrested,     &j->theta_start, &j->base_sigma,
                     &j->base_tau,    &j->wall_s,   &j->sim_time,     &j->steps,       &j->pss,
                     &j->n_grains,    &j->has_plug, &j->flow_started, &j->settled,     &j->z_surface,
                     &j->base_top};
    for (int k = 0; k < 21; k++)
        *res[k] = col_d(st, 12 + k);
    double dem_nc_eff = col_d(st, 33);
    j->wall_s_attempts = col_d(st, 34);
    j->prepare = col_s(st, 35);
    /* N_c^eff of the job's model: the value sweep stored (jobs.c nc_eff), else the same formula here, else
     * the solver's own (summary.yaml), e.g. for hooke_dmt_hyst, which the formulas of the paper do not cover
     */
    double v;
    if (isfinite(j->nc_eff)) {
        j->nc_eff_source = "model";
    } else if (j->model && nc_eff(j->model, j->Nc, j->kn, j->Q, &v)) {
        j->nc_eff = v;
        j->nc_eff_source = "model";
    } else if (isfinite(dem_nc_eff)) {
        j->nc_eff = dem_nc_eff;
        j->nc_eff_source = "dem";
    }
    j->material = j->model && isfinite(j->Nc) && isfinite(j->kn) && isfinite(j->Q);
}

static int read_input(struct db *db, const struct aggregate_opts *o, struct input *in, char **cause)
{
    sqlite3 *h = db_sql(db);
    sqlite3_stmt *st = NULL;
    int rc = -1, s;
    memset(in, 0, sizeof *in);
    if (sqlite3_exec(h, "BEGIN", NULL, NULL, NULL) != SQLITE_OK) {
        set_cause(cause, "cannot start a read transaction: %s", sqlite3_errmsg(h));
        return -1;
    }
    if (o->campaign) {
        if (sqlite3_prepare_v2(h, "SELECT 1 FROM campaigns WHERE name = ?", -1, &st, NULL) != SQLITE_OK)
            goto sqlerr;
        sqlite3_bind_text(st, 1, o->campaign, -1, SQLITE_TRANSIENT);
        s = sqlite3_step(st);
        sqlite3_finalize(st);
        st = NULL;
        if (s != SQLITE_ROW) {
            set_cause(cause, "no campaign named %s in %s", o->campaign, db_path(db));
            goto done;
        }
    }
    if (sqlite3_prepare_v2(h, read_sql, -1, &st, NULL) != SQLITE_OK) goto sqlerr;
    if (o->campaign) sqlite3_bind_text(st, 1, o->campaign, -1, SQLITE_TRANSIENT);
    size_t cap = 0;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        if (in->nj == cap) {
            cap = cap ? 2 * cap : 64;
            in->j = xreallocarray(in->j, cap, sizeof *in->j);
        }
        job_from_row(st, &in->j[in->nj++]);
    }
    if (s != SQLITE_DONE) goto sqlerr;
    sqlite3_finalize(st);
    st = NULL;
    for (size_t i = 0; i < in->nj; i++) {
        struct job *j = &in->j[i];
        if (!j->material && (is_scene(j, "incline") || is_scene(j, "ramp"))) in->n_no_material++;
        if (!is_scene(j, "incline") && !is_scene(j, "pile")) continue;
        const int *req = is_scene(j, "pile") ? prequired : qrequired;
        int r = db_profiles(h, j->id, req, &j->prof, cause);
        if (r < 0) goto done;
        if (r == 1) {
            j->have_prof = 1;
            j->prof_source = "job_profiles";
        } else if (j->run_dir) {
            char *dir = j->run_dir[0] == '/' ? xstrdup(j->run_dir) : path_join(db_dir(db), j->run_dir);
            char *path = path_join(dir, "result.h5"), *why = NULL;
            if (h5_profiles(path, req, &j->prof, &why) == 0) {
                j->have_prof = 1;
                j->prof_source = "result.h5";
            } else {
                j->prof_note = why;
                why = NULL;
            }
            free(why);
            free(path);
            free(dir);
        } else {
            j->prof_note = xstrdup("no run directory");
        }
        if (j->have_prof)
            in->n_profiles++;
        else
            in->n_missing++;
    }
    rc = 0;
    goto done;
sqlerr:
    set_cause(cause, "cannot read the results: %s", sqlite3_errmsg(h));
done:
    sqlite3_finalize(st);
    sqlite3_exec(h, rc == 0 ? "COMMIT" : "ROLLBACK", NULL, NULL, NULL);
    if (rc != 0) input_free(in);
    return rc;
}

/* ---- compute ---- */

struct material {
    const char *model;
    double Nc, kn, Q, nc_eff;
    size_t n_jobs, n_dyn_points, n_dyn_excl, n_stat_points;
    struct fit_line dyn, stat;
    double theta_min, theta_max, sigma_min;
    char *note_dyn, *note_stat;
};

struct pooled {
    const char *model;
    double Nc;
    size_t n_materials, n_points;
    struct fit_line f;
    double sigma_min;
    char *note;
};

struct scaling {
    const char *relation, *model, *form;
    struct fit_line f;
    double paper_slope, paper_intercept;
    char *note;
};

struct onset {
    const char *model;
    double theta;
    size_t n_jobs, n_plug;
    double max_no, min_plug, onset;
    int overlap;
    const char *status;
};

struct search {
    const char *model;
    double theta;
    struct fit_collapse c;
    struct fit_cell paper;
    char *grid;
};

struct rbin {
    const char *model;
    struct fit_bin b; /* v[0] I, v[1] C_eff, v[2] mu, v[3] phi */
    size_t n_jobs;
    long last_job;
};

struct cbin {
    const char *model;
    long ix;
    size_t n, n_fit;
    double c_mean, phi_mean;
    struct fit_line f;
};

/* the collapse of the piles' phi against one variable ('C_eff' or 'C'), per model (pile_collapse) */
struct pcollapse {
    const char *model, *variable;
    size_t n_piles, n_used_piles, n_zero; /* pile jobs of the model; with used samples; samples at x = 0 */
    struct fit_curves c;
    long long max_a, max_b; /* job ids of the pair with the largest offset (0: none) */
    char *note;
};

struct compare {
    const char *quantity, *model;
    double value, se, paper, tol;
    size_t n;
    int above; /* within = value > paper (a lower bound: E9's non-collapse), not |value - paper| <= tol */
    int sign;  /* a trend (E8): within = 1 when sign * value > 2 se, 0 when < -2 se, else NULL */
    char *note;
};

/* a job's yield point measured again with threshold plug_frac (yield_criterion_jobs) */
struct ycjob {
    long long job_id;
    double plug_frac;
    const char *status;
    int has_plug;
    double h_c, z_y, sigma, tau;
};

/* mu0 against C_eff with one quasi-static I range (rheology_qs_sensitivity) */
struct qsrow {
    const char *model;
    double i_qs_max;
    size_t n_cbins;       /* C_eff bins whose quasi-static line has errors */
    double c_min, c_max;  /* their mean C_eff range */
    struct fit_line f;    /* mu0 = intercept + slope C_eff */
};

/* mu and phi against C_eff at fixed I, in one band of I (rheology_trends, compute_trend) */
struct trend {
    const char *model;
    double i_lo, i_hi;          /* the band of bin-mean I: [i_lo, i_hi) */
    size_t n_samples, n_bins;   /* samples and 2D bins in I bins with two or more C_eff bins */
    size_t n_ibins;             /* those I bins */
    double c_min, c_max;        /* their bins' mean C_eff range */
    double slope[2], se[2];     /* d mu/d C_eff and d phi/d C_eff, with standard errors */
    int status;                 /* FIT_OK, FIT_TOO_FEW (under TREND_MIN_DOF residual degrees of freedom) or
                                   FIT_DEGENERATE (C_eff constant within every I bin) */
};

/* the dynamic-yield numbers of one model with one threshold (yield_criterion_fits) */
struct ycfit {
    const char *model;
    double plug_frac;
    size_t n_loci;
    double mu, mu_se, k, k_se;
    double theta, max_no, min_plug, onset;
    const char *onset_status;
};

struct analysis {
    const struct aggregate_opts *o;
    struct input in;
    struct material *m;
    size_t nm;
    struct pooled *p;
    size_t np;
    struct scaling *s;
    size_t ns;
    struct onset *on;
    size_t non;
    struct search *se;
    size_t nse;
    struct rbin *rb;
    size_t nrb;
    struct cbin *cb;
    size_t ncb;
    struct pcollapse *pc;
    size_t npc;
    struct compare *cmp;
    size_t ncmp;
    struct ycjob *yj; /* the yield criterion (compute_criteria) */
    size_t nyj;
    struct ycfit *yf;
    size_t nyf;
    struct qsrow *qs; /* the quasi-static I range (compute_rheology) */
    size_t nqs;
    struct trend *tr; /* trends in C_eff at fixed I (compute_rheology) */
    size_t ntr;
    const char **models;
    size_t nmodels;
};

#define PUSH(arr, n)                                                                                         \
    (arr = xreallocarray(arr, (n) + 1, sizeof *(arr)), memset(&(arr)[n], 0, sizeof *(arr)), &(arr)[(n)++])

/* everything computed from the input (not the input, nor the list of models) */
static void analysis_free_derived(struct analysis *a)
{
    for (size_t i = 0; i < a->nm; i++) {
        free(a->m[i].note_dyn);
        free(a->m[i].note_stat);
    }
    for (size_t i = 0; i < a->np; i++)
        free(a->p[i].note);
    for (size_t i = 0; i < a->ns; i++)
        free(a->s[i].note);
    for (size_t i = 0; i < a->nse; i++) {
        fit_collapse_free(&a->se[i].c);
        free(a->se[i].grid);
    }
    for (size_t i = 0; i < a->ncmp; i++)
        free(a->cmp[i].note);
    for (size_t i = 0; i < a->npc; i++)
        free(a->pc[i].note);
    free(a->pc);
    free(a->m);
    free(a->p);
    free(a->s);
    free(a->on);
    free(a->se);
    free(a->rb);
    free(a->cb);
    free(a->cmp);
    free(a->yj);
    free(a->yf);
    free(a->qs);
    free(a->tr);
}

static void analysis_free(struct analysis *a)
{
    analysis_free_derived(a);
    free(a->models);
    input_free(&a->in);
}

static int cmp_d(double x, double y)
{
    return x < y ? -1 : x > y;
}

/* order of the material keys (model, Nc, kn, Q) */
static int cmp_material(const struct job *a, const struct job *b)
{
    int c = strcmp(a->model, b->model);
    if (!c) c = cmp_d(a->Nc, b->Nc);
    if (!c) c = cmp_d(a->kn, b->kn);
    if (!c) c = cmp_d(a->Q, b->Q);
    return c;
}

static int cmp_id(const struct job *a, const struct job *b)
{
    return a->id < b->id ? -1 : a->id > b->id;
}

/* sort keys: material, then theta, then id */
static int by_material(const void *pa, const void *pb)
{
    const struct job *a = *(struct job *const *)pa, *b = *(struct job *const *)pb;
    int c = cmp_material(a, b);
    if (!c) c = cmp_d(a->theta, b->theta);
    return c ? c : cmp_id(a, b);
}

/* sort keys: material, then id */
static int by_model_nc(const void *pa, const void *pb)
{
    const struct job *a = *(struct job *const *)pa, *b = *(struct job *const *)pb;
    const int c = cmp_material(a, b);
    return c ? c : cmp_id(a, b);
}

static int by_model_theta(const void *pa, const void *pb)
{
    const struct job *a = *(struct job *const *)pa, *b = *(struct job *const *)pb;
    int c = strcmp(a->model, b->model);
    if (!c) c = cmp_d(a->theta, b->theta);
    return c ? c : cmp_id(a, b);
}

static int same_material(const struct job *a, const struct job *b)
{
    return !strcmp(a->model, b->model) && a->Nc == b->Nc && a->kn == b->kn && a->Q == b->Q;
}

/* the jobs of scene (NULL: incline or ramp) that define a material, as a sorted pointer array */
static struct job **material_jobs(struct input *in, const char *scene, int (*cmp)(const void *, const void *),
                                  size_t *n)
{
    struct job **v = xcalloc(in->nj ? in->nj : 1, sizeof *v);
    *n = 0;
    for (size_t i = 0; i < in->nj; i++) {
        struct job *j = &in->j[i];
        if (!j->material) continue;
        if (scene ? !is_scene(j, scene) : !(is_scene(j, "incline") || is_scene(j, "ramp"))) continue;
        v[(*n)++] = j;
    }
    qsort(v, *n, sizeof *v, cmp);
    return v;
}

static void job_flags(struct job *j)
{
    int plug = flag_is(j->has_plug, 1) || (!isfinite(j->has_plug) && j->h_c > 0);
    j->plug_flow = is_scene(j, "incline") && flag_is(j->steady, 1) && !flag_is(j->arrested, 1) && plug &&
                   j->h_c > 0 && j->v_s > 0;
}

/* the dynamic point of an incline job: 1 usable, else 0 with the reason */
static int dyn_point(struct job *j)
{
    if (!flag_is(j->steady, 1))
        j->dyn_reason = "not_steady";
    else if (flag_is(j->arrested, 1))
        j->dyn_reason = "arrested";
    else if (flag_is(j->has_plug, 0) || !(j->h_c > 0))
        j->dyn_reason = "no_plug";
    else if (!isfinite(j->yield_sigma) || !isfinite(j->yield_tau))
        j->dyn_reason = "no_yield_point";
    else
        j->dyn_reason = NULL;
    return j->dyn_reason == NULL;
}

static const char *stat_invalid(const struct job *j)
{
    if (flag_is(j->flow_started, 0)) return "flow_did_not_start";
    if (flag_is(j->settled, 0)) return "not_settled";
    if (!isfinite(j->base_sigma) || !isfinite(j->base_tau)) return "no_base_stress";
    return NULL;
}

static int flow_prepared(const struct job *j)
{
    return j->prepare && !strcmp(j->prepare, "flow");
}

static void note_fit(struct sbuf *b, const struct fit_line *f, const char *what)
{
    switch (f->status) {
    case FIT_TOO_FEW:
        sbuf_addf(b, "not enough data: %zu usable %s (a line needs 2, its errors 3)", f->n, what);
        break;
    case FIT_EXACT:
        sbuf_addf(b, "2 %s: the line through them, no errors", what);
        break;
    case FIT_DEGENERATE:
        sbuf_addf(b, "vertical locus: the %zu %s share one sigma", f->n, what);
        break;
    default:
        sbuf_addf(b, "%zu %s", f->n, what);
    }
}

/* reason counts of a set of jobs, appended as "; excluded: 2 no_plug, 1 not_steady" */
static void note_reasons(struct sbuf *b, struct job **v, size_t n, int which)
{
    const char *seen[16];
    size_t cnt[16], ns = 0;
    for (size_t i = 0; i < n; i++) {
        const char *r = which == 0 ? v[i]->dyn_reason : which == 1 ? v[i]->stat_reason : v[i]->pool_reason;
        if (!r) continue;
        size_t k = 0;
        while (k < ns && strcmp(seen[k], r))
            k++;
        if (k == ns && ns < 16) {
            seen[ns] = r;
            cnt[ns++] = 0;
        }
        if (k < ns) cnt[k]++;
    }
    for (size_t k = 0; k < ns; k++)
        sbuf_addf(b, "%s%zu %s", k ? ", " : "; excluded: ", cnt[k], seen[k]);
}

/* the static fit of the points (sigma, tau) of v[0..n) with the thick-pile rule (or sigma >= sigma_min);
 * sets used/reason through pick (1: material fit, 2: pooled fit). The two preparations of a ramp's pile
 * (dem ramp --prepare) give different loci (docs/validation.md, D8 and D8-flow; docs/results.md, Fig. 4B),
 * so they are never fitted together: where the set has a valid point of a pile prepared as the paper's
 * (a stopped flow, prepare = flow), the settled piles are left out ("settle_preparation"). */
static void static_fit(const struct aggregate_opts *o, struct job **v, size_t n, int pick, struct fit_line *f,
                       size_t *npoints, double *sigma_min)
{
    double *x = xcalloc(n ? n : 1, sizeof *x), *y = xcalloc(n ? n : 1, sizeof *y);
    unsigned char *used = xcalloc(n ? n : 1, 1);
    size_t m = 0;
    int any_flow = 0;
    for (size_t i = 0; i < n; i++)
        any_flow |= !stat_invalid(v[i]) && flow_prepared(v[i]);
    for (size_t i = 0; i < n; i++) {
        const char *bad = stat_invalid(v[i]);
        if (!bad && any_flow && !flow_prepared(v[i])) bad = "settle_preparation";
        x[i] = bad ? NAN : v[i]->base_sigma;
        y[i] = bad ? NAN : v[i]->base_tau;
        if (!bad) m++;
        if (pick == 1)
            v[i]->stat_reason = bad;
        else
            v[i]->pool_reason = bad;
    }
    *npoints = m;
    if (o->sigma_min_stat > 0) {
        for (size_t i = 0; i < n; i++) {
            used[i] = isfinite(x[i]) && x[i] >= o->sigma_min_stat;
            if (isfinite(x[i]) && !used[i]) x[i] = y[i] = NAN;
        }
        fit_line(x, y, NULL, n, f);
    } else {
        fit_line_upper(x, y, n, &o->trim, used, f);
    }
    *sigma_min = NAN;
    for (size_t i = 0; i < n; i++) {
        int valid = pick == 1 ? !v[i]->stat_reason : !v[i]->pool_reason;
        const char *r =
            valid && !used[i] ? (o->sigma_min_stat > 0 ? "below_sigma_min" : "thin_pile_tail") : NULL;
        if (pick == 1) {
            v[i]->stat_used = used[i];
            if (r) v[i]->stat_reason = r;
        } else {
            v[i]->pool_used = used[i];
            if (r) v[i]->pool_reason = r;
        }
        if (used[i] && !(v[i]->base_sigma >= *sigma_min)) *sigma_min = v[i]->base_sigma;
    }
    free(x);
    free(y);
    free(used);
}

static void compute_materials(struct analysis *a)
{
    size_t n;
    struct job **v = material_jobs(&a->in, NULL, by_material, &n);
    for (size_t s = 0; s < n;) {
        size_t e = s;
        while (e < n && same_material(v[s], v[e]))
            e++;
        struct material *m = PUSH(a->m, a->nm);
        m->model = v[s]->model;
        m->Nc = v[s]->Nc;
        m->kn = v[s]->kn;
        m->Q = v[s]->Q;
        m->nc_eff = v[s]->nc_eff;
        m->n_jobs = e - s;
        /* dynamic locus over the incline jobs */
        struct job **inc = xcalloc(e - s, sizeof *inc), **ramp = xcalloc(e - s, sizeof *ramp);
        size_t ni = 0, nr = 0;
        for (size_t k = s; k < e; k++) {
            if (is_scene(v[k], "incline"))
                inc[ni++] = v[k];
            else
                ramp[nr++] = v[k];
        }
        double *x = xcalloc(ni ? ni : 1, sizeof *x), *y = xcalloc(ni ? ni : 1, sizeof *y);
        m->theta_min = m->theta_max = NAN;
        for (size_t k = 0; k < ni; k++) {
            int ok = dyn_point(inc[k]);
            inc[k]->dyn_used = ok;
            x[k] = ok ? inc[k]->yield_sigma : NAN;
            y[k] = ok ? inc[k]->yield_tau : NAN;
            if (ok) {
                m->n_dyn_points++;
                if (!(inc[k]->theta >= m->theta_min)) m->theta_min = inc[k]->theta;
                if (!(inc[k]->theta <= m->theta_max)) m->theta_max = inc[k]->theta;
            } else {
                m->n_dyn_excl++;
            }
        }
        fit_line(x, y, NULL, ni, &m->dyn);
        struct sbuf b = {0};
        note_fit(&b, &m->dyn, "yield points");
        note_reasons(&b, inc, ni, 0);
        if (ni == 0) sbuf_add(&b, " (no incline job)");
        m->note_dyn = sbuf_take(&b);
        /* static locus over the ramp jobs */
        static_fit(a->o, ramp, nr, 1, &m->stat, &m->n_stat_points, &m->sigma_min);
        note_fit(&b, &m->stat, "static points");
        note_reasons(&b, ramp, nr, 1);
        if (nr == 0) sbuf_add(&b, " (no ramp job)");
        m->note_stat = sbuf_take(&b);
        free(x);
        free(y);
        free(inc);
        free(ramp);
        s = e;
    }
    free(v);
    /* pooled static loci per (model, Nc) */
    v = material_jobs(&a->in, "ramp", by_model_nc, &n);
    for (size_t s = 0; s < n;) {
        size_t e = s;
        while (e < n && !strcmp(v[e]->model, v[s]->model) && v[e]->Nc == v[s]->Nc)
            e++;
        struct pooled *p = PUSH(a->p, a->np);
        p->model = v[s]->model;
        p->Nc = v[s]->Nc;
        for (size_t k = s; k < e; k++)
            if (k == s || !same_material(v[k], v[k - 1])) p->n_materials++;
        static_fit(a->o, v + s, e - s, 2, &p->f, &p->n_points, &p->sigma_min);
        struct sbuf b = {0};
        note_fit(&b, &p->f, "static points");
        note_reasons(&b, v + s, e - s, 2);
        p->note = sbuf_take(&b);
        s = e;
    }
    free(v);
}

static void models_list(struct analysis *a)
{
    for (size_t i = 0; i < a->in.nj; i++) {
        const char *m = a->in.j[i].model;
        if (!m) continue;
        size_t k = 0;
        while (k < a->nmodels && strcmp(a->models[k], m))
            k++;
        if (k == a->nmodels) *PUSH(a->models, a->nmodels) = m;
    }
}

static const char *paper_note(const char *model)
{
    return strcmp(model, "hooke_jkr") ? "paper value is for hooke_jkr" : NULL;
}

/* The rule of the fits across materials (scaling_fits, paper_comparison): a line counts when it has errors,
 * i.e. three points or more (FIT_OK) and a positive standard error of the estimate used; a line through two
 * points has none, and for a yield locus its intercept is an extrapolation over a narrow sigma span. */
static int has_errors(const struct fit_line *f, double se)
{
    return f->status == FIT_OK && se > 0;
}

static void add_scaling(struct analysis *a, const char *relation, const char *model, const char *form,
                        const double *x, const double *y, const double *w, size_t n, double ps, double pi)
{
    struct scaling *s = PUSH(a->s, a->ns);
    s->relation = relation;
    s->model = model;
    s->form = form;
    s->paper_slope = ps;
    s->paper_intercept = pi;
    if (!strcmp(form, "proportional"))
        fit_proportional(x, y, w, n, &s->f);
    else
        fit_line(x, y, w, n, &s->f);
    struct sbuf b = {0};
    if (s->f.status == FIT_TOO_FEW)
        sbuf_addf(&b, "not enough data: %zu point(s)", s->f.n);
    else if (s->f.status == FIT_DEGENERATE)
        sbuf_addf(&b, "x does not vary over the %zu points", s->f.n);
    else if (s->f.status == FIT_EXACT)
        sbuf_addf(&b, "%zu point(s): no errors", s->f.n);
    if (paper_note(model)) sbuf_addf(&b, "%s%s", b.len ? "; " : "", paper_note(model));
    s->note = b.len ? sbuf_take(&b) : NULL;
}

static void compute_scaling(struct analysis *a)
{
    for (size_t k = 0; k < a->nmodels; k++) {
        const char *model = a->models[k];
        size_t cap = a->nm + a->np + a->ncb + 1, n = 0;
        double *x = xcalloc(cap, sizeof *x), *y = xcalloc(cap, sizeof *y), *w = xcalloc(cap, sizeof *w);
        /* only loci with errors (has_errors), each weighted by 1/se(tau_c_dyn)^2 */
        for (size_t i = 0; i < a->nm; i++)
            if (!strcmp(a->m[i].model, model) && has_errors(&a->m[i].dyn, a->m[i].dyn.se_intercept) &&
                isfinite(a->m[i].nc_eff)) {
                x[n] = a->m[i].nc_eff;
                w[n] = 1.0 / (a->m[i].dyn.se_intercept * a->m[i].dyn.se_intercept);
                y[n++] = a->m[i].dyn.intercept;
            }
        add_scaling(a, "tau_c_dyn~Nc_eff", model, "proportional", x, y, w, n, 1.31, 0);
        add_scaling(a, "tau_c_dyn~Nc_eff", model, "affine", x, y, w, n, 1.31, 0);
        n = 0;
        for (size_t i = 0; i < a->np; i++)
            if (!strcmp(a->p[i].model, model) && isfinite(a->p[i].f.intercept)) {
                x[n] = a->p[i].Nc;
                y[n++] = a->p[i].f.intercept;
            }
        add_scaling(a, "tau_c_stat~Nc", model, "proportional", x, y, NULL, n, 0.07, 0);
        add_scaling(a, "tau_c_stat~Nc", model, "affine", x, y, NULL, n, 0.07, 0);
        n = 0;
        /* the same rule for the mu(I) lines of the C_eff bins: only those with errors, weighted */
        for (size_t i = 0; i < a->ncb; i++)
            if (!strcmp(a->cb[i].model, model) && has_errors(&a->cb[i].f, a->cb[i].f.se_intercept) &&
                isfinite(a->cb[i].c_mean)) {
                x[n] = a->cb[i].c_mean;
                w[n] = 1.0 / (a->cb[i].f.se_intercept * a->cb[i].f.se_intercept);
                y[n++] = a->cb[i].f.intercept;
            }
        add_scaling(a, "mu0~C_eff", model, "affine", x, y, w, n, 1.31, 0.44);
        free(w);
        free(x);
        free(y);
    }
}

static void compute_onset_and_search(struct analysis *a)
{
    size_t n;
    struct job **v = material_jobs(&a->in, "incline", by_model_theta, &n);
    for (size_t s = 0; s < n;) {
        size_t e = s;
        while (e < n && !strcmp(v[e]->model, v[s]->model) && v[e]->theta == v[s]->theta)
            e++;
        if (!isfinite(v[s]->theta)) {
            s = e;
            continue;
        }
        struct onset *on = PUSH(a->on, a->non);
        on->model = v[s]->model;
        on->theta = v[s]->theta;
        on->max_no = on->min_plug = on->onset = NAN;
        for (size_t k = s; k < e; k++) {
            struct job *j = v[k];
            if (!flag_is(j->steady, 1) || flag_is(j->arrested, 1) || !isfinite(j->nc_eff)) continue;
            int plug = isfinite(j->has_plug) ? flag_is(j->has_plug, 1) && j->h_c > 0 : j->h_c > 0;
            on->n_jobs++;
            if (plug) {
                on->n_plug++;
                if (!(j->nc_eff >= on->min_plug)) on->min_plug = j->nc_eff;
            } else if (!(j->nc_eff <= on->max_no)) {
                on->max_no = j->nc_eff;
            }
        }
        if (on->n_plug == 0)
            on->status = "no_plug_jobs";
        else if (on->n_plug == on->n_jobs)
            on->status = "no_plugless_jobs";
        else {
            on->overlap = on->max_no >= on->min_plug;
            on->onset = 0.5 * (on->max_no + on->min_plug);
            on->status = on->overlap ? "overlap" : "ok";
        }
        /* exponent search over the plug-flow jobs of this (model, theta) */
        struct search *se = PUSH(a->se, a->nse);
        se->model = on->model;
        se->theta = on->theta;
        size_t m = 0, cap = e - s;
        double *Nc = xcalloc(cap, sizeof(double)), *kn = xcalloc(cap, sizeof(double));
        double *Q = xcalloc(cap, sizeof(double)), *vs = xcalloc(cap, sizeof(double));
        double *hc = xcalloc(cap, sizeof(double));
        for (size_t k = s; k < e; k++) {
            if (!v[k]->plug_flow) continue;
            Nc[m] = v[k]->Nc;
            kn[m] = v[k]->kn;
            Q[m] = v[k]->Q;
            vs[m] = v[k]->v_s;
            hc[m++] = v[k]->h_c;
        }
        const struct fit_grid *g = &a->o->grid;
        fit_collapse(Nc, kn, Q, vs, hc, m, g, a->o->lr_crit, &se->c);
        int hertz = !strcmp(se->model, "hertz_dmt");
        fit_collapse_at(Nc, kn, Q, vs, hc, m, hertz ? 1.0 / 3.0 : 0.5, hertz ? 0.75 : 0.25, &se->c,
                        &se->paper);
        se->grid = xasprintf("%g:%g:%d %g:%g:%d", g->a_min, g->a_max, g->na, g->b_min, g->b_max, g->nb);
        free(Nc);
        free(kn);
        free(Q);
        free(vs);
        free(hc);
        s = e;
    }
    free(v);
}

/* C = N_c/(sigma_zz d^2) at node i of a pile profile (d = 1); NaN unless sigma_zz > 0 and N_c is known */
static double pile_c(const struct job *j, size_t i)
{
    double szz = j->prof.q[Q_SZZ][i];
    return szz > 0 && isfinite(j->Nc) ? j->Nc / szz : NAN;
}

/* the sample selection of one job's profile (docs/analysis.md): the rheology samples of an incline job, or
 * the compaction samples of a pile job. Both take one node every sample_dz between base_top and z_surface
 * and drop the first and last samples (edge_points, pile_edge_points); then an incline job keeps the
 * samples of a steady flowing run with I >= i_min, a pile job those of a settled pile. */
static void select_samples(const struct aggregate_opts *o, struct job *j)
{
    const int pile = is_scene(j, "pile");
    struct profile *p = &j->prof;
    size_t nz = p->nz;
    p->keep = xcalloc(nz ? nz : 1, 1);
    p->used = xcalloc(nz ? nz : 1, 1);
    p->reason = xcalloc(nz ? nz : 1, sizeof *p->reason);
    double *phi = p->q[Q_PHI], zb = j->base_top, zs = j->z_surface, lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < nz; i++) {
        p->keep[i] = isfinite(p->z[i]) && isfinite(phi[i]) && phi[i] >= 0.01; /* granular nodes */
        if (isfinite(p->z[i]) && isfinite(phi[i]) && phi[i] >= 0.05) {
            lo = fmin(lo, p->z[i]);
            hi = fmax(hi, p->z[i]);
        }
    }
    if (!isfinite(zb)) zb = lo; /* fallbacks when the summary has no base_top / z_surface */
    if (!isfinite(zs)) zs = hi;
    const char *job_reason = pile                      ? (!flag_is(j->settled, 1) ? "job_not_settled" : NULL)
                             : !flag_is(j->steady, 1)  ? "job_not_steady"
                             : flag_is(j->arrested, 1) ? "job_arrested"
                                                       : NULL;
    size_t *cand = xcalloc(nz ? nz : 1, sizeof *cand), nc = 0;
    for (size_t i = 0; i < nz; i++) {
        if (!p->keep[i]) continue;
        if (p->z[i] < zb)
            p->reason[i] = "below_base";
        else if (p->z[i] > zs)
            p->reason[i] = "above_surface";
        else
            cand[nc++] = i; /* z increases with i (the profile grid) */
    }
    /* samples: the node nearest to zb + (k - 1/2) dz, k = 1, 2, ... (within dz/2), or every node */
    unsigned char *is_sample = xcalloc(nz ? nz : 1, 1);
    size_t *smp = xcalloc(nc ? nc : 1, sizeof *smp), ns = 0;
    if (o->sample_dz > 0) {
        size_t c = 0;
        for (int k = 1; nc && zb + (k - 0.5) * o->sample_dz <= zs; k++) {
            double zk = zb + (k - 0.5) * o->sample_dz;
            while (c + 1 < nc && fabs(p->z[cand[c + 1]] - zk) <= fabs(p->z[cand[c]] - zk))
                c++;
            size_t i = cand[c];
            if (fabs(p->z[i] - zk) <= 0.5 * o->sample_dz && !is_sample[i]) {
                is_sample[i] = 1;
                smp[ns++] = i;
            }
        }
    } else {
        for (size_t c = 0; c < nc; c++) {
            is_sample[cand[c]] = 1;
            smp[ns++] = cand[c];
        }
    }
    for (size_t c = 0; c < nc; c++)
        if (!is_sample[cand[c]]) p->reason[cand[c]] = "between_samples";
    int ne = pile ? o->pile_edge_points : o->edge_points;
    size_t edge = ne > 0 ? (size_t)ne : 0;
    for (size_t k = 0; k < ns; k++) {
        size_t i = smp[k];
        int bad = 0;
        if (pile)
            bad = !isfinite(phi[i]) || !isfinite(p->q[Q_CEFF][i]) || !isfinite(pile_c(j, i));
        else
            for (int q = 0; q < NQ; q++)
                if (q != Q_GD && q != Q_VX && !isfinite(p->q[q][i])) bad = 1;
        if (job_reason)
            p->reason[i] = job_reason;
        else if (k < edge || k + edge >= ns)
            p->reason[i] = "edge";
        else if (bad)
            p->reason[i] = "undefined";
        else if (!pile && p->q[Q_I][i] < o->i_min)
            p->reason[i] = "I_below_min";
        else {
            p->used[i] = 1;
            j->rheo_samples++;
        }
    }
    for (size_t c = 0; c < nc && job_reason; c++)
        if (!p->used[cand[c]]) p->reason[cand[c]] = job_reason;
    free(cand);
    free(smp);
    free(is_sample);
}

static int by_bin_key(const void *pa, const void *pb)
{
    const struct rbin *a = pa, *b = pb;
    if (a->b.ix != b->b.ix) return a->b.ix < b->b.ix ? -1 : 1;
    return a->b.iy < b->b.iy ? -1 : a->b.iy > b->b.iy;
}

/* The quasi-static line mu = mu0 + k I of one C_eff bin (its nb I bins, consecutive in bins) over the I bins
 * with mean I <= i_qs_max, weighted by their counts, into c (model left to the caller). */
static void cbin_fit(const struct fit_bin *bins, size_t nb, double i_qs_max, struct cbin *c)
{
    c->ix = bins[0].ix;
    double sc = 0, nc_ = 0, sp = 0, np_ = 0;
    double *x = xcalloc(nb, sizeof *x), *y = xcalloc(nb, sizeof *y), *w = xcalloc(nb, sizeof *w);
    for (size_t q = 0; q < nb; q++) {
        c->n += bins[q].n;
        sc += bins[q].v[1].mean * (double)bins[q].v[1].n;
        nc_ += (double)bins[q].v[1].n;
        sp += bins[q].v[3].mean * (double)bins[q].v[3].n;
        np_ += (double)bins[q].v[3].n;
        double im = fit_stats_mean(&bins[q].v[0]);
        int in = im <= i_qs_max && isfinite(fit_stats_mean(&bins[q].v[2]));
        x[q] = in ? im : NAN;
        y[q] = in ? fit_stats_mean(&bins[q].v[2]) : NAN;
        w[q] = (double)bins[q].v[2].n;
        c->n_fit += in;
    }
    c->c_mean = nc_ > 0 ? sc / nc_ : NAN;
    c->phi_mean = np_ > 0 ? sp / np_ : NAN;
    fit_line(x, y, w, nb, &c->f);
    free(x);
    free(y);
    free(w);
}

/* The upper ends of the quasi-static I range tried (rheology_qs_sensitivity), the default 0.1 among them */
static const double i_qs_maxes[] = {0.1, 0.15, 0.2, 0.3};

/* mu0 against C_eff with the quasi-static lines fitted up to i_qs_max: the rule of compute_scaling's
 * mu0~C_eff (the C_eff bins whose line has errors, weighted by 1/se(mu0)^2, affine), over the model's bins */
static void qs_sensitivity(struct analysis *a, const char *model, const struct fit_bin *bins, size_t nb,
                           double i_qs_max)
{
    struct qsrow *r = PUSH(a->qs, a->nqs);
    r->model = model;
    r->i_qs_max = i_qs_max;
    r->c_min = r->c_max = NAN;
    double *x = xcalloc(nb + 1, sizeof *x), *y = xcalloc(nb + 1, sizeof *y), *w = xcalloc(nb + 1, sizeof *w);
    size_t n = 0;
    for (size_t b = 0; b < nb;) {
        size_t e = b;
        while (e < nb && bins[e].ix == bins[b].ix)
            e++;
        struct cbin c = {0};
        cbin_fit(bins + b, e - b, i_qs_max, &c);
        if (has_errors(&c.f, c.f.se_intercept) && isfinite(c.c_mean)) {
            x[n] = c.c_mean;
            w[n] = 1.0 / (c.f.se_intercept * c.f.se_intercept);
            y[n++] = c.f.intercept;
            r->c_min = fmin(isnan(r->c_min) ? INFINITY : r->c_min, c.c_mean);
            r->c_max = fmax(isnan(r->c_max) ? -INFINITY : r->c_max, c.c_mean);
        }
        b = e;
    }
    r->n_cbins = n;
    fit_line(x, y, w, n, &r->f);
    free(x);
    free(y);
    free(w);
}

/* The bands of I of rheology_trends (ACCEPTANCE E8 asks for mu rising with C_eff at small I and the mu(I)
 * curves merging at high I, and for phi falling with C_eff): [0, w), [w, 2w), [2w, 3w) and from 3w on,
 * w = trend_width */
#define TREND_BANDS 4
/* the residual degrees of freedom a band's slopes need (below: not_enough_data, no mark in paper_comparison):
 * from 5 on, the marks' 2 se is at least Student's one-sided 95 % quantile (t_0.95(5) = 2.015) */
#define TREND_MIN_DOF 5

static int by_ibin(const void *pa, const void *pb)
{
    const struct fit_bin *a = *(const struct fit_bin *const *)pa, *b = *(const struct fit_bin *const *)pb;
    if (a->iy != b->iy) return a->iy < b->iy ? -1 : 1;
    return a->ix < b->ix ? -1 : a->ix > b->ix;
}

/* The slopes of mu and phi against C_eff over the 2D bins whose mean I lies in [i_lo, i_hi), with an
 * intercept of their own for every I bin (a within-I-bin regression, so that I's own effect on mu and phi
 * cannot enter a slope in C_eff through the correlation of I and C_eff across a band): with bin means C, y
 * and counts n, and Cbar_i, ybar_i the n-weighted means of I bin i,
 *   slope = sum n (C - Cbar_i)(y - ybar_i) / Sxx,  Sxx = sum n (C - Cbar_i)^2,
 *   se^2 = [sum n r^2 / (m - g - 1)] / Sxx,  r = y - ybar_i - slope (C - Cbar_i),
 * m the bins of the g I bins that hold two C_eff bins or more (the others carry no slope); at least
 * TREND_MIN_DOF residual degrees of freedom, else not_enough_data. The depth samples of one job are
 * correlated, so se is a lower bound of the error. */
static void compute_trend(struct analysis *a, const char *model, const struct fit_bin *bins, size_t nb,
                          double i_lo, double i_hi)
{
    struct trend *t = PUSH(a->tr, a->ntr);
    t->model = model;
    t->i_lo = i_lo;
    t->i_hi = i_hi;
    t->c_min = t->c_max = NAN;
    for (int k = 0; k < 2; k++)
        t->slope[k] = t->se[k] = NAN;
    const struct fit_bin **in = xcalloc(nb + 1, sizeof *in);
    size_t m = 0;
    for (size_t q = 0; q < nb; q++) {
        double im = fit_stats_mean(&bins[q].v[0]);
        if (im >= i_lo && im < i_hi && isfinite(fit_stats_mean(&bins[q].v[1])) &&
            isfinite(fit_stats_mean(&bins[q].v[2])) && isfinite(fit_stats_mean(&bins[q].v[3])))
            in[m++] = &bins[q];
    }
    qsort(in, m, sizeof *in, by_ibin);
    /* each used bin's weight and its deviations from the weighted means of its I bin */
    double *w = xcalloc(m + 1, sizeof *w), *dc = xcalloc(m + 1, sizeof *dc), *dy = xcalloc(2 * m + 2, sizeof *dy);
    size_t used = 0;
    for (size_t b = 0; b < m;) {
        size_t e = b;
        while (e < m && in[e]->iy == in[b]->iy)
            e++;
        if (e - b >= 2) { /* one C_eff bin alone carries no slope */
            double W = 0, cb = 0, yb[2] = {0, 0};
            for (size_t q = b; q < e; q++) {
                W += (double)in[q]->n;
                cb += (double)in[q]->n * fit_stats_mean(&in[q]->v[1]);
                for (int k = 0; k < 2; k++)
                    yb[k] += (double)in[q]->n * fit_stats_mean(&in[q]->v[2 + k]);
            }
            for (size_t q = b; q < e; q++, used++) {
                double c = fit_stats_mean(&in[q]->v[1]);
                w[used] = (double)in[q]->n;
                dc[used] = c - cb / W;
                for (int k = 0; k < 2; k++)
                    dy[2 * used + k] = fit_stats_mean(&in[q]->v[2 + k]) - yb[k] / W;
                t->n_samples += in[q]->n;
                t->c_min = isnan(t->c_min) ? c : fmin(t->c_min, c);
                t->c_max = isnan(t->c_max) ? c : fmax(t->c_max, c);
            }
            t->n_ibins++;
        }
        b = e;
    }
    t->n_bins = used;
    double sxx = 0;
    for (size_t u = 0; u < used; u++)
        sxx += w[u] * dc[u] * dc[u];
    if (used < t->n_ibins + 1 + TREND_MIN_DOF) {
        t->status = FIT_TOO_FEW;
    } else if (!(sxx > 0)) {
        t->status = FIT_DEGENERATE;
    } else {
        for (int k = 0; k < 2; k++) {
            double sxy = 0, rss = 0;
            for (size_t u = 0; u < used; u++)
                sxy += w[u] * dc[u] * dy[2 * u + k];
            t->slope[k] = sxy / sxx;
            for (size_t u = 0; u < used; u++) {
                double r = dy[2 * u + k] - t->slope[k] * dc[u];
                rss += w[u] * r * r;
            }
            t->se[k] = sqrt(rss / (double)(used - t->n_ibins - 1) / sxx);
        }
        t->status = FIT_OK;
    }
    free(w);
    free(dc);
    free(dy);
    free(in);
}

static void compute_rheology(struct analysis *a)
{
    const struct aggregate_opts *o = a->o;
    for (size_t i = 0; i < a->in.nj; i++)
        if (a->in.j[i].have_prof) select_samples(o, &a->in.j[i]); /* incline and pile jobs */
    for (size_t k = 0; k < a->nmodels; k++) {
        const char *model = a->models[k];
        size_t n = 0, cap = 0;
        double *I = NULL, *C = NULL, *mu = NULL, *phi = NULL;
        long *job = NULL;
        for (size_t i = 0; i < a->in.nj; i++) {
            struct job *j = &a->in.j[i];
            if (!j->have_prof || !is_scene(j, "incline") || !j->model || strcmp(j->model, model)) continue;
            for (size_t z = 0; z < j->prof.nz; z++) {
                if (!j->prof.used[z]) continue;
                if (n == cap) {
                    cap = cap ? 2 * cap : 256;
                    I = xreallocarray(I, cap, sizeof *I);
                    C = xreallocarray(C, cap, sizeof *C);
                    mu = xreallocarray(mu, cap, sizeof *mu);
                    phi = xreallocarray(phi, cap, sizeof *phi);
                    job = xreallocarray(job, cap, sizeof *job);
                }
                I[n] = j->prof.q[Q_I][z];
                C[n] = j->prof.q[Q_CEFF][z];
                mu[n] = j->prof.q[Q_MU][z];
                phi[n] = j->prof.q[Q_PHI][z];
                job[n++] = (long)i;
            }
        }
        struct fit_bin *bins = NULL;
        size_t nb = 0;
        const double *vals[4] = {I, C, mu, phi};
        if (n) fit_bin2d(C, I, n, o->c_width, o->i_width, vals, 4, &bins, &nb);
        size_t first = a->nrb;
        for (size_t b = 0; b < nb; b++) {
            struct rbin *r = PUSH(a->rb, a->nrb);
            r->model = model;
            r->b = bins[b];
            r->last_job = -1;
        }
        /* distinct jobs per bin: samples come grouped by job */
        for (size_t i = 0; i < n; i++) {
            struct rbin key = {0};
            key.b.ix = (long)floor(C[i] / o->c_width);
            key.b.iy = (long)floor(I[i] / o->i_width);
            struct rbin *r = bsearch(&key, a->rb + first, nb, sizeof *r, by_bin_key);
            if (r && r->last_job != job[i]) {
                r->n_jobs++;
                r->last_job = job[i];
            }
        }
        /* per C_eff bin: the quasi-static mu0 */
        for (size_t b = 0; b < nb;) {
            size_t e = b;
            while (e < nb && bins[e].ix == bins[b].ix)
                e++;
            struct cbin *c = PUSH(a->cb, a->ncb);
            c->model = model;
            cbin_fit(bins + b, e - b, o->i_qs_max, c);
            b = e;
        }
        for (size_t q = 0; q < sizeof i_qs_maxes / sizeof *i_qs_maxes; q++)
            qs_sensitivity(a, model, bins, nb, i_qs_maxes[q]);
        for (int q = 0; q < TREND_BANDS; q++)
            compute_trend(a, model, bins, nb, q * o->trend_width,
                          q + 1 < TREND_BANDS ? (q + 1) * o->trend_width : INFINITY);
        free(bins);
        free(I);
        free(C);
        free(mu);
        free(phi);
        free(job);
    }
}

/* the compaction curves of the settled piles (paper Fig. 6, ACCEPTANCE E9): per model, phi against C_eff and
 * against C over the used pile samples, one curve per pile (fit_curves_collapse) */
static void compute_pile(struct analysis *a)
{
    const struct aggregate_opts *o = a->o;
    for (size_t k = 0; k < a->nmodels; k++) {
        const char *model = a->models[k];
        size_t n = 0, cap = 0, npiles = 0, nused = 0, nbad = 0, nnoprof = 0;
        double *ce = NULL, *c = NULL, *phi = NULL;
        long *g = NULL;
        for (size_t i = 0; i < a->in.nj; i++) {
            struct job *j = &a->in.j[i];
            if (!is_scene(j, "pile") || !j->model || strcmp(j->model, model)) continue;
            npiles++;
            if (!j->have_prof) {
                nnoprof++;
                continue;
            }
            if (!flag_is(j->settled, 1)) nbad++;
            if (j->rheo_samples) nused++;
            for (size_t z = 0; z < j->prof.nz; z++) {
                if (!j->prof.used[z]) continue;
                if (n == cap) {
                    cap = cap ? 2 * cap : 256;
                    ce = xreallocarray(ce, cap, sizeof *ce);
                    c = xreallocarray(c, cap, sizeof *c);
                    phi = xreallocarray(phi, cap, sizeof *phi);
                    g = xreallocarray(g, cap, sizeof *g);
                }
                ce[n] = j->prof.q[Q_CEFF][z];
                c[n] = pile_c(j, z);
                phi[n] = j->prof.q[Q_PHI][z];
                g[n++] = (long)i;
            }
        }
        for (int v = 0; npiles && v < 2; v++) {
            const double *x = v ? c : ce;
            struct pcollapse *pc = PUSH(a->pc, a->npc);
            pc->model = model;
            pc->variable = v ? "C" : "C_eff";
            pc->n_piles = npiles;
            pc->n_used_piles = nused;
            for (size_t i = 0; i < n; i++)
                pc->n_zero += x[i] == 0;
            fit_curves_collapse(x, phi, g, n, o->pile_log_width, &pc->c);
            if (pc->c.max_a >= 0) {
                pc->max_a = a->in.j[pc->c.max_a].id;
                pc->max_b = a->in.j[pc->c.max_b].id;
            }
            struct sbuf b = {0};
            sbuf_addf(&b, "%zu sample(s) of %zu pile(s)", n, nused);
            if (pc->n_zero)
                sbuf_addf(&b, ", %zu at %s = 0 (N_c = 0: off the log axis)", pc->n_zero, pc->variable);
            if (pc->c.status == FIT_OK)
                sbuf_addf(&b, "; %zu of %zu curve pairs overlap; largest offset: job %lld above job %lld",
                          pc->c.n_pairs, pc->c.n_curves * (pc->c.n_curves - 1) / 2, pc->max_a, pc->max_b);
            else
                sbuf_addf(&b, "; no two pile curves overlap in %s (%zu curve(s))", pc->variable,
                          pc->c.n_curves);
            if (nbad) sbuf_addf(&b, "; left out: %zu pile(s) not settled", nbad);
            if (nnoprof) sbuf_addf(&b, "; %zu pile(s) without a readable profile", nnoprof);
            pc->note = sbuf_take(&b);
        }
        free(ce);
        free(c);
        free(phi);
        free(g);
    }
}

static struct compare *add_cmp(struct analysis *a, const char *quantity, const char *model, double value,
                               double se, size_t n, double paper, double tol)
{
    struct compare *c = PUSH(a->cmp, a->ncmp);
    c->quantity = quantity;
    c->model = model;
    c->value = value;
    c->se = se;
    c->n = n;
    c->paper = paper;
    c->tol = tol;
    return c;
}

/* ACCEPTANCE E8's trends, from rheology_trends: mu rising and phi falling with C_eff in the lowest band of I
 * with a slope, and the mu(I) curves merging at high I (the slope of mu in C_eff falling from that band to
 * the highest band with a slope); marked by sign (within = 1 when the paper's sign holds by more than 2 se) */
static void compare_trends(struct analysis *a, const char *model)
{
    const struct trend *lo = NULL, *hi = NULL;
    for (size_t i = 0; i < a->ntr; i++)
        if (!strcmp(a->tr[i].model, model) && a->tr[i].status == FIT_OK) {
            if (!lo) lo = &a->tr[i];
            hi = &a->tr[i];
        }
    static const char *const name[2] = {"dmu/dC_eff(small I)", "dphi/dC_eff(small I)"};
    static const char *const what[2] = {"mu rises", "phi falls"};
    for (int k = 0; k < 2; k++) {
        struct compare *c = add_cmp(a, name[k], model, lo ? lo->slope[k] : NAN, lo ? lo->se[k] : NAN,
                                    lo ? lo->n_bins : 0, NAN, NAN);
        c->sign = k ? -1 : 1;
        c->note = lo ? xasprintf("%s with C_eff at small I: the slope at fixed I over mean I in [%g, %g) "
                                 "(ACCEPTANCE E8 trend; within: the sign by more than 2 se)",
                                 what[k], lo->i_lo, lo->i_hi)
                     : xstrdup("no band of I with a slope in C_eff (rheology_trends)");
    }
    const int two = lo && hi != lo;
    struct compare *c = add_cmp(a, "mu_curves_merge", model, two ? lo->slope[0] - hi->slope[0] : NAN,
                                two ? hypot(lo->se[0], hi->se[0]) : NAN, two ? lo->n_bins + hi->n_bins : 0,
                                NAN, NAN);
    c->sign = 1;
    c->note = two ? xasprintf("d mu/d C_eff at mean I in [%g, %g) minus at I >= %g: the mu(I) curves of the "
                              "C_eff bins merge at high I when positive (ACCEPTANCE E8 trend; within: by more "
                              "than 2 se)",
                              lo->i_lo, lo->i_hi, hi->i_lo)
                  : xstrdup("fewer than two bands of I with a slope in C_eff (rheology_trends)");
}

static const struct scaling *find_scaling(const struct analysis *a, const char *rel, const char *model,
                                          const char *form)
{
    for (size_t i = 0; i < a->ns; i++)
        if (!strcmp(a->s[i].relation, rel) && !strcmp(a->s[i].model, model) && !strcmp(a->s[i].form, form))
            return &a->s[i];
    return NULL;
}

/* mean of the values v (and its standard error: sd/sqrt(n), or the single value's own se) */
static void mean_of(const double *v, const double *se, size_t n, double *mean, double *err, double *lo,
                    double *hi)
{
    struct fit_stats s = {0};
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        fit_stats_add(&s, v[i]);
        *lo = fmin(*lo, v[i]);
        *hi = fmax(*hi, v[i]);
    }
    *mean = fit_stats_mean(&s);
    *err = n == 1 ? se[0] : fit_stats_se(&s);
}

/* inverse-variance weighted mean of v (weights 1/se^2, every se > 0) with the error
 * max(1/sqrt(sum w), sqrt(chi2/(n - 1) / sum w)): the larger of the propagated error and the one implied by
 * the scatter, as the Particle Data Group scales an average whose inputs disagree (PDG, "Introduction":
 * unconstrained averaging, the scale factor S). One value: its own se. */
static void weighted_mean(const double *v, const double *se, size_t n, double *mean, double *err, double *lo,
                          double *hi)
{
    double W = 0, Wv = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double w = 1.0 / (se[i] * se[i]);
        W += w;
        Wv += w * v[i];
        *lo = fmin(*lo, v[i]);
        *hi = fmax(*hi, v[i]);
    }
    *mean = n ? Wv / W : NAN;
    *err = NAN;
    if (n == 0) return;
    double chi2 = 0;
    for (size_t i = 0; i < n; i++)
        chi2 += (v[i] - *mean) * (v[i] - *mean) / (se[i] * se[i]);
    double scale = n > 1 ? fmax(1.0, chi2 / (double)(n - 1)) : 1.0;
    *err = sqrt(scale / W);
}

/* The paper_comparison note of exponent `which` ('a' or 'b') from the search bs (NULL or not FIT_OK: none):
 * its 95 % region, or why there is none, and whether the jobs can move that exponent at all. */
static char *exponent_note(const struct search *bs, char which)
{
    if (!bs || bs->c.status != FIT_OK) return xstrdup("no exponent search (fewer than 3 plug-flow jobs)");
    const int is_a = which == 'a', identified = is_a ? bs->c.a_identified : bs->c.b_identified;
    const char *unid = identified ? "" : is_a ? "; a not identified by these jobs"
                                              : "; b not identified by these jobs";
    if (bs->c.n_region == 0)
        return xasprintf("theta %g, no 95%% region from %zu plug-flow jobs (it needs %d)%s", bs->theta,
                         bs->c.n, FIT_REGION_MIN_N, unid);
    if (is_a)
        return xasprintf("theta %g, 95%% region a in [%.4g, %.4g]%s", bs->theta, bs->c.a_lo, bs->c.a_hi,
                         unid);
    return xasprintf("theta %g, 95%% region b in [%.4g, %.4g]%s; paper (a, b) %s the region", bs->theta,
                     bs->c.b_lo, bs->c.b_hi, unid, bs->paper.in_region ? "inside" : "outside");
}

/* The slopes (mu_s^dyn) and their errors of model's dynamic loci that have errors (has_errors) into v, e
 * (room for a->nm); returns their count; *n_exact (may be NULL) gets the two-point loci left out. */
static size_t locus_slopes(const struct analysis *a, const char *model, double *v, double *e, size_t *n_exact)
{
    size_t n = 0;
    for (size_t i = 0; i < a->nm; i++) {
        if (strcmp(a->m[i].model, model)) continue;
        if (n_exact && a->m[i].dyn.status == FIT_EXACT) ++*n_exact;
        if (has_errors(&a->m[i].dyn, a->m[i].dyn.se_slope)) {
            v[n] = a->m[i].dyn.slope;
            e[n++] = a->m[i].dyn.se_slope;
        }
    }
    return n;
}

static void compute_comparison(struct analysis *a)
{
    for (size_t k = 0; k < a->nmodels; k++) {
        const char *model = a->models[k];
        size_t cap = a->nm + a->np + 1, n_exact = 0;
        double *v = xcalloc(cap, sizeof *v), *e = xcalloc(cap, sizeof *e), mean, err, lo, hi;
        size_t n = locus_slopes(a, model, v, e, &n_exact);
        weighted_mean(v, e, n, &mean, &err, &lo, &hi);
        struct compare *c = add_cmp(a, "mu_s_dyn", model, mean, err, n, 0.44, 0.03);
        c->note = n ? xasprintf("1/se^2-weighted mean over %zu locus(es) of 3 points or more, range "
                                "%.4g..%.4g; %zu two-point locus(es) left out (ACCEPTANCE E6)",
                                n, lo, hi, n_exact)
                    : xasprintf("no dynamic locus of 3 points or more (%zu two-point)", n_exact);
        const struct scaling *s = find_scaling(a, "tau_c_dyn~Nc_eff", model, "proportional");
        c = add_cmp(a, "tau_c_dyn/Nc_eff", model, s->f.slope, s->f.se_slope, s->f.n, 1.31, 0.2);
        c->note = xstrdup("slope of tau_c_dyn = k Nc_eff over the materials (paper Eq. 3, ACCEPTANCE E6)");
        s = find_scaling(a, "tau_c_stat~Nc", model, "proportional");
        c = add_cmp(a, "tau_c_stat/Nc", model, s->f.slope, s->f.se_slope, s->f.n, 0.07, 0.015);
        c->note = xstrdup(
            "slope of tau_c_stat = k Nc over the pooled (model, Nc) fits (paper Eq. 4, ACCEPTANCE E7)");
        n = 0;
        double v0 = NAN, e0 = NAN;
        size_t pts0 = 0; /* the points of the N_c = 0 fit */
        for (size_t i = 0; i < a->np; i++) {
            if (strcmp(a->p[i].model, model) || !isfinite(a->p[i].f.slope)) continue;
            if (a->p[i].Nc == 0) {
                v0 = a->p[i].f.slope;
                e0 = a->p[i].f.se_slope;
                pts0 = a->p[i].n_points;
            } else {
                v[n] = a->p[i].f.slope;
                e[n++] = a->p[i].f.se_slope;
            }
        }
        c = add_cmp(a, "mu_s_stat(Nc=0)", model, v0, e0, isfinite(v0), 0.38, 0.04);
        c->note = !isfinite(v0) ? xstrdup("pooled static fit at Nc = 0 (ACCEPTANCE E7)")
                  : isfinite(e0) ? xasprintf("pooled static fit at Nc = 0 over %zu points (ACCEPTANCE E7)", pts0)
                                 : xasprintf("pooled static fit at Nc = 0 over %zu points: a line through two has no "
                                             "error estimate (ACCEPTANCE E7)", pts0);
        mean_of(v, e, n, &mean, &err, &lo, &hi);
        c = add_cmp(a, "mu_s_stat(Nc>0)", model, mean, err, n, 0.48, 0.04);
        c->note = n ? xasprintf("mean over %zu Nc > 0, range %.4g..%.4g (ACCEPTANCE E7)", n, lo, hi)
                    : xstrdup("no static fit at Nc > 0");
        /* plug onset and exponents at theta = 29 deg, else at the angle with the most jobs */
        const struct onset *best_on = NULL;
        for (size_t i = 0; i < a->non; i++) {
            const struct onset *o = &a->on[i];
            if (strcmp(o->model, model)) continue;
            int is29 = fabs(o->theta - 29.0) < 1e-6, best29 = best_on && fabs(best_on->theta - 29.0) < 1e-6;
            if (!best_on || (is29 && !best29) || (is29 == best29 && o->n_jobs > best_on->n_jobs)) best_on = o;
        }
        c = add_cmp(a, "plug_onset_Nc_eff", model, best_on ? best_on->onset : NAN, NAN,
                    best_on ? best_on->n_jobs : 0, 0.6, 0.15);
        if (!best_on)
            c->note = xstrdup("no incline job");
        else if (best_on->n_jobs == 0)
            c->note = xasprintf("theta %g: no steady, flowing job with a known Nc_eff", best_on->theta);
        else if (best_on->n_plug == 0)
            c->note = xasprintf("theta %g: none of %zu jobs has a plug (largest Nc_eff %.4g)", best_on->theta,
                                best_on->n_jobs, best_on->max_no);
        else if (best_on->n_plug == best_on->n_jobs)
            c->note = xasprintf("theta %g: all %zu jobs have a plug (smallest Nc_eff %.4g)", best_on->theta,
                                best_on->n_jobs, best_on->min_plug);
        else
            c->note = xasprintf("theta %g: no plug up to %.4g, plug from %.4g (%s; ACCEPTANCE E5)",
                                best_on->theta, best_on->max_no, best_on->min_plug, best_on->status);
        const struct search *bs = NULL;
        for (size_t i = 0; i < a->nse; i++)
            if (best_on && !strcmp(a->se[i].model, model) && a->se[i].theta == best_on->theta) bs = &a->se[i];
        int hertz = !strcmp(model, "hertz_dmt");
        int ok = bs && bs->c.status == FIT_OK;
        c = add_cmp(a, "exponent_a", model, ok ? bs->c.a : NAN, NAN, bs ? bs->c.n : 0,
                    hertz ? 1.0 / 3.0 : 0.5, NAN);
        c->note = exponent_note(bs, 'a');
        c = add_cmp(a, "exponent_b", model, ok ? bs->c.b : NAN, NAN, bs ? bs->c.n : 0, hertz ? 0.75 : 0.25,
                    NAN);
        c->note = exponent_note(bs, 'b');
        s = find_scaling(a, "mu0~C_eff", model, "affine");
        c = add_cmp(a, "mu0(C_eff=0)", model, s->f.intercept, s->f.se_intercept, s->f.n, 0.44, 0.03);
        c->note = xstrdup("intercept of mu(I->0) against C_eff over the C_eff bins (ACCEPTANCE E8)");
        c = add_cmp(a, "dmu0/dC_eff", model, s->f.slope, s->f.se_slope, s->f.n, 1.31, NAN);
        c->note = xstrdup("slope of mu(I->0) against C_eff (paper: 1.31, from Eq. 3)");
        compare_trends(a, model);
        /* compaction of the piles (ACCEPTANCE E9): phi(C_eff) collapses within 0.01, phi(C) differs by
         * more than 0.02; measured as the largest mean offset between two overlapping pile curves */
        for (int var = 0; var < 2; var++) {
            const struct pcollapse *pc = NULL;
            for (size_t i = 0; i < a->npc; i++)
                if (!strcmp(a->pc[i].model, model) && !strcmp(a->pc[i].variable, var ? "C" : "C_eff"))
                    pc = &a->pc[i];
            int pok = pc && pc->c.status == FIT_OK;
            c = add_cmp(a, var ? "phi_offset_max(C)" : "phi_offset_max(C_eff)", model,
                        pok ? pc->c.offset_max : NAN, NAN, pok ? pc->c.n_pairs : 0, var ? 0.02 : 0.0,
                        var ? NAN : 0.01);
            c->above = var;
            if (!pc)
                c->note = xstrdup("no pile job");
            else if (!pok)
                c->note = xasprintf("no two settled pile curves overlap in %s (%zu curve(s))",
                                    var ? "C" : "C_eff", pc->c.n_curves);
            else
                c->note = xasprintf(
                    "largest mean phi offset between two pile curves over %zu overlapping pairs (rms %.3g): "
                    "%s (ACCEPTANCE E9)",
                    pc->c.n_pairs, pc->c.offset_rms,
                    var ? "phi(C) must not collapse: within = 1 when the offset exceeds 0.02"
                        : "phi(C_eff) collapses when within 0.01");
        }
        free(v);
        free(e);
    }
}

/* ---- the yield criterion ---- */

/* The thresholds of the yield point measured (yield_criterion_*): dem's 0.05 among them, and the angle of
 * the plug onset reported with each (the paper's Fig. 3). */
static const double plug_fracs[] = {0.02, 0.05, 0.10, 0.20};
#define ONSET_THETA 29.0

/* j's yield point with threshold plug_frac, as dem measures it at the end of an incline run (the same
 * options, measure_opts_flow) */
static struct ycjob yield_again(const struct job *j, double plug_frac)
{
    struct ycjob y = {.job_id = j->id, .plug_frac = plug_frac};
    y.h_c = y.z_y = y.sigma = y.tau = NAN;
    struct measure_opts o;
    measure_opts_flow(&o, j->base_top, j->H);
    o.plug_frac = plug_frac;
    const struct profile *p = &j->prof;
    struct measure_surface sf;
    struct measure_plug pl;
    int rc = measure_surface(p->nz, p->z, p->q[Q_PHI], p->q[Q_VX], &o, &sf, NULL);
    if (rc == MEASURE_OK)
        rc = measure_plug(p->nz, p->z, p->q[Q_GD], p->q[Q_TXZ], p->q[Q_SZZ], sf.z_s, &o, &pl, NULL);
    y.status = measure_strerror(rc);
    if (rc != MEASURE_OK) return y;
    y.has_plug = pl.has_plug;
    y.h_c = pl.h_c;
    y.z_y = pl.has_plug ? pl.z_y : NAN; /* as dem's summary: the stresses of a yield point only in a plug */
    y.sigma = pl.has_plug ? pl.sigma_y : NAN;
    y.tau = pl.has_plug ? pl.tau_y : NAN;
    return y;
}

/* For each threshold: every steady, not arrested incline job with a profile gets its yield point measured
 * again, and the dynamic loci, their weighted mean slope (mu_s^dyn), the slope of tau_c^dyn against N_c^eff
 * and the plug onset are recomputed by the same functions as with dem's own values (compute_materials,
 * compute_onset_and_search, compute_scaling, the rule of compute_comparison), on a copy of the analysis
 * that shares the input. A job without a profile cannot be measured again and is left out (status "no
 * profile"), so with all profiles present the 0.05 rows equal paper_comparison's. The jobs are restored
 * afterwards: the other tables keep dem's yield points. */
static void compute_criteria(struct analysis *a)
{
    const size_t nj = a->in.nj;
    if (nj == 0) return; /* nothing to measure (and a->in.j may be NULL) */
    struct job *saved = xcalloc(nj, sizeof *saved);
    memcpy(saved, a->in.j, nj * sizeof *saved);
    for (size_t f = 0; f < sizeof plug_fracs / sizeof *plug_fracs; f++) {
        for (size_t i = 0; i < nj; i++) {
            struct job *j = &a->in.j[i];
            if (!is_scene(j, "incline") || !flag_is(j->steady, 1) || flag_is(j->arrested, 1)) continue;
            if (!j->have_prof) { /* cannot be measured again: left out of this criterion's loci and onset */
                *PUSH(a->yj, a->nyj) = (struct ycjob){.job_id = j->id, .plug_frac = plug_fracs[f],
                                                      .status = "no profile", .h_c = NAN, .z_y = NAN,
                                                      .sigma = NAN, .tau = NAN};
                j->steady = NAN;
                job_flags(j);
                continue;
            }
            const struct ycjob y = yield_again(j, plug_fracs[f]);
            *PUSH(a->yj, a->nyj) = y;
            j->has_plug = y.has_plug;
            j->h_c = y.h_c;
            j->yield_z = y.z_y, j->yield_sigma = y.sigma, j->yield_tau = y.tau;
            job_flags(j);
        }
        struct analysis b = {.o = a->o, .in = a->in, .models = a->models, .nmodels = a->nmodels};
        compute_materials(&b);
        compute_onset_and_search(&b);
        compute_scaling(&b);
        for (size_t k = 0; k < a->nmodels; k++) {
            struct ycfit *y = PUSH(a->yf, a->nyf);
            y->model = a->models[k];
            y->plug_frac = plug_fracs[f];
            double *v = xcalloc(b.nm + 1, sizeof *v), *e = xcalloc(b.nm + 1, sizeof *e), lo, hi;
            y->n_loci = locus_slopes(&b, y->model, v, e, NULL);
            weighted_mean(v, e, y->n_loci, &y->mu, &y->mu_se, &lo, &hi);
            free(v);
            free(e);
            const struct scaling *sc = find_scaling(&b, "tau_c_dyn~Nc_eff", y->model, "proportional");
            y->k = sc ? sc->f.slope : NAN;
            y->k_se = sc ? sc->f.se_slope : NAN;
            y->theta = ONSET_THETA;
            y->max_no = y->min_plug = y->onset = NAN;
            for (size_t i = 0; i < b.non; i++)
                if (!strcmp(b.on[i].model, y->model) && b.on[i].theta == ONSET_THETA) {
                    y->max_no = b.on[i].max_no;
                    y->min_plug = b.on[i].min_plug;
                    y->onset = b.on[i].onset;
                    y->onset_status = b.on[i].status;
                }
        }
        analysis_free_derived(&b);
        memcpy(a->in.j, saved, nj * sizeof *saved);
    }
    free(saved);
}

/* ---- write ---- */

struct writer {
    sqlite3 *h;
    char **cause;
    int failed;
};

static sqlite3_stmt *wprep(struct writer *w, const char *sql)
{
    sqlite3_stmt *st = NULL;
    if (w->failed) return NULL;
    if (sqlite3_prepare_v2(w->h, sql, -1, &st, NULL) != SQLITE_OK) {
        set_cause(w->cause, "cannot prepare %.50s...: %s", sql, sqlite3_errmsg(w->h));
        w->failed = 1;
        return NULL;
    }
    return st;
}

static void bd(sqlite3_stmt *st, int i, double v)
{
    if (isfinite(v))
        sqlite3_bind_double(st, i, v);
    else
        sqlite3_bind_null(st, i);
}

static void bi(sqlite3_stmt *st, int i, double v)
{
    if (isfinite(v))
        sqlite3_bind_int64(st, i, (sqlite3_int64)llround(v));
    else
        sqlite3_bind_null(st, i);
}

static void bt(sqlite3_stmt *st, int i, const char *s)
{
    if (s)
        sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(st, i);
}

static void wstep(struct writer *w, sqlite3_stmt *st)
{
    if (w->failed || !st) return;
    int rc = sqlite3_step(st);
    if (rc != SQLITE_DONE) {
        int code = sqlite3_errcode(w->h);
        if (code == SQLITE_BUSY || code == SQLITE_LOCKED)
            set_cause(w->cause, "the database is locked by another process (gave up after the busy timeout)");
        else
            set_cause(w->cause, "cannot write the analysis: %s", sqlite3_errmsg(w->h));
        w->failed = 1;
    }
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
}

static void write_jobs(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st =
        wprep(w, "INSERT INTO job_analysis VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,"
                 "?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->in.nj; i++) {
        const struct job *j = &a->in.j[i];
        int c = 1;
        sqlite3_bind_int64(st, c++, j->id);
        bt(st, c++, j->scene);
        bt(st, c++, j->model);
        const double d1[] = {j->Nc, j->kn, j->Q, j->theta, j->H};
        for (int k = 0; k < 5; k++)
            bd(st, c++, d1[k]);
        bi(st, c++, j->seed);
        bi(st, c++, j->replica);
        bd(st, c++, j->nc_eff);
        bt(st, c++, j->nc_eff_source);
        const double d2[] = {j->v_s, j->h_c, j->phi_bulk, j->yield_z, j->yield_tau, j->yield_sigma};
        for (int k = 0; k < 6; k++)
            bd(st, c++, d2[k]);
        bi(st, c++, j->has_plug);
        bi(st, c++, j->steady);
        bi(st, c++, j->arrested);
        sqlite3_bind_int(st, c++, j->plug_flow);
        bd(st, c++, j->theta_start);
        bd(st, c++, j->base_sigma);
        bd(st, c++, j->base_tau);
        bi(st, c++, j->flow_started);
        bi(st, c++, j->settled);
        bd(st, c++, j->z_surface);
        bd(st, c++, j->base_top);
        bd(st, c++, j->wall_s);
        bd(st, c++, j->wall_s_attempts);
        bd(st, c++, j->sim_time);
        bi(st, c++, j->steps);
        bd(st, c++, j->pss);
        bi(st, c++, j->n_grains);
        bt(st, c++, j->prof_source);
        bt(st, c++, j->prof_note);
        if (j->have_prof) sqlite3_bind_int64(st, c, (sqlite3_int64)j->prof.nz);
        c++;
        if (is_scene(j, "incline") || is_scene(j, "pile"))
            sqlite3_bind_int64(st, c, (sqlite3_int64)j->rheo_samples); /* pile: its used pile_samples */
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO locus_points VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->in.nj; i++) {
        const struct job *j = &a->in.j[i];
        int inc = is_scene(j, "incline"), ramp = is_scene(j, "ramp");
        if (!j->material || !(inc || ramp)) continue;
        bt(st, 1, inc ? "dyn" : "stat");
        sqlite3_bind_int64(st, 2, j->id);
        bt(st, 3, j->model);
        bd(st, 4, j->Nc);
        bd(st, 5, j->kn);
        bd(st, 6, j->Q);
        bd(st, 7, j->theta);
        bd(st, 8, j->H);
        bd(st, 9, inc ? j->yield_sigma : j->base_sigma);
        bd(st, 10, inc ? j->yield_tau : j->base_tau);
        sqlite3_bind_int(st, 11, inc ? j->dyn_used : j->stat_used);
        bt(st, 12, inc ? j->dyn_reason : j->stat_reason);
        if (ramp) {
            sqlite3_bind_int(st, 13, j->pool_used);
            bt(st, 14, j->pool_reason);
        }
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO profile_samples VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->in.nj; i++) {
        const struct job *j = &a->in.j[i];
        if (!j->have_prof || !is_scene(j, "incline")) continue;
        const struct profile *p = &j->prof;
        for (size_t z = 0; z < p->nz; z++) {
            if (!p->keep[z]) continue;
            sqlite3_bind_int64(st, 1, j->id);
            sqlite3_bind_int64(st, 2, (sqlite3_int64)z);
            bd(st, 3, p->z[z]);
            const int order[] = {Q_VX, Q_PHI, Q_GD, Q_I, Q_CEFF, Q_MU, Q_SZZ, Q_TXZ};
            for (int k = 0; k < NQ; k++)
                bd(st, 4 + k, p->q[order[k]][z]);
            sqlite3_bind_int(st, 12, p->used[z]);
            bt(st, 13, p->reason[z]);
            wstep(w, st);
        }
    }
    sqlite3_finalize(st);
}

/* the fit columns (tau_c, se, mu_s, se, cov, r2, rmse) from bind index c */
static int bind_fit(sqlite3_stmt *st, int c, const struct fit_line *f)
{
    const double v[] = {f->intercept, f->se_intercept, f->slope, f->se_slope, f->cov, f->r2, f->s};
    for (int k = 0; k < 7; k++)
        bd(st, c++, v[k]);
    return c;
}

static void write_fits(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st =
        wprep(w, "INSERT INTO material_fits VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,"
                 "?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->nm; i++) {
        const struct material *m = &a->m[i];
        int c = 1;
        bt(st, c++, m->model);
        bd(st, c++, m->Nc);
        bd(st, c++, m->kn);
        bd(st, c++, m->Q);
        bd(st, c++, m->nc_eff);
        sqlite3_bind_int64(st, c++, (sqlite3_int64)m->n_jobs);
        c = bind_fit(st, c, &m->dyn);
        sqlite3_bind_int64(st, c++, (sqlite3_int64)m->dyn.n);
        sqlite3_bind_int64(st, c++, (sqlite3_int64)m->n_dyn_excl);
        bd(st, c++, m->theta_min);
        bd(st, c++, m->theta_max);
        bt(st, c++, fit_status_name(m->dyn.status));
        bt(st, c++, m->note_dyn);
        c = bind_fit(st, c, &m->stat);
        sqlite3_bind_int64(st, c++, (sqlite3_int64)m->stat.n);
        sqlite3_bind_int64(st, c++, (sqlite3_int64)m->n_stat_points);
        bd(st, c++, m->sigma_min);
        bt(st, c++, fit_status_name(m->stat.status));
        bt(st, c++, m->note_stat);
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO static_fits VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->np; i++) {
        const struct pooled *p = &a->p[i];
        bt(st, 1, p->model);
        bd(st, 2, p->Nc);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)p->n_materials);
        sqlite3_bind_int64(st, 4, (sqlite3_int64)p->n_points);
        sqlite3_bind_int64(st, 5, (sqlite3_int64)p->f.n);
        int c = bind_fit(st, 6, &p->f);
        bd(st, c++, p->sigma_min);
        bt(st, c++, fit_status_name(p->f.status));
        bt(st, c++, p->note);
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO scaling_fits VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->ns; i++) {
        const struct scaling *s = &a->s[i];
        int prop = !strcmp(s->form, "proportional");
        bt(st, 1, s->relation);
        bt(st, 2, s->model);
        bt(st, 3, s->form);
        sqlite3_bind_int64(st, 4, (sqlite3_int64)s->f.n);
        bd(st, 5, s->f.slope);
        bd(st, 6, s->f.se_slope);
        bd(st, 7, prop ? NAN : s->f.intercept);
        bd(st, 8, prop ? NAN : s->f.se_intercept);
        bd(st, 9, s->f.r2);
        bd(st, 10, s->f.s);
        bt(st, 11, fit_status_name(s->f.status));
        bt(st, 12, s->note);
        bd(st, 13, s->paper_slope);
        bd(st, 14, prop ? NAN : s->paper_intercept);
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO plug_onset VALUES (?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->non; i++) {
        const struct onset *o = &a->on[i];
        bt(st, 1, o->model);
        bd(st, 2, o->theta);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)o->n_jobs);
        sqlite3_bind_int64(st, 4, (sqlite3_int64)o->n_plug);
        bd(st, 5, o->max_no);
        bd(st, 6, o->min_plug);
        bd(st, 7, o->onset);
        if (o->n_plug && o->n_plug < o->n_jobs) sqlite3_bind_int(st, 8, o->overlap);
        bt(st, 9, o->status);
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static void write_search(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st =
        wprep(w, "INSERT INTO exponent_search VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,"
                 "?,?,?)");
    sqlite3_stmt *sf = wprep(w, "INSERT INTO exponent_surface VALUES (?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && sf && i < a->nse; i++) {
        const struct search *s = &a->se[i];
        const struct fit_collapse *c = &s->c;
        int ok = c->status == FIT_OK, k = 1;
        bt(st, k++, s->model);
        bd(st, k++, s->theta);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n);
        bt(st, k++, fit_status_name(c->status));
        const struct fit_cell *best = ok ? &c->cells[c->best] : NULL;
        const double v[] = {c->a,
                            c->b,
                            ok ? best->r2_vs : NAN,
                            ok ? best->r2_hc : NAN,
                            ok ? best->r2_sum : NAN,
                            c->vs.prefactor,
                            c->vs.exponent,
                            c->vs.log.se_slope,
                            c->hc.prefactor,
                            c->hc.exponent,
                            c->hc.log.se_slope,
                            c->a_lo,
                            c->a_hi,
                            c->b_lo,
                            c->b_hi};
        for (int q = 0; q < 15; q++)
            bd(st, k++, ok ? v[q] : NAN);
        if (ok) {
            sqlite3_bind_int64(st, k, (sqlite3_int64)c->n_region);
            sqlite3_bind_int(st, k + 1, c->a_identified);
            sqlite3_bind_int(st, k + 2, c->b_identified);
        }
        k += 3;
        bd(st, k++, ok ? s->paper.r2_sum : NAN);
        if (ok && c->n_region > 0) sqlite3_bind_int(st, k, s->paper.in_region); /* NULL: no region */
        k++;
        bt(st, k++, s->grid);
        wstep(w, st);
        for (int ia = 0; ok && ia < c->na; ia++)
            for (int ib = 0; ib < c->nb; ib++) {
                const struct fit_cell *cell = &c->cells[(size_t)ia * (size_t)c->nb + (size_t)ib];
                bt(sf, 1, s->model);
                bd(sf, 2, s->theta);
                sqlite3_bind_int(sf, 3, ia);
                sqlite3_bind_int(sf, 4, ib);
                bd(sf, 5, cell->a);
                bd(sf, 6, cell->b);
                bd(sf, 7, cell->r2_vs);
                bd(sf, 8, cell->r2_hc);
                bd(sf, 9, cell->r2_sum);
                bd(sf, 10, cell->lr);
                sqlite3_bind_int(sf, 11, cell->in_region);
                wstep(w, sf);
            }
    }
    sqlite3_finalize(st);
    sqlite3_finalize(sf);
}

static void write_rheology(struct writer *w, const struct analysis *a)
{
    const struct aggregate_opts *o = a->o;
    sqlite3_stmt *st = wprep(w, "INSERT INTO rheology_bins VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->nrb; i++) {
        const struct rbin *r = &a->rb[i];
        const struct fit_bin *b = &r->b;
        bt(st, 1, r->model);
        sqlite3_bind_int64(st, 2, b->ix);
        sqlite3_bind_int64(st, 3, b->iy);
        bd(st, 4, (double)b->ix * o->c_width);
        bd(st, 5, (double)(b->ix + 1) * o->c_width);
        bd(st, 6, (double)b->iy * o->i_width);
        bd(st, 7, (double)(b->iy + 1) * o->i_width);
        sqlite3_bind_int64(st, 8, (sqlite3_int64)b->n);
        sqlite3_bind_int64(st, 9, (sqlite3_int64)r->n_jobs);
        bd(st, 10, fit_stats_mean(&b->v[0]));
        bd(st, 11, fit_stats_mean(&b->v[1]));
        bd(st, 12, fit_stats_mean(&b->v[2]));
        bd(st, 13, fit_stats_sd(&b->v[2]));
        bd(st, 14, fit_stats_se(&b->v[2]));
        bd(st, 15, fit_stats_mean(&b->v[3]));
        bd(st, 16, fit_stats_sd(&b->v[3]));
        bd(st, 17, fit_stats_se(&b->v[3]));
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO rheology_cbins VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->ncb; i++) {
        const struct cbin *c = &a->cb[i];
        bt(st, 1, c->model);
        sqlite3_bind_int64(st, 2, c->ix);
        bd(st, 3, (double)c->ix * o->c_width);
        bd(st, 4, (double)(c->ix + 1) * o->c_width);
        sqlite3_bind_int64(st, 5, (sqlite3_int64)c->n);
        bd(st, 6, c->c_mean);
        bd(st, 7, c->phi_mean);
        sqlite3_bind_int64(st, 8, (sqlite3_int64)c->f.n);
        bd(st, 9, c->f.intercept);
        bd(st, 10, c->f.se_intercept);
        bd(st, 11, c->f.slope);
        bt(st, 12, fit_status_name(c->f.status));
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO paper_comparison VALUES (?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->ncmp; i++) {
        const struct compare *c = &a->cmp[i];
        bt(st, 1, c->quantity);
        bt(st, 2, c->model);
        bd(st, 3, c->value);
        bd(st, 4, c->se);
        sqlite3_bind_int64(st, 5, (sqlite3_int64)c->n);
        bd(st, 6, c->paper);
        bd(st, 7, c->tol);
        if (c->above && isfinite(c->value))
            sqlite3_bind_int(st, 8, c->value > c->paper);
        else if (c->sign && isfinite(c->value) && c->se > 0 && fabs(c->value) > 2 * c->se)
            sqlite3_bind_int(st, 8, c->sign * c->value > 0);
        else if (isfinite(c->value) && isfinite(c->tol))
            sqlite3_bind_int(st, 8, fabs(c->value - c->paper) <= c->tol);
        bt(st, 9, c->note);
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static void write_pile(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st = wprep(w, "INSERT INTO pile_samples VALUES (?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->in.nj; i++) {
        const struct job *j = &a->in.j[i];
        if (!j->have_prof || !is_scene(j, "pile")) continue;
        const struct profile *p = &j->prof;
        for (size_t z = 0; z < p->nz; z++) {
            if (!p->keep[z]) continue;
            sqlite3_bind_int64(st, 1, j->id);
            sqlite3_bind_int64(st, 2, (sqlite3_int64)z);
            bd(st, 3, p->z[z]);
            bd(st, 4, p->q[Q_PHI][z]);
            bd(st, 5, p->q[Q_SZZ][z]);
            bd(st, 6, p->q[Q_CEFF][z]);
            bd(st, 7, pile_c(j, z));
            sqlite3_bind_int(st, 8, p->used[z]);
            bt(st, 9, p->reason[z]);
            wstep(w, st);
        }
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO pile_collapse VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->npc; i++) {
        const struct pcollapse *pc = &a->pc[i];
        const struct fit_curves *c = &pc->c;
        int k = 1;
        bt(st, k++, pc->model);
        bt(st, k++, pc->variable);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)pc->n_piles);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)pc->n_used_piles);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)pc->n_zero);
        bd(st, k++, a->o->pile_log_width);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n_bins);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n_binned);
        bd(st, k++, c->scatter);
        bd(st, k++, c->eta2);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n_curves);
        sqlite3_bind_int64(st, k++, (sqlite3_int64)c->n_pairs);
        bd(st, k++, c->offset_rms);
        bd(st, k++, c->offset_max);
        if (pc->max_a) sqlite3_bind_int64(st, k, pc->max_a);
        k++;
        if (pc->max_b) sqlite3_bind_int64(st, k, pc->max_b);
        k++;
        bt(st, k++, c->status == FIT_OK ? "ok" : "not_enough_data");
        bt(st, k++, pc->note);
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static void write_qs(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st = wprep(w, "INSERT INTO rheology_qs_sensitivity VALUES (?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->nqs; i++) {
        const struct qsrow *r = &a->qs[i];
        bt(st, 1, r->model);
        bd(st, 2, r->i_qs_max);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)r->n_cbins);
        bd(st, 4, r->c_min);
        bd(st, 5, r->c_max);
        bd(st, 6, r->f.intercept);
        bd(st, 7, r->f.se_intercept);
        bd(st, 8, r->f.slope);
        bd(st, 9, r->f.se_slope);
        bt(st, 10, fit_status_name(r->f.status));
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static void write_trends(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st = wprep(w, "INSERT INTO rheology_trends VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->ntr; i++) {
        const struct trend *t = &a->tr[i];
        bt(st, 1, t->model);
        bd(st, 2, t->i_lo);
        bd(st, 3, t->i_hi); /* NULL: no upper end */
        sqlite3_bind_int64(st, 4, (sqlite3_int64)t->n_samples);
        sqlite3_bind_int64(st, 5, (sqlite3_int64)t->n_bins);
        sqlite3_bind_int64(st, 6, (sqlite3_int64)t->n_ibins);
        bd(st, 7, t->c_min);
        bd(st, 8, t->c_max);
        bd(st, 9, t->slope[0]);
        bd(st, 10, t->se[0]);
        bd(st, 11, t->slope[1]);
        bd(st, 12, t->se[1]);
        bt(st, 13, fit_status_name(t->status));
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static void write_criteria(struct writer *w, const struct analysis *a)
{
    sqlite3_stmt *st = wprep(w, "INSERT INTO yield_criterion_jobs VALUES (?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->nyj; i++) {
        const struct ycjob *y = &a->yj[i];
        sqlite3_bind_int64(st, 1, y->job_id);
        bd(st, 2, y->plug_frac);
        bt(st, 3, y->status);
        if (!strcmp(y->status, "ok")) sqlite3_bind_int(st, 4, y->has_plug);
        bd(st, 5, y->h_c);
        bd(st, 6, y->z_y);
        bd(st, 7, y->sigma);
        bd(st, 8, y->tau);
        wstep(w, st);
    }
    sqlite3_finalize(st);
    st = wprep(w, "INSERT INTO yield_criterion_fits VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    for (size_t i = 0; st && i < a->nyf; i++) {
        const struct ycfit *y = &a->yf[i];
        bt(st, 1, y->model);
        bd(st, 2, y->plug_frac);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)y->n_loci);
        bd(st, 4, y->mu);
        bd(st, 5, y->mu_se);
        bd(st, 6, y->k);
        bd(st, 7, y->k_se);
        bd(st, 8, y->theta);
        bd(st, 9, y->max_no);
        bd(st, 10, y->min_plug);
        bd(st, 11, y->onset);
        bt(st, 12, y->onset_status);
        wstep(w, st);
    }
    sqlite3_finalize(st);
}

static char *options_json(const struct aggregate_opts *o)
{
    struct sbuf b = {0};
    sbuf_add(&b, "{\"campaign\":");
    if (o->campaign)
        sbuf_add_json_string(&b, o->campaign);
    else
        sbuf_add(&b, "null");
    sbuf_addf(&b,
              ",\"sample_dz\":%.17g,\"edge_points\":%d,\"i_min\":%.17g,\"c_width\":%.17g,\"i_width\":%.17g,"
              "\"i_qs_max\":%.17g,\"trend_width\":%.17g,\"trim\":{\"min_points\":%zu,\"k_sigma\":%.17g,\"rel_floor\":%.17g},"
              "\"sigma_min_stat\":%.17g,\"grid\":{\"a\":[%.17g,%.17g,%d],\"b\":[%.17g,%.17g,%d]},\"lr_crit\":"
              "%.17g,\"pile_edge_points\":%d,\"pile_log_width\":%.17g}",
              o->sample_dz, o->edge_points, o->i_min, o->c_width, o->i_width, o->i_qs_max, o->trend_width,
              o->trim.min_points,
              o->trim.k_sigma, o->trim.rel_floor, o->sigma_min_stat, o->grid.a_min, o->grid.a_max, o->grid.na,
              o->grid.b_min, o->grid.b_max, o->grid.nb, o->lr_crit, o->pile_edge_points, o->pile_log_width);
    return sbuf_take(&b);
}

static const char *const analysis_tables[] = {
    "job_analysis",   "locus_points",     "material_fits",    "static_fits",     "scaling_fits",
    "plug_onset",     "exponent_search",  "exponent_surface", "profile_samples", "rheology_bins",
    "rheology_cbins", "paper_comparison", "pile_samples",     "pile_collapse",    "yield_criterion_jobs",
    "yield_criterion_fits", "rheology_qs_sensitivity", "rheology_trends",
};

int aggregate_run(struct db *db, const struct aggregate_opts *opts, struct aggregate_counts *counts,
                  char **cause)
{
    struct aggregate_opts def;
    if (!opts) {
        aggregate_opts_default(&def);
        opts = &def;
    }
    if (!(opts->c_width > 0) || !(opts->i_width > 0) || !(opts->pile_log_width > 0) || opts->grid.na < 1 ||
        opts->grid.nb < 1)
        return set_cause(cause, "aggregate: bin widths must be > 0 and the (a, b) grid at least 1 x 1");
    double t0 = now_wall();
    struct analysis a;
    memset(&a, 0, sizeof a);
    a.o = opts;
    if (read_input(db, opts, &a.in, cause) != 0) return -1;
    for (size_t i = 0; i < a.in.nj; i++)
        job_flags(&a.in.j[i]);
    models_list(&a);
    compute_materials(&a);
    compute_onset_and_search(&a);
    compute_rheology(&a); /* before the scaling fits: mu0~C_eff uses its C_eff bins; selects pile samples */
    compute_pile(&a);
    compute_scaling(&a);
    compute_comparison(&a);
    compute_criteria(&a); /* last: it changes the jobs' yield points for a while, then restores them */

    int rc = -1;
    struct writer w = {db_sql(db), cause, 0};
    char *optjson = options_json(opts);
    if (db_begin(db) != 0) {
        set_cause(cause, "%s", db_errmsg(db));
        goto done;
    }
    if (db_exec(db, aggregate_schema_sql()) != 0) {
        set_cause(cause, "cannot create the analysis tables (schema/010-analysis.sql): %s", db_errmsg(db));
        goto fail;
    }
    for (size_t t = 0; t < sizeof analysis_tables / sizeof *analysis_tables; t++) {
        char sql[64];
        snprintf(sql, sizeof sql, "DELETE FROM %s", analysis_tables[t]);
        if (db_exec(db, sql) != 0) {
            set_cause(cause, "cannot clear %s: %s", analysis_tables[t], db_errmsg(db));
            goto fail;
        }
    }
    write_jobs(&w, &a);
    write_fits(&w, &a);
    write_search(&w, &a);
    write_rheology(&w, &a);
    write_pile(&w, &a);
    write_criteria(&w, &a);
    write_qs(&w, &a);
    write_trends(&w, &a);
    struct aggregate_counts cn;
    memset(&cn, 0, sizeof cn);
    cn.n_jobs = a.in.nj;
    cn.n_materials = a.nm;
    for (size_t i = 0; i < a.nm; i++) {
        cn.n_dyn_ok += a.m[i].dyn.status == FIT_OK;
        cn.n_stat_ok += a.m[i].stat.status == FIT_OK;
    }
    cn.n_profiles = a.in.n_profiles;
    cn.n_profiles_missing = a.in.n_missing;
    for (size_t i = 0; i < a.in.nj; i++) {
        const struct job *j = &a.in.j[i];
        if (is_scene(j, "incline")) cn.n_samples += j->rheo_samples;
        if (is_scene(j, "pile") && j->rheo_samples) {
            cn.n_piles++;
            cn.n_pile_samples += j->rheo_samples;
        }
    }
    cn.n_bins = a.nrb;
    for (size_t i = 0; i < a.nse; i++)
        cn.n_searches += a.se[i].c.status == FIT_OK;
    sqlite3_stmt *st =
        wprep(&w, "INSERT INTO analysis_runs(started_at, finished_at, sweep_version, campaign, "
                  "options, n_jobs, n_materials, n_profiles, n_profiles_missing, notes) "
                  "VALUES (?,?,?,?,?,?,?,?,?,?)");
    if (st) {
        char *notes =
            a.in.n_no_material
                ? xasprintf("%zu incline/ramp job(s) without model, Nc, kn or Q: not in any material",
                            a.in.n_no_material)
                : NULL;
        bd(st, 1, t0);
        bd(st, 2, now_wall());
        bt(st, 3, COHESIM_VERSION " (git " COHESIM_GIT ")");
        bt(st, 4, opts->campaign);
        bt(st, 5, optjson);
        sqlite3_bind_int64(st, 6, (sqlite3_int64)cn.n_jobs);
        sqlite3_bind_int64(st, 7, (sqlite3_int64)cn.n_materials);
        sqlite3_bind_int64(st, 8, (sqlite3_int64)cn.n_profiles);
        sqlite3_bind_int64(st, 9, (sqlite3_int64)cn.n_profiles_missing);
        bt(st, 10, notes);
        wstep(&w, st);
        sqlite3_finalize(st);
        free(notes);
    }
    if (w.failed) goto fail;
    if (db_commit(db) != 0) {
        set_cause(cause, "%s", db_errmsg(db));
        goto done;
    }
    if (counts) *counts = cn;
    rc = 0;
    goto done;
fail:
    db_rollback(db);
done:
    free(optjson);
    analysis_free(&a);
    return rc;
}

/* ---- report: plots (plot.h) and report.md from the analysis tables ---- */

struct rows {
    size_t n;
    int ncol;
    double *c[8]; /* ncol arrays of n values; NaN for NULL or text */
};

static void rows_free(struct rows *r)
{
    for (int k = 0; k < r->ncol; k++)
        free(r->c[k]);
    memset(r, 0, sizeof *r);
}

/* the numeric columns of a query; ?1 is text1 (may be NULL), ?2, ?3, ... the doubles of params */
static int fetch(sqlite3 *h, const char *sql, const char *text1, const double *params, int np, struct rows *r,
                 char **cause)
{
    sqlite3_stmt *st = NULL;
    memset(r, 0, sizeof *r);
    if (sqlite3_prepare_v2(h, sql, -1, &st, NULL) != SQLITE_OK)
        return set_cause(cause, "report: %s (%.60s...)", sqlite3_errmsg(h), sql);
    if (text1) sqlite3_bind_text(st, 1, text1, -1, SQLITE_TRANSIENT);
    for (int k = 0; k < np; k++)
        sqlite3_bind_double(st, 2 + k, params[k]);
    r->ncol = sqlite3_column_count(st) > 8 ? 8 : sqlite3_column_count(st);
    size_t cap = 0;
    int s;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        if (r->n == cap) {
            cap = cap ? 2 * cap : 64;
            for (int k = 0; k < r->ncol; k++)
                r->c[k] = xreallocarray(r->c[k], cap, sizeof(double));
        }
        for (int k = 0; k < r->ncol; k++)
            r->c[k][r->n] = col_d(st, k);
        r->n++;
    }
    sqlite3_finalize(st);
    if (s != SQLITE_DONE) {
        rows_free(r);
        return set_cause(cause, "report: %s", sqlite3_errmsg(h));
    }
    return 0;
}

struct report {
    sqlite3 *h;
    const char *outdir;
    FILE *log;
    int have_gp;
    struct sbuf plots; /* Markdown list of the figures */
    char **cause;
    int failed;
};

/* render p as outdir/name; adds it to the figure list with caption; NULL-safe on an earlier failure */
static void emit(struct report *r, struct plot *p, const char *name, const char *caption)
{
    if (r->failed || !r->have_gp) {
        plot_destroy(p);
        return;
    }
    char *png = path_join(r->outdir, name);
    int rc = plot_render(p, png, r->cause);
    if (rc < 0) r->failed = 1;
    if (rc == 0) {
        sbuf_addf(&r->plots, "- %s: [%s](%s)\n\n  ![%s](%s)\n", caption, name, name, name, name);
        if (r->log) fprintf(r->log, "wrote %s\n", png);
    }
    plot_destroy(p);
    free(png);
}

static void fmt_num(char *buf, size_t n, double v)
{
    snprintf(buf, n, "%.4g", v);
}

static void plot_profiles(struct report *r)
{
    struct rows th = {0}, jobs = {0}, pr = {0};
    if (fetch(r->h,
              "SELECT DISTINCT theta FROM job_analysis WHERE scene = 'incline' AND profile_nodes > 0 AND "
              "steady = 1 AND theta IS NOT NULL ORDER BY theta",
              NULL, NULL, 0, &th, r->cause) != 0) {
        r->failed = 1;
        return;
    }
    for (size_t t = 0; t < th.n && !r->failed; t++) {
        if (fetch(r->h,
                  "SELECT job_id, Nc, kn, Q, Nc_eff, coalesce(base_top, 0) FROM job_analysis WHERE "
                  "scene = 'incline' AND profile_nodes > 0 AND steady = 1 AND theta = ?2 "
                  "ORDER BY Nc_eff, job_id",
                  NULL, &th.c[0][t], 1, &jobs, r->cause) != 0) {
            r->failed = 1;
            break;
        }
        char title[160], name[96], cap[160];
        snprintf(title, sizeof title, "steady velocity profiles, {/Symbol q} = %g deg", th.c[0][t]);
        struct plot *p = plot_create(title, "v_x / (g d)^{1/2}", "(z - z_{base}) / d");
        size_t nmax = 12;
        for (size_t k = 0; k < jobs.n && k < nmax; k++) {
            /* at most nmax profiles, spread evenly over Nc_eff */
            size_t i =
                jobs.n <= nmax ? k : (size_t)llround((double)k * (double)(jobs.n - 1) / (double)(nmax - 1));
            double id = jobs.c[0][i];
            if (fetch(r->h, "SELECT v_x, z FROM profile_samples WHERE job_id = ?2 ORDER BY node", NULL, &id,
                      1, &pr, r->cause) != 0) {
                r->failed = 1;
                break;
            }
            for (size_t q = 0; q < pr.n; q++)
                pr.c[1][q] -= jobs.c[5][i];
            char lab[128];
            snprintf(lab, sizeof lab, "Nc=%g kn=%g Q=%g (Nc_eff=%.3g)", jobs.c[1][i], jobs.c[2][i],
                     jobs.c[3][i], jobs.c[4][i]);
            plot_add(p, PLOT_LINES, lab, pr.c[0], pr.c[1], NULL, pr.n);
            rows_free(&pr);
        }
        plot_set_range(p, NAN, NAN, 0, NAN);
        snprintf(name, sizeof name, "velocity_profiles_theta%g.png", th.c[0][t]);
        snprintf(cap, sizeof cap, "velocity profiles at %g deg (%zu steady jobs%s)", th.c[0][t], jobs.n,
                 jobs.n > nmax ? ", 12 shown" : "");
        emit(r, p, name, cap);
        rows_free(&jobs);
    }
    rows_free(&th);
}

/* v^s or h_c against Nc_eff, one series per angle, with the power law of the plug-flow jobs */
static void plot_vs_hc(struct report *r, int hc)
{
    struct rows th = {0}, pts = {0};
    if (fetch(r->h,
              "SELECT DISTINCT theta FROM job_analysis WHERE scene = 'incline' AND steady = 1 AND "
              "coalesce(arrested, 0) = 0 AND Nc_eff > 0 AND theta IS NOT NULL ORDER BY theta",
              NULL, NULL, 0, &th, r->cause) != 0) {
        r->failed = 1;
        return;
    }
    struct plot *p = hc ? plot_create("plug thickness", "N_c^{eff} / (m g)", "h_c / d")
                        : plot_create("free-surface velocity", "N_c^{eff} / (m g)", "v^s / (g d)^{1/2}");
    plot_set_log(p, 1, !hc);
    double ymax = 0;
    for (size_t t = 0; t < th.n; t++) {
        const char *sql = hc ? "SELECT Nc_eff, h_c, plug_flow FROM job_analysis WHERE scene = 'incline' AND "
                               "steady = 1 AND coalesce(arrested, 0) = 0 AND Nc_eff > 0 AND theta = ?2"
                             : "SELECT Nc_eff, v_s, plug_flow FROM job_analysis WHERE scene = 'incline' AND "
                               "steady = 1 AND coalesce(arrested, 0) = 0 AND Nc_eff > 0 AND theta = ?2";
        if (fetch(r->h, sql, NULL, &th.c[0][t], 1, &pts, r->cause) != 0) {
            r->failed = 1;
            break;
        }
        char lab[64];
        snprintf(lab, sizeof lab, "theta = %g deg", th.c[0][t]);
        plot_add(p, PLOT_POINTS, lab, pts.c[0], pts.c[1], NULL, pts.n);
        double *y = xcalloc(pts.n ? pts.n : 1, sizeof *y), xlo = INFINITY, xhi = 0;
        for (size_t i = 0; i < pts.n; i++) {
            y[i] = pts.c[2][i] == 1 ? pts.c[1][i] : NAN;
            if (pts.c[1][i] > ymax) ymax = pts.c[1][i];
            if (pts.c[2][i] == 1) {
                xlo = fmin(xlo, pts.c[0][i]);
                xhi = fmax(xhi, pts.c[0][i]);
            }
        }
        struct fit_power fp;
        if (fit_power(pts.c[0], y, pts.n, &fp) == FIT_OK) {
            char expr[96], flab[128];
            snprintf(expr, sizeof expr, "%.6g*x**(%.6g)", fp.prefactor, fp.exponent);
            snprintf(flab, sizeof flab, "%g deg plug flow: %.3g Nc_eff^%.3f (R2 %.3f)", th.c[0][t],
                     fp.prefactor, fp.exponent, fp.log.r2);
            plot_add_function_range(p, flab, expr, xlo, xhi);
        }
        free(y);
        rows_free(&pts);
    }
    if (hc && ymax > 0) {
        double x[2] = {0.6, 0.6}, y[2] = {0, ymax};
        plot_add(p, PLOT_LINES, "paper: plug onset Nc_eff = 0.6 (29 deg)", x, y, NULL, 2);
    }
    rows_free(&th);
    emit(r, p, hc ? "h_c_vs_Nc_eff.png" : "v_s_vs_Nc_eff.png",
         hc ? "h_c against N_c^eff (steady flowing jobs; lines: power laws over the plug-flow jobs)"
            : "v^s against N_c^eff (steady flowing jobs; lines: power laws over the plug-flow jobs)");
}

static void plot_loci(struct report *r, int stat)
{
    sqlite3_stmt *st = NULL;
    const char *groups = stat ? "SELECT model, Nc, NULL, NULL, tau_c_stat, mu_s_stat FROM static_fits "
                                "WHERE tau_c_stat IS NOT NULL ORDER BY n_stat DESC, model, Nc LIMIT 10"
                              : "SELECT model, Nc, kn, Q, tau_c_dyn, mu_s_dyn FROM material_fits "
                                "WHERE tau_c_dyn IS NOT NULL ORDER BY n_dyn DESC, model, Nc, kn, Q LIMIT 10";
    if (sqlite3_prepare_v2(r->h, groups, -1, &st, NULL) != SQLITE_OK) {
        set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
        r->failed = 1;
        return;
    }
    struct plot *p = plot_create(stat ? "static yield loci (ramp), pooled per N_c"
                                      : "dynamic yield loci (steady inclines with a plug)",
                                 "{/Symbol s}_{zz}^{yield} d^2/(m g)", "{/Symbol t}_{xz}^{yield} d^2/(m g)");
    plot_set_key(p, "inside left top");
    size_t ng = 0;
    while (sqlite3_step(st) == SQLITE_ROW && !r->failed) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        double key[3] = {col_d(st, 1), col_d(st, 2), col_d(st, 3)}, tc = col_d(st, 4), mu = col_d(st, 5);
        struct rows pts = {0};
        const char *sql =
            stat ? "SELECT sigma, tau FROM stat_locus WHERE model = ?1 AND Nc = ?2 AND used_pooled = 1"
                 : "SELECT sigma, tau FROM dyn_locus WHERE model = ?1 AND Nc = ?2 AND kn = ?3 AND "
                   "Q = ?4 AND used = 1";
        if (fetch(r->h, sql, model, key, stat ? 1 : 3, &pts, r->cause) != 0) {
            r->failed = 1;
            break;
        }
        char lab[160], expr[96];
        if (stat)
            snprintf(lab, sizeof lab, "%s Nc=%g: %.3g + %.3f sigma", model, key[0], tc, mu);
        else
            snprintf(lab, sizeof lab, "%s Nc=%g kn=%g Q=%g: %.3g + %.3f sigma", model, key[0], key[1], key[2],
                     tc, mu);
        plot_add(p, PLOT_POINTS, lab, pts.c[0], pts.c[1], NULL, pts.n);
        double smax = 0;
        for (size_t i = 0; i < pts.n; i++)
            smax = fmax(smax, pts.c[0][i]);
        snprintf(expr, sizeof expr, "%.8g + %.8g*x", tc, mu);
        plot_add_function_range(p, "", expr, 0, smax > 0 ? 1.05 * smax : 1);
        rows_free(&pts);
        ng++;
    }
    sqlite3_finalize(st);
    struct rows ex = {0};
    if (!r->failed && fetch(r->h,
                            stat ? "SELECT sigma, tau FROM stat_locus WHERE used_pooled = 0"
                                 : "SELECT sigma, tau FROM dyn_locus WHERE used = 0",
                            NULL, NULL, 0, &ex, r->cause) != 0)
        r->failed = 1;
    plot_add(p, PLOT_POINTS,
             stat ? "left out (thin-pile tail, no start)" : "left out (see locus_points.reason)", ex.c[0],
             ex.c[1], NULL, ex.n);
    rows_free(&ex);
    plot_set_range(p, 0, NAN, 0, NAN);
    char cap[128];
    snprintf(cap, sizeof cap, "%s yield loci with their Mohr-Coulomb fits (%zu %s%s)",
             stat ? "static" : "dynamic", ng, stat ? "N_c" : "materials",
             ng == 10 ? ", the 10 with most points" : "");
    emit(r, p, stat ? "yield_loci_stat.png" : "yield_loci_dyn.png", cap);
}

static double scaling_slope(sqlite3 *h, const char *rel, const char *model)
{
    struct rows r = {0};
    double v = NAN;
    char *sql = xasprintf("SELECT slope FROM scaling_fits WHERE relation = '%s' AND model = ?1 AND "
                          "form = 'proportional'",
                          rel);
    if (fetch(h, sql, model, NULL, 0, &r, NULL) == 0 && r.n) v = r.c[0][0];
    rows_free(&r);
    free(sql);
    return v;
}

static void plot_tau_c(struct report *r, int stat)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(r->h,
                           "SELECT DISTINCT model FROM job_analysis WHERE model IS NOT NULL ORDER BY model",
                           -1, &st, NULL) != SQLITE_OK) {
        r->failed = 1;
        set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
        return;
    }
    struct plot *p =
        stat ? plot_create("static cohesive stress", "N_c / (m g)", "{/Symbol t}_c^{stat} d^2/(m g)")
             : plot_create("dynamic cohesive stress", "N_c^{eff} / (m g)", "{/Symbol t}_c^{dyn} d^2/(m g)");
    plot_set_key(p, "inside left top");
    size_t npts = 0;
    while (sqlite3_step(st) == SQLITE_ROW && !r->failed) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        struct rows pts = {0};
        const char *sql = stat ? "SELECT Nc, tau_c_stat, coalesce(tau_c_stat_se, 0) FROM static_fits "
                                 "WHERE model = ?1 AND tau_c_stat IS NOT NULL"
                               : "SELECT Nc_eff, tau_c_dyn, coalesce(tau_c_dyn_se, 0) FROM material_fits "
                                 "WHERE model = ?1 AND tau_c_dyn IS NOT NULL";
        if (fetch(r->h, sql, model, NULL, 0, &pts, r->cause) != 0) {
            r->failed = 1;
            break;
        }
        plot_add(p, PLOT_YERRORBARS, model, pts.c[0], pts.c[1], pts.c[2], pts.n);
        npts += pts.n;
        double k = scaling_slope(r->h, stat ? "tau_c_stat~Nc" : "tau_c_dyn~Nc_eff", model);
        if (isfinite(k) && pts.n) {
            char expr[64], lab[96];
            snprintf(expr, sizeof expr, "%.8g*x", k);
            snprintf(lab, sizeof lab, "%s fit: %.4g x", model, k);
            plot_add_function(p, lab, expr);
        }
        rows_free(&pts);
    }
    sqlite3_finalize(st);
    if (npts) /* the paper's line only beside data: a figure without data is not drawn */
        plot_add_function(p, stat ? "paper Eq. 4: 0.07 N_c" : "paper Eq. 3: 1.31 N_c^eff",
                          stat ? "0.07*x" : "1.31*x");
    plot_set_range(p, 0, NAN, 0, NAN);
    emit(r, p, stat ? "tau_c_stat_vs_Nc.png" : "tau_c_dyn_vs_Nc_eff.png",
         stat ? "tau_c^stat against N_c (pooled static fits)" : "tau_c^dyn against N_c^eff (material fits)");
}

static void plot_surfaces(struct report *r)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(r->h,
                           "SELECT model, theta, a, b, n FROM exponent_search WHERE status = 'ok' "
                           "ORDER BY model, theta",
                           -1, &st, NULL) != SQLITE_OK) {
        r->failed = 1;
        set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
        return;
    }
    while (sqlite3_step(st) == SQLITE_ROW && !r->failed) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        double theta = col_d(st, 1), best[2] = {col_d(st, 2), col_d(st, 3)};
        struct rows g = {0}, reg = {0};
        if (fetch(r->h,
                  "SELECT a, b, r2_sum FROM exponent_surface WHERE model = ?1 AND theta = ?2 ORDER BY ia, ib",
                  model, &theta, 1, &g, r->cause) != 0 ||
            fetch(r->h, "SELECT a, b FROM exponent_surface WHERE model = ?1 AND theta = ?2 AND in_region = 1",
                  model, &theta, 1, &reg, r->cause) != 0) {
            r->failed = 1;
            rows_free(&g);
            break;
        }
        char title[160], name[128], cap[160], *lit = plot_literal(model);
        snprintf(title, sizeof title, "R^2_{v^s} + R^2_{h_c} over (a, b): %s, %g deg", lit, theta);
        free(lit);
        struct plot *p = plot_create(title, "a", "b");
        plot_set_cblabel(p, "R^2_{v^s} + R^2_{h_c}");
        /* the grid's cells edge to edge; colours over the top 0.5 of the sum, where the optimum is */
        double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY, rmax = -INFINITY;
        for (size_t i = 0; i < g.n; i++) {
            amin = fmin(amin, g.c[0][i]);
            amax = fmax(amax, g.c[0][i]);
            bmin = fmin(bmin, g.c[1][i]);
            bmax = fmax(bmax, g.c[1][i]);
            if (isfinite(g.c[2][i])) rmax = fmax(rmax, g.c[2][i]);
        }
        size_t nb_ = 1;
        while (nb_ < g.n && g.c[0][nb_] == g.c[0][0])
            nb_++;
        double da = g.n > nb_ ? (amax - amin) / ((double)(g.n / nb_) - 1) : 1,
               db_ = nb_ > 1 ? (bmax - bmin) / ((double)nb_ - 1) : 1;
        if (g.n) plot_set_range(p, amin - da / 2, amax + da / 2, bmin - db_ / 2, bmax + db_ / 2);
        if (isfinite(rmax)) plot_set_cbrange(p, rmax - 0.5, rmax);
        plot_set_key(p, "outside right top");
        plot_add(p, PLOT_IMAGE, "", g.c[0], g.c[1], g.c[2], g.n);
        plot_add(p, PLOT_POINTS, "95% region", reg.c[0], reg.c[1], NULL, reg.n);
        plot_add(p, PLOT_POINTS, "best", &best[0], &best[1], NULL, 1);
        int hertz = !strcmp(model, "hertz_dmt");
        double pa = hertz ? 1.0 / 3.0 : 0.5, pb = hertz ? 0.75 : 0.25;
        plot_add(p, PLOT_POINTS, hertz ? "paper (1/3, 3/4)" : "paper (1/2, 1/4)", &pa, &pb, NULL, 1);
        snprintf(name, sizeof name, "exponent_surface_%s_theta%g.png", model, theta);
        snprintf(cap, sizeof cap, "R^2 surface of the exponent search (%s, %g deg, %g jobs)", model, theta,
                 col_d(st, 4));
        emit(r, p, name, cap);
        rows_free(&g);
        rows_free(&reg);
    }
    sqlite3_finalize(st);
}

/* The models present in an analysis table, hooke_jkr first (its figures keep the plain names). NULL, with
 * r->failed set and the cause, on a database error. table is one of ours, never user input. */
static sqlite3_stmt *models_in(struct report *r, const char *table)
{
    sqlite3_stmt *st = NULL;
    char sql[160];
    snprintf(sql, sizeof sql, "SELECT DISTINCT model FROM %s ORDER BY model <> 'hooke_jkr', model", table);
    if (sqlite3_prepare_v2(r->h, sql, -1, &st, NULL) != SQLITE_OK) {
        r->failed = 1;
        set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
        return NULL;
    }
    return st;
}

static void plot_rheology(struct report *r)
{
    sqlite3_stmt *st = models_in(r, "rheology_bins");
    if (!st) return;
    int first = 1;
    while (sqlite3_step(st) == SQLITE_ROW && !r->failed) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        struct rows cb = {0};
        if (fetch(r->h,
                  "SELECT DISTINCT c_bin, c_lo, c_hi FROM rheology_bins WHERE model = ?1 ORDER BY c_bin "
                  "LIMIT 8",
                  model, NULL, 0, &cb, r->cause) != 0) {
            r->failed = 1;
            break;
        }
        for (int phi = 0; phi < 2 && !r->failed; phi++) {
            char title[128], *lit = plot_literal(model);
            snprintf(title, sizeof title, "%s(I) by C^{eff} bin (%s)", phi ? "{/Symbol f}" : "{/Symbol m}",
                     lit);
            free(lit);
            struct plot *p = plot_create(title, "I", phi ? "{/Symbol f}" : "{/Symbol m}");
            for (size_t k = 0; k < cb.n; k++) {
                struct rows pts = {0};
                const char *sql = phi ? "SELECT I_mean, phi_mean, coalesce(phi_se, 0) FROM rheology_bins "
                                        "WHERE model = ?1 AND c_bin = ?2 ORDER BY i_bin"
                                      : "SELECT I_mean, mu_mean, coalesce(mu_se, 0) FROM rheology_bins "
                                        "WHERE model = ?1 AND c_bin = ?2 ORDER BY i_bin";
                if (fetch(r->h, sql, model, &cb.c[0][k], 1, &pts, r->cause) != 0) {
                    r->failed = 1;
                    break;
                }
                char lab[64];
                snprintf(lab, sizeof lab, "C_eff in [%.3g, %.3g)", cb.c[1][k], cb.c[2][k]);
                plot_add(p, PLOT_YERRORBARS, lab, pts.c[0], pts.c[1], pts.c[2], pts.n);
                rows_free(&pts);
            }
            char name[96], cap[128];
            snprintf(name, sizeof name, "%s%s%s.png", phi ? "phi_I" : "mu_I", first ? "" : "_",
                     first ? "" : model);
            snprintf(cap, sizeof cap,
                     "%s(I) in the %zu lowest C^eff bins (%s; bin means and standard errors)",
                     phi ? "phi" : "mu", cb.n, model);
            emit(r, p, name, cap);
        }
        rows_free(&cb);
        first = 0;
    }
    sqlite3_finalize(st);
}

/* paper Fig. 6 and its inset: phi against C_eff and against C (log x), one curve per settled pile (at most
 * 20, spread over Nc_eff), and the samples left out next to the base and the surface */
static void plot_pile(struct report *r)
{
    sqlite3_stmt *st = models_in(r, "pile_collapse");
    if (!st) return;
    int first = 1;
    while (sqlite3_step(st) == SQLITE_ROW && !r->failed) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        for (int v = 0; v < 2 && !r->failed; v++) {
            struct rows jobs = {0}, pts = {0};
            const char *jsql =
                v ? "SELECT job_id, Nc, kn, Q, Nc_eff FROM job_analysis WHERE scene = 'pile' AND "
                    "model = ?1 AND rheology_samples > 0 AND Nc > 0 ORDER BY Nc_eff, job_id"
                  : "SELECT job_id, Nc, kn, Q, Nc_eff FROM job_analysis WHERE scene = 'pile' AND "
                    "model = ?1 AND rheology_samples > 0 AND Nc_eff > 0 ORDER BY Nc_eff, job_id";
            if (fetch(r->h, jsql, model, NULL, 0, &jobs, r->cause) != 0) {
                r->failed = 1;
                break;
            }
            char title[160], *lit = plot_literal(model);
            snprintf(title, sizeof title, "poured piles at {/Symbol q} = 0: {/Symbol f} against %s (%s)",
                     v ? "C" : "C^{eff}", lit);
            free(lit);
            struct plot *p = plot_create(title,
                                         v ? "C = N_c / ({/Symbol s}_{zz} d^2)"
                                           : "C^{eff} = N_c^{eff} / ({/Symbol s}_{zz} d^2)",
                                         "{/Symbol f}");
            plot_set_log(p, 1, 0);
            size_t nmax = 20;
            for (size_t k = 0; k < jobs.n && k < nmax; k++) {
                size_t i = jobs.n <= nmax
                               ? k
                               : (size_t)llround((double)k * (double)(jobs.n - 1) / (double)(nmax - 1));
                double id = jobs.c[0][i];
                if (fetch(r->h,
                          v ? "SELECT C, phi FROM pile_samples WHERE job_id = ?2 AND used = 1 ORDER BY node"
                            : "SELECT C_eff, phi FROM pile_samples WHERE job_id = ?2 AND used = 1 ORDER BY "
                              "node",
                          NULL, &id, 1, &pts, r->cause) != 0) {
                    r->failed = 1;
                    break;
                }
                char lab[128];
                snprintf(lab, sizeof lab, "Nc=%g kn=%g Q=%g (Nc_eff=%.3g)", jobs.c[1][i], jobs.c[2][i],
                         jobs.c[3][i], jobs.c[4][i]);
                plot_add(p, PLOT_LINESPOINTS, lab, pts.c[0], pts.c[1], NULL, pts.n);
                rows_free(&pts);
            }
            if (!r->failed &&
                fetch(
                    r->h,
                    v ? "SELECT s.C, s.phi FROM pile_samples s JOIN job_analysis j USING (job_id) WHERE "
                        "j.model = ?1 AND s.reason = 'edge'"
                      : "SELECT s.C_eff, s.phi FROM pile_samples s JOIN job_analysis j USING (job_id) WHERE "
                        "j.model = ?1 AND s.reason = 'edge'",
                    model, NULL, 0, &pts, r->cause) != 0)
                r->failed = 1;
            if (jobs.n)
                plot_add(p, PLOT_POINTS, "next to the base or the surface (left out)", pts.c[0], pts.c[1],
                         NULL, pts.n);
            rows_free(&pts);
            char name[96], cap[192];
            snprintf(name, sizeof name, "%s%s%s.png", v ? "phi_C" : "phi_C_eff", first ? "" : "_",
                     first ? "" : model);
            snprintf(cap, sizeof cap, "phi against %s in the settled piles (%s; %zu pile(s)%s, N_c > 0)",
                     v ? "C (paper Fig. 6 inset)" : "C^eff (paper Fig. 6)", model, jobs.n,
                     jobs.n > nmax ? ", 20 shown" : "");
            emit(r, p, name, cap);
            rows_free(&jobs);
        }
        first = 0;
    }
    sqlite3_finalize(st);
}

/* one sentence per model: does phi collapse better against C_eff than against C (E9)? */
static int pile_verdict(struct report *r, struct sbuf *md)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(
            r->h,
            "SELECT e.model, e.offset_max, c.offset_max, e.n_pairs, c.n_pairs FROM pile_collapse e "
            "JOIN pile_collapse c ON c.model = e.model AND c.variable = 'C' WHERE "
            "e.variable = 'C_eff' ORDER BY e.model",
            -1, &st, NULL) != SQLITE_OK)
        return set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
    while (sqlite3_step(st) == SQLITE_ROW) {
        const char *model = (const char *)sqlite3_column_text(st, 0);
        double oe = col_d(st, 1), oc = col_d(st, 2);
        if (!isfinite(oe) || !isfinite(oc)) {
            sbuf_addf(
                md,
                "- %s: not decidable, too few overlapping pile curves (%lld against C^eff, %lld against "
                "C).\n",
                model, (long long)sqlite3_column_int64(st, 3), (long long)sqlite3_column_int64(st, 4));
            continue;
        }
        sbuf_addf(
            md,
            "- %s: largest offset between two pile curves %.3g against C^eff, %.3g against C: φ collapses "
            "%s against C^eff than against C. E9: collapse against C^eff (≤ 0.01) %s, non-collapse "
            "against C (> 0.02) %s.\n",
            model, oe, oc, oe < oc ? "better" : "no better", oe <= 0.01 ? "yes" : "NO",
            oc > 0.02 ? "yes" : "NO");
    }
    sqlite3_finalize(st);
    sbuf_addc(md, '\n');
    return 0;
}

/* a Markdown table from a query: every column printed as text, REAL as %.4g, NULL as "—" */
static int md_table(struct report *r, struct sbuf *md, const char *header, const char *sql)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(r->h, sql, -1, &st, NULL) != SQLITE_OK)
        return set_cause(r->cause, "report: %s (%.60s...)", sqlite3_errmsg(r->h), sql);
    int nc = sqlite3_column_count(st), s;
    size_t nrow = 0;
    sbuf_addf(md, "| %s |\n|", header);
    for (int c = 0; c < nc; c++)
        sbuf_add(md, " --- |");
    sbuf_addc(md, '\n');
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        sbuf_add(md, "|");
        for (int c = 0; c < nc; c++) {
            char buf[64];
            int t = sqlite3_column_type(st, c);
            if (t == SQLITE_NULL)
                sbuf_add(md, " — |");
            else if (t == SQLITE_FLOAT) {
                fmt_num(buf, sizeof buf, sqlite3_column_double(st, c));
                sbuf_addf(md, " %s |", buf);
            } else {
                const char *v = (const char *)sqlite3_column_text(st, c);
                sbuf_add(md, " ");
                for (; v && *v; v++)
                    sbuf_addc(md, *v == '|' ? '/' : *v == '\n' ? ' ' : *v);
                sbuf_add(md, " |");
            }
        }
        sbuf_addc(md, '\n');
        nrow++;
    }
    sqlite3_finalize(st);
    if (s != SQLITE_DONE) return set_cause(r->cause, "report: %s", sqlite3_errmsg(r->h));
    if (!nrow) sbuf_add(md, "\n(no rows)\n");
    sbuf_addc(md, '\n');
    return 0;
}

int aggregate_report(struct db *db, const char *outdir, FILE *log, char **cause)
{
    struct report r = {db_sql(db), outdir, log, 0, {0}, cause, 0};
    struct sbuf md = {0};
    char *why = NULL;
    int rc = -1;
    struct rows run = {0};
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(r.h,
                           "SELECT id, datetime(finished_at, 'unixepoch'), sweep_version, campaign, n_jobs, "
                           "n_materials, n_profiles, n_profiles_missing, notes FROM analysis_runs "
                           "ORDER BY id DESC LIMIT 1",
                           -1, &st, NULL) != SQLITE_OK ||
        sqlite3_step(st) != SQLITE_ROW) {
        set_cause(cause, "%s holds no analysis: run `sweep aggregate --db %s` first", db_path(db),
                  db_path(db));
        goto done;
    }
    if (mkdir_p(outdir) != 0) {
        set_cause(cause, "cannot create %s: %s", outdir, strerror(errno));
        goto done;
    }
    r.have_gp = plot_available(&why);
    sbuf_add(&md, "# cohesim analysis report\n\n");
    const char *camp = (const char *)sqlite3_column_text(st, 3);
    sbuf_addf(&md,
              "Database `%s`, analysis %lld of %s UTC (sweep %s), %s. %lld done flow jobs, %lld materials; "
              "profiles read for %lld incline and pile jobs, %lld without (see "
              "`job_analysis.profile_note`).%s%s\n\n",
              db_path(db), (long long)sqlite3_column_int64(st, 0), sqlite3_column_text(st, 1),
              sqlite3_column_text(st, 2), camp ? "campaign " : "every campaign",
              (long long)sqlite3_column_int64(st, 4), (long long)sqlite3_column_int64(st, 5),
              (long long)sqlite3_column_int64(st, 6), (long long)sqlite3_column_int64(st, 7),
              sqlite3_column_text(st, 8) ? " " : "",
              sqlite3_column_text(st, 8) ? (const char *)sqlite3_column_text(st, 8) : "");
    if (camp) sbuf_addf(&md, "Campaign: `%s`.\n\n", camp);
    sbuf_add(
        &md,
        "Definitions of every number: `docs/analysis.md`. Every table below is one SELECT on the "
        "database (`sweep query --db FILE --header \"SELECT * FROM material_fits\"`). The paper gives no "
        "error bars; the tolerances are ACCEPTANCE.md section E's.\n\n");
    sqlite3_finalize(st);
    st = NULL;

    sbuf_add(&md, "## Against the paper\n\n");
    if (md_table(&r, &md, "quantity | model | this database | ± | n | paper | tolerance | within | note",
                 "SELECT quantity, model, value, se, n, paper_value, tolerance, "
                 "CASE within WHEN 1 THEN 'yes' WHEN 0 THEN 'NO' END, note FROM paper_comparison "
                 "ORDER BY model, rowid") != 0)
        goto done;
    sbuf_add(&md, "## Dynamic yield loci per material (`material_fits`)\n\n"
                  "τ = τ_c^dyn + μ_s^dyn σ over the steady incline jobs with a plug (paper: μ_s^dyn ≈ 0.44, "
                  "τ_c^dyn ≈ 1.31 N_c^eff).\n\n");
    if (md_table(
            &r, &md,
            "model | N_c | k_n | Q | N_c^eff | τ_c^dyn | ± | μ_s^dyn | ± | R² | n | left out | status",
            "SELECT model, Nc, kn, Q, Nc_eff, tau_c_dyn, tau_c_dyn_se, mu_s_dyn, mu_s_dyn_se, r2_dyn, n_dyn, "
            "n_dyn_excluded, status_dyn FROM material_fits WHERE n_dyn + n_dyn_excluded > 0 "
            "ORDER BY model, Nc_eff, Nc, kn, Q") != 0)
        goto done;
    sbuf_add(
        &md,
        "## Static yield loci pooled per N_c (`static_fits`; per material in `material_fits`)\n\n"
        "Fitted on the thick-pile part (docs/analysis.md: the thick-pile rule). Paper: μ_s^stat ≈ 0.38 at "
        "N_c = 0, ≈ 0.48 above; τ_c^stat ≈ 0.07 N_c.\n\n");
    if (md_table(&r, &md,
                 "model | N_c | materials | used | valid | τ_c^stat | ± | μ_s^stat | ± | R² | σ_min | status",
                 "SELECT model, Nc, n_materials, n_stat, n_points, tau_c_stat, tau_c_stat_se, mu_s_stat, "
                 "mu_s_stat_se, r2_stat, sigma_min_stat, status_stat FROM static_fits ORDER BY model, Nc") !=
        0)
        goto done;
    sbuf_add(&md, "## Across materials (`scaling_fits`)\n\n");
    if (md_table(&r, &md,
                 "relation | model | form | n | slope | ± | intercept | ± | R² | paper slope | status | note",
                 "SELECT relation, model, form, n, slope, slope_se, intercept, intercept_se, r2, "
                 "paper_slope, status, "
                 "note FROM scaling_fits ORDER BY model, relation, form") != 0)
        goto done;
    sbuf_add(&md, "## Exponent search (`exponent_search`, surface in `exponent_surface`)\n\n"
                  "N_c^eff = N_c (N_c/k_n d)^a / Q^b; the grid cell with the largest R²_vs + R²_hc over the "
                  "plug-flow jobs, and the 95 % likelihood-ratio region (paper: a = 1/2, b = 1/4).\n\n");
    if (md_table(&r, &md,
                 "model | θ | n | a | b | R²_vs | R²_hc | region a | region b | R² sum at paper (a, b) | "
                 "paper in region | status",
                 "SELECT model, theta, n, a, b, r2_vs, r2_hc, CASE WHEN a_lo IS NULL THEN 'none (n < 5)' ELSE "
                 "printf('%.3g..%.3g', a_lo, a_hi) END, CASE WHEN b_lo IS NULL THEN 'none (n < 5)' ELSE "
                 "printf('%.3g..%.3g', b_lo, b_hi) END, r2_sum_paper, "
                 "CASE paper_in_region WHEN 1 THEN 'yes' WHEN 0 THEN 'no' END, status FROM exponent_search "
                 "ORDER BY model, theta") != 0)
        goto done;
    sbuf_add(&md, "## Plug onset (`plug_onset`; paper: N_c^eff ≈ 0.6 at 29°)\n\n");
    if (md_table(
            &r, &md,
            "model | θ | jobs | with plug | largest N_c^eff without | smallest with | onset | status",
            "SELECT model, theta, n_jobs, n_plug, nc_eff_max_no_plug, nc_eff_min_plug, nc_eff_onset, status "
            "FROM plug_onset ORDER BY model, theta") != 0)
        goto done;
    sbuf_add(&md,
             "## Rheology: quasi-static limit per C^eff bin (`rheology_cbins`; bins in `rheology_bins`)\n\n"
             "Paper: μ(0, C^eff) ≈ 0.44 + 1.31 C^eff.\n\n");
    if (md_table(
            &r, &md,
            "model | C^eff from | to | samples | mean C^eff | mean φ | I bins fitted | μ(0) | ± | status",
            "SELECT model, c_lo, c_hi, n, C_eff_mean, phi_mean, n_fit, mu0, mu0_se, status FROM "
            "rheology_cbins "
            "ORDER BY model, c_bin") != 0)
        goto done;
    sbuf_add(&md, "## The quasi-static I range (`rheology_qs_sensitivity`; the default is 0.1)\n\n");
    if (md_table(&r, &md,
                 "model | I up to | C^eff bins with a line | C^eff from | to | μ(0, 0) | ± | slope | ± | "
                 "status",
                 "SELECT model, i_qs_max, n_cbins, c_eff_min, c_eff_max, mu0, mu0_se, dmu0_dC_eff, "
                 "dmu0_dC_eff_se, status FROM rheology_qs_sensitivity ORDER BY model, i_qs_max") != 0)
        goto done;
    sbuf_add(&md, "## Trends in C^eff at fixed I (`rheology_trends`; ACCEPTANCE E8: μ rises and φ falls with "
                  "C^eff at small I, the μ(I) curves merge at high I)\n\n");
    if (md_table(&r, &md,
                 "model | I from | to | samples | bins | I bins | C^eff from | to | dμ/dC^eff | ± | dφ/dC^eff | ± "
                 "| status",
                 "SELECT model, i_lo, i_hi, n_samples, n_bins, n_ibins, c_eff_min, c_eff_max, dmu_dC_eff, "
                 "dmu_dC_eff_se, dphi_dC_eff, dphi_dC_eff_se, status FROM rheology_trends ORDER BY model, i_lo") != 0)
        goto done;
    sbuf_add(&md, "## The yield criterion (`yield_criterion_fits`, per job `yield_criterion_jobs`; dem's "
                  "threshold: 0.05)\n\n");
    if (md_table(&r, &md,
                 "model | γ̇ threshold | loci | μ_s^dyn | ± | τ_c^dyn/N_c^eff | ± | θ | largest N_c^eff "
                 "without a plug | smallest with | onset | status",
                 "SELECT model, plug_frac, n_loci, mu_s_dyn, mu_s_dyn_se, tau_per_nc_eff, tau_per_nc_eff_se, "
                 "onset_theta, nc_eff_max_no_plug, nc_eff_min_plug, nc_eff_onset, onset_status FROM "
                 "yield_criterion_fits ORDER BY model, plug_frac") != 0)
        goto done;
    sbuf_add(&md,
             "## Compaction of poured piles (`pile_collapse`; samples in `pile_samples`, `pile_points`)\n\n");
    {
        struct rows opt = {0};
        double ne = NAN, dz = NAN;
        if (fetch(r.h,
                  "SELECT json_extract(options, '$.pile_edge_points'), json_extract(options, '$.sample_dz') "
                  "FROM analysis_runs ORDER BY id DESC LIMIT 1",
                  NULL, NULL, 0, &opt, cause) != 0)
            goto done;
        if (opt.n) ne = opt.c[0][0], dz = opt.c[1][0];
        rows_free(&opt);
        char nes[32] = "pile_edge_points", dzs[32] = "sample_dz";
        if (isfinite(ne)) snprintf(nes, sizeof nes, "%g", ne);
        if (isfinite(dz)) snprintf(dzs, sizeof dzs, "%g d", dz);
        sbuf_addf(
            &md,
            "Paper Fig. 6: in piles poured at θ = 0, φ(z) against C^eff(z) = N_c^eff/(σ_zz d²) falls on one "
            "master curve for all piles, φ against C = N_c/(σ_zz d²) does not (inset). Here each settled "
            "pile gives one curve: one sample every %s above the base, the %s samples next to the rough "
            "base and the %s next to the free surface left out. `offset max` is the largest mean φ "
            "difference between two pile curves where they overlap (`above`/`below`: the two jobs); "
            "ACCEPTANCE E9 asks ≤ 0.01 against C^eff and > 0.02 against C. `scatter` and η² are the "
            "pooled sd of φ and the share of its variance explained in bins of log10 of the variable. "
            "Piles with N_c = 0 sit at C^eff = C = 0, off the log axis (`at 0`).\n\n",
            dzs, nes, nes);
    }
    if (md_table(
            &r, &md,
            "model | against | piles | used | samples | at 0 | curves | pairs | offset max | above | below | "
            "offset rms | scatter | η² | status",
            "SELECT model, variable, n_piles, n_piles_used, n, n_zero, n_curves, n_pairs, offset_max, "
            "max_job_above, max_job_below, offset_rms, scatter, eta2, status FROM pile_collapse "
            "ORDER BY model, variable DESC") != 0)
        goto done;
    if (pile_verdict(&r, &md) != 0) goto done;
    sbuf_add(&md, "## What was left out, and why (`analysis_exclusions`)\n\n");
    if (md_table(&r, &md, "kind | reason | n",
                 "SELECT kind, reason, n FROM analysis_exclusions ORDER BY kind, n DESC") != 0)
        goto done;
    if (r.have_gp) {
        plot_vs_hc(&r, 0);
        plot_vs_hc(&r, 1);
        plot_loci(&r, 0);
        plot_loci(&r, 1);
        plot_tau_c(&r, 0);
        plot_tau_c(&r, 1);
        plot_surfaces(&r);
        plot_rheology(&r);
        plot_pile(&r);
        plot_profiles(&r);
        if (r.failed) goto done;
        sbuf_add(&md, "## Plots\n\nEach PNG has its gnuplot script beside it (`NAME.gp`, data inline).\n\n");
        sbuf_add(&md, r.plots.len ? sbuf_str(&r.plots) : "(nothing to plot yet)\n");
    } else {
        sbuf_addf(&md, "## Plots\n\nSkipped: %s.\n", why ? why : "gnuplot unavailable");
    }
    char *path = path_join(outdir, "report.md");
    if (write_file_atomic(path, md.s ? md.s : "", md.len) != 0) {
        set_cause(cause, "cannot write %s: %s", path, strerror(errno));
        free(path);
        goto done;
    }
    if (log) fprintf(log, "wrote %s\n", path);
    free(path);
    rc = 0;
done:
    sqlite3_finalize(st);
    rows_free(&run);
    sbuf_free(&md);
    sbuf_free(&r.plots);
    free(why);
    return rc;
}
