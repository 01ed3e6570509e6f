/* test_aggregate.c: aggregate_run and aggregate_report on a database built with the project's schema
 * (db_open) and filled with synthetic jobs of known answer:
 *   - dynamic loci on tau = 1.31 Nc_eff + 0.44 sigma (noisy) for six materials, with jobs that must be
 *     excluded (not steady, arrested, no plug), a one-point material, a vertical locus, a cohesionless one;
 *   - static loci tau = 0.07 Nc + mu sigma (mu 0.38 at Nc = 0, 0.48 otherwise) with a thin-pile tail;
 *   - plug-flow v^s = 1.2 x^-0.8, h_c = 4 x^0.9 with x = Nc_eff(1/2, 1/4) over a 3 x 3 x 3 design;
 *   - profiles mu = 0.44 + 1.31 C_eff + 0.5 I, phi = 0.6 - 0.2 I - 0.008 C_eff, from job_profiles and from a
 *     result.h5 written here (one more with a bad checksum, one missing).
 * Checks that the fits recover the parameters within their stated errors, the exclusions and their reasons,
 * the rheology selection counts, idempotency, no NaN/Inf stored, the campaign filter, a locked database,
 * the degenerate databases (empty; no plug at all), and the report's files. Poured piles (Fig. 6, E9): six
 * pile jobs on one known master curve phi(C_eff), with edge layers that must be dropped, a pile that did
 * not settle, one without a profile; the samples, C and C_eff, the collapse against C_eff and the known
 * non-collapse against C. The yield criterion: the yield points measured again at four thresholds, against
 * their closed form on the step profile of make_profile. Scratch: /tmp/sweep-test-agg-PID.
 */
#include <hdf5.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aggregate.h"
#include "db.h"
#include "fit.h"
#include "harness.h"
#include "jobs.h"
#include "plot.h"
#include "xalloc.h"

static char *tmp;
static uint64_t rng_state = 1;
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

static int starts(const char *s, const char *prefix)
{
    return !strncmp(s, prefix, strlen(prefix));
}

static void exec_ok(struct db *db, const char *sql)
{
    char *msg = NULL;
    if (sqlite3_exec(db_sql(db), sql, NULL, NULL, &msg) != SQLITE_OK) {
        printf("FAIL sql: %s: %s\n", sql, msg);
        sqlite3_free(msg);
        exit(1);
    }
}

static double qd(struct db *db, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static double qd(struct db *db, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *sql = xvasprintf(fmt, ap);
    va_end(ap);
    sqlite3_stmt *st = NULL;
    double v = NAN;
    if (sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL) != SQLITE_OK)
        printf("bad test sql: %s: %s\n", sql, sqlite3_errmsg(db_sql(db)));
    else if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_type(st, 0) != SQLITE_NULL)
        v = sqlite3_column_double(st, 0);
    sqlite3_finalize(st);
    free(sql);
    return v;
}

static char *qs(struct db *db, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static char *qs(struct db *db, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *sql = xvasprintf(fmt, ap);
    va_end(ap);
    sqlite3_stmt *st = NULL;
    char *v = NULL;
    if (sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW &&
        sqlite3_column_text(st, 0))
        v = xstrdup((const char *)sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    free(sql);
    return v ? v : xstrdup("(null)");
}

/* ---- synthetic jobs ---- */

static int njobs;
static sqlite3_stmt *ins_job, *ins_res, *ins_sc, *ins_cj, *ins_prof;

struct jspec {
    const char *scene, *model;
    double Nc, kn, Q, theta, H;
    int replica;
    double v_s, h_c, ys, yt, steady, arrested, has_plug; /* incline */
    double theta_start, bs, btau, flow_started;          /* ramp */
    int sub;                                             /* also in campaign 'sub' */
};

static void bind_or_null(sqlite3_stmt *st, int i, double v)
{
    if (isfinite(v))
        sqlite3_bind_double(st, i, v);
    else
        sqlite3_bind_null(st, i);
}

/* result_scalars rows (key, value) of job id; NaN values are left out (the solver writes no such key) */
static void insert_scalars(long long id, const char *const *keys, const double *vals, int n)
{
    for (int k = 0; k < n; k++) {
        if (!isfinite(vals[k])) continue;
        sqlite3_reset(ins_sc);
        sqlite3_bind_int64(ins_sc, 1, id);
        sqlite3_bind_text(ins_sc, 2, keys[k], -1, SQLITE_STATIC);
        sqlite3_bind_double(ins_sc, 3, vals[k]);
        sqlite3_step(ins_sc);
    }
}

static long long add_job(struct db *db, const struct jspec *s)
{
    char hash[80];
    snprintf(hash, sizeof hash, "%064d", ++njobs);
    double nce = NAN;
    nc_eff(s->model, s->Nc, s->kn, s->Q, &nce);
    sqlite3_reset(ins_job);
    sqlite3_bind_text(ins_job, 1, hash, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ins_job, 2, s->scene, -1, SQLITE_STATIC);
    sqlite3_bind_int(ins_job, 3, s->replica);
    sqlite3_bind_text(ins_job, 4, s->model, -1, SQLITE_STATIC);
    bind_or_null(ins_job, 5, s->Nc);
    bind_or_null(ins_job, 6, s->kn);
    bind_or_null(ins_job, 7, s->Q);
    bind_or_null(ins_job, 8, s->theta);
    bind_or_null(ins_job, 9, s->H);
    bind_or_null(ins_job, 10, nce);
    char rd[64];
    snprintf(rd, sizeof rd, "runs/%d", njobs);
    sqlite3_bind_text(ins_job, 11, rd, -1, SQLITE_TRANSIENT);
    if (sqlite3_step(ins_job) != SQLITE_DONE) printf("insert job: %s\n", sqlite3_errmsg(db_sql(db)));
    long long id = sqlite3_last_insert_rowid(db_sql(db));
    sqlite3_reset(ins_res);
    sqlite3_bind_int64(ins_res, 1, id);
    sqlite3_bind_text(ins_res, 2, s->scene, -1, SQLITE_STATIC);
    const double v[] = {s->v_s, s->h_c, s->ys, s->yt, s->steady, s->arrested, s->theta_start, s->bs, s->btau};
    for (int k = 0; k < 9; k++)
        bind_or_null(ins_res, 3 + k, v[k]);
    if (sqlite3_step(ins_res) != SQLITE_DONE) printf("insert result: %s\n", sqlite3_errmsg(db_sql(db)));
    const char *keys[] = {"has_plug", "flow_started", "settled", "z_surface", "base_top"};
    const double vals[] = {s->has_plug, s->flow_started, isfinite(s->flow_started) ? 1 : NAN,
                           !strcmp(s->scene, "incline") ? 22.02 : NAN,
                           !strcmp(s->scene, "incline") ? 2.02 : NAN};
    insert_scalars(id, keys, vals, 5);
    /* a text value must not be taken for a number */
    sqlite3_reset(ins_sc);
    sqlite3_bind_int64(ins_sc, 1, id);
    sqlite3_bind_text(ins_sc, 2, "Nc_eff", -1, SQLITE_STATIC);
    sqlite3_bind_text(ins_sc, 3, ".nan", -1, SQLITE_STATIC);
    sqlite3_step(ins_sc);
    for (int c = 1; c <= 1 + s->sub; c++) {
        sqlite3_reset(ins_cj);
        sqlite3_bind_int(ins_cj, 1, c);
        sqlite3_bind_int64(ins_cj, 2, id);
        sqlite3_bind_int(ins_cj, 3, njobs);
        sqlite3_step(ins_cj);
    }
    return id;
}

static double law_vs(double x)
{
    return 1.2 * pow(x, -0.8);
}
static double law_hc(double x)
{
    return 4.0 * pow(x, 0.9);
}

/* an incline job following the laws (plug when Nc_eff > 0.6); noise on tau_yield and on v^s, h_c */
static long long add_incline(struct db *db, double Nc, double kn, double Q, double theta, int replica)
{
    struct jspec s = {"incline", "hooke_jkr", Nc, kn, Q, theta, 20,  replica, 0,   0,
                      NAN,       NAN,         1,  0,  0, NAN,   NAN, NAN,     NAN, 0};
    double x = fit_nc_eff_ab(Nc, kn, Q, 0.5, 0.25), t = tan(theta * M_PI / 180);
    int plug = x > 0.6;
    s.has_plug = plug;
    s.v_s = plug ? law_vs(x) * exp(0.02 * nrand()) : 2.5 - x;
    s.h_c = plug ? law_hc(x) * exp(0.02 * nrand()) : 0;
    if (plug) {
        s.ys = 1.31 * x / (t - 0.44);
        s.yt = 1.31 * x + 0.44 * s.ys + 0.05 * nrand();
    }
    s.sub = theta == 29;
    return add_job(db, &s);
}

/* a ramp job on tau = 0.07 Nc + mu sigma, with a tail for the thin piles (H = 4, 6) */
static void add_ramp(struct db *db, double Nc, double kn, double Q, double H, int replica, int started)
{
    double mu = Nc == 0 ? 0.38 : 0.48, sigma = 0.55 * H, tau = 0.07 * Nc + mu * sigma;
    tau *= H == 4 ? 1.25 : H == 6 ? 1.12 : 1.0;
    tau *= 1.0 + 0.005 * nrand();
    struct jspec s = {"ramp", "hooke_jkr", Nc,      kn,  Q,   NAN, H,   replica,
                      NAN,    NAN,         NAN,     NAN, NAN, NAN, NAN, atan(tau / sigma) * 180 / M_PI,
                      sigma,  tau,         started, 0};
    add_job(db, &s);
}

/* a profile with known local rheology: zb = 2.02, zs = 22.02, yield at 14; nodes at 0.05 + 0.1 i */
#define NZ 300
static void make_profile(double x, double z[NZ], double q[8][NZ])
{
    const double zb = 2.02, zs = 22.02, zy = 14;
    for (int i = 0; i < NZ; i++) {
        double zz = 0.05 + 0.1 * i, I = 0, sig, C, phi;
        if (zz >= zb && zz < zy) I = 0.2 * (1 - (zz - zb) / (zy - zb));
        sig = zz <= zs ? 0.55 * (zs - zz) + 0.05 : 0.05;
        C = x / sig;
        if (zz < zb)
            phi = 0.6;
        else if (zz <= zs)
            phi = 0.6 - 0.2 * I - 0.008 * C;
        else
            phi = fmax(0.0, 0.6 * (1 - (zz - zs)));
        double mu = 0.44 + 1.31 * C + 0.5 * I;
        z[i] = zz;
        q[0][i] = zz < zb ? 0 : 0.5 * (zz - zb); /* v_x */
        q[1][i] = phi;
        q[2][i] = zz < zy ? 0.5 : 0; /* gamma_dot */
        q[3][i] = I;
        q[4][i] = C;
        q[5][i] = mu;
        q[6][i] = sig;
        q[7][i] = mu * sig;
    }
}
static const char *const pq[8] = {"v_x", "phi", "gamma_dot", "I", "C_eff", "mu", "sigma_zz", "tau_xz"};

/* one quantity's profile into job_profiles: n nodes of (z, value) */
static void insert_profile(long long id, const char *quantity, const double *z, const double *value, int n)
{
    for (int i = 0; i < n; i++) {
        sqlite3_reset(ins_prof);
        sqlite3_bind_int64(ins_prof, 1, id);
        sqlite3_bind_text(ins_prof, 2, quantity, -1, SQLITE_STATIC);
        sqlite3_bind_int(ins_prof, 3, i);
        sqlite3_bind_double(ins_prof, 4, z[i]);
        sqlite3_bind_double(ins_prof, 5, value[i]);
        sqlite3_step(ins_prof);
    }
}

static void add_db_profile(long long id, double x)
{
    double z[NZ], q[8][NZ];
    make_profile(x, z, q);
    for (int k = 0; k < 8; k++) insert_profile(id, pq[k], z, q[k], NZ);
}

static uint64_t fnv(const double *v, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    const unsigned char *p = (const unsigned char *)v;
    for (size_t i = 0; i < n * 8; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static void h5_str_attr(hid_t o, const char *name, const char *v)
{
    hid_t t = H5Tcopy(H5T_C_S1), s = H5Screate(H5S_SCALAR);
    H5Tset_size(t, strlen(v) + 1);
    hid_t a = H5Acreate2(o, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, v);
    H5Aclose(a);
    H5Sclose(s);
    H5Tclose(t);
}

static void h5_num_attr(hid_t o, const char *name, hid_t ft, hid_t mt, const void *v)
{
    hid_t s = H5Screate(H5S_SCALAR), a = H5Acreate2(o, name, ft, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, mt, v);
    H5Aclose(a);
    H5Sclose(s);
}

/* RUN_DIR/result.h5 of job number job_no as schema/result-h5.md lays it out (only what the analysis reads): z
 * and nq profiles of n nodes named names[]; bad_checksum >= 0: that profile's checksum is wrong */
static void write_profiles_h5(int job_no, const double *z, const double *q, int nq, int n,
                              const char *const *names, int bad_checksum)
{
    char *dir = xasprintf("%s/runs/%d", tmp, job_no), *path = xasprintf("%s/result.h5", dir);
    mkdir_p(dir);
    hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    h5_str_attr(f, "layout", "cohesim-result");
    long long one = 1;
    h5_num_attr(f, "layout_version", H5T_STD_I64LE, H5T_NATIVE_LLONG, &one);
    hid_t g = H5Gcreate2(f, "/profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t dims[1] = {(hsize_t)n};
    for (int k = -1; k < nq; k++) {
        const double *v = k < 0 ? z : q + (size_t)k * (size_t)n;
        hid_t s = H5Screate_simple(1, dims, NULL);
        hid_t d = H5Dcreate2(g, k < 0 ? "z" : names[k], H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
        uint64_t sum = fnv(v, (size_t)n) ^ (uint64_t)(bad_checksum >= 0 && k == bad_checksum);
        h5_num_attr(d, "fnv1a64", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
        H5Dclose(d);
        H5Sclose(s);
    }
    H5Gclose(g);
    h5_num_attr(f, "complete", H5T_STD_I64LE, H5T_NATIVE_LLONG, &one);
    H5Fclose(f);
    free(dir);
    free(path);
}

/* an incline's result.h5 with the profiles of make_profile(x); corrupt: a wrong checksum on one of them */
static void write_result_h5(int job_no, double x, int corrupt)
{
    double z[NZ], q[8][NZ];
    make_profile(x, z, q);
    write_profiles_h5(job_no, z, &q[0][0], 8, NZ, pq, corrupt ? 5 : -1);
}

static void prepare(struct db *db)
{
    sqlite3 *h = db_sql(db);
    exec_ok(db, "INSERT INTO campaigns(id, name, created_at) VALUES (1, 'main', 0), (2, 'sub', 0)");
    sqlite3_prepare_v2(
        h,
        "INSERT INTO jobs(hash, scene, replica, params, model, Nc, kn, Q, theta, H, Nc_eff, state, "
        "run_dir, created_at, state_changed_at) VALUES (?1, ?2, ?3, '{}', ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
        "'done', ?11, 0, 0)",
        -1, &ins_job, NULL);
    sqlite3_prepare_v2(
        h,
        "INSERT INTO results(job_id, ingested_at, scene, model, v_s, h_c, yield_sigma, yield_tau, "
        "steady, arrested, theta_start, base_sigma, base_tau, wall_s, sim_time, steps) "
        "VALUES (?1, 0, ?2, 'hooke_jkr', ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, 12.5, 1000, 100000)",
        -1, &ins_res, NULL);
    sqlite3_prepare_v2(h, "INSERT INTO result_scalars(job_id, key, value) VALUES (?, ?, ?)", -1, &ins_sc,
                       NULL);
    sqlite3_prepare_v2(h, "INSERT INTO campaign_jobs(campaign_id, job_id, position) VALUES (?, ?, ?)", -1,
                       &ins_cj, NULL);
    sqlite3_prepare_v2(h, "INSERT INTO job_profiles(job_id, quantity, i, z, value) VALUES (?, ?, ?, ?, ?)",
                       -1, &ins_prof, NULL);
}

static void finish_prepare(void)
{
    sqlite3_finalize(ins_job);
    sqlite3_finalize(ins_res);
    sqlite3_finalize(ins_sc);
    sqlite3_finalize(ins_cj);
    sqlite3_finalize(ins_prof);
    ins_job = ins_res = ins_sc = ins_cj = ins_prof = NULL;
}

/* the dynamic materials: (Nc, kn, Q), each at 26..33 deg, two replicas */
#define NDYN 6
static const double dynmat[NDYN][3] = {{100, 2e5, 8.7}, {200, 2e6, 8.7}, {200, 2e6, 0.94},
                                       {150, 2e5, 8.7}, {300, 2e6, 2.5}, {100, 2e5, 2.5}};
static long long job_h5, job_bad_h5, job_no_h5, job_not_steady, job_arrested, job_no_plug, job_db_prof;

/* Two steady plug-flow replicas of (Nc, 2e5, 8.7) at 29 deg, on the law's v^s and h_c, with the yield
 * points (ys0, yt0) and (ys1, yt1): a locus of two points. */
static void add_two_point_locus(struct db *db, double Nc, double ys0, double yt0, double ys1, double yt1)
{
    struct jspec v = {"incline", "hooke_jkr", Nc, 2e5, 8.7, 29,  20,  0,   0.5, 6,
                      ys0,       yt0,         1,  0,   1,   NAN, NAN, NAN, NAN, 0};
    double x = fit_nc_eff_ab(Nc, 2e5, 8.7, 0.5, 0.25);
    v.v_s = law_vs(x);
    v.h_c = law_hc(x);
    add_job(db, &v);
    v.replica = 1;
    v.ys = ys1;
    v.yt = yt1;
    add_job(db, &v);
}

static void fill(struct db *db)
{
    prepare(db);
    exec_ok(db, "BEGIN");
    rng_state = 6;
    for (int m = 0; m < NDYN; m++)
        for (int th = 26; th <= 33; th++)
            for (int rep = 0; rep < 2; rep++) {
                long long id = add_incline(db, dynmat[m][0], dynmat[m][1], dynmat[m][2], th, rep);
                if (rep) continue;
                if (th != 29) {
                    if (m == 0 && th == 30) job_bad_h5 = id;
                    if (m == 0 && th == 31) job_no_h5 = id;
                    continue;
                }
                double x = fit_nc_eff_ab(dynmat[m][0], dynmat[m][1], dynmat[m][2], 0.5, 0.25);
                if (x > 3) continue;
                if (m == 2) {
                    job_h5 = id;
                    write_result_h5(njobs, x, 0);
                } else {
                    add_db_profile(id, x);
                    if (m == 0) job_db_prof = id;
                }
            }
    write_result_h5((int)job_bad_h5, 1.302, 1);
    /* material 0 at 30 deg, three jobs that must be left out */
    struct jspec s = {"incline", "hooke_jkr", 100, 2e5, 8.7, 30,  20,  10,  1.0, 5.0,
                      20,        10,          0,   0,   1,   NAN, NAN, NAN, NAN, 0};
    job_not_steady = add_job(db, &s);
    s.replica = 11;
    s.steady = 1;
    s.arrested = 1;
    job_arrested = add_job(db, &s);
    s.replica = 12;
    s.arrested = 0;
    s.has_plug = 0;
    s.h_c = 0;
    job_no_plug = add_job(db, &s);
    /* the collapse design at 29 deg (one job per material: "not enough data" loci) */
    const double Nc[3] = {100, 200, 300}, kn[3] = {2e5, 2e6, 2e7}, Q[3] = {0.94, 2.5, 8.7};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 3; c++) {
                int dup = 0;
                for (int m = 0; m < NDYN; m++)
                    dup |= dynmat[m][0] == Nc[a] && dynmat[m][1] == kn[b] && dynmat[m][2] == Q[c];
                if (dup) continue;
                long long id = add_incline(db, Nc[a], kn[b], Q[c], 29, 0);
                double x = fit_nc_eff_ab(Nc[a], kn[b], Q[c], 0.5, 0.25);
                if (x > 0.6 && x <= 3) add_db_profile(id, x);
            }
    /* below the plug threshold: cohesionless and weakly cohesive */
    add_incline(db, 0, 2e5, 8.7, 29, 0);
    add_incline(db, 0, 2e5, 8.7, 24, 0);
    add_incline(db, 50, 2e5, 8.7, 29, 0);
    /* a vertical locus: two replicas with the same yield sigma */
    add_two_point_locus(db, 120, 20, 10, 20, 11);
    /* a two-point locus far from the law (mu_s_dyn 0.1, tau_c_dyn 2 for Nc_eff 5.1): the comparison and
       the tau_c_dyn scaling must leave it out (a line through two points has no error estimate) */
    add_two_point_locus(db, 250, 5, 2.5, 6, 2.6);
    /* static loci */
    const double rmat[10][3] = {{0, 2e5, 8.7},   {0, 2e6, 8.7},    {50, 2e5, 8.7},  {50, 2e6, 8.7},
                                {100, 2e5, 8.7}, {100, 2e6, 0.94}, {150, 2e5, 8.7}, {150, 2e7, 8.7},
                                {200, 2e6, 2.5}, {200, 2e5, 8.7}};
    const double Hs[9] = {4, 6, 10, 15, 20, 25, 30, 35, 40};
    for (int m = 0; m < 10; m++)
        for (int k = 0; k < 9; k++)
            add_ramp(db, rmat[m][0], rmat[m][1], rmat[m][2], Hs[k], 0, 1);
    add_ramp(db, 50, 2e5, 8.7, 30, 1, 0); /* the flow never started */
    exec_ok(db, "COMMIT");
    finish_prepare();
}

/* every REAL value of the analysis tables is finite (SQLite stores NaN as NULL; Inf would survive) */
static long long count_nonfinite(struct db *db)
{
    const char *tables[] = {"job_analysis",    "locus_points",  "material_fits",   "static_fits",
                            "scaling_fits",    "plug_onset",    "exponent_search", "exponent_surface",
                            "profile_samples", "rheology_bins", "rheology_cbins",  "paper_comparison",
                            "pile_samples",    "pile_collapse"};
    long long bad = 0;
    for (size_t t = 0; t < sizeof tables / sizeof *tables; t++) {
        char *sql = xasprintf("SELECT * FROM %s", tables[t]);
        sqlite3_stmt *st = NULL;
        sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL);
        while (st && sqlite3_step(st) == SQLITE_ROW)
            for (int c = 0; c < sqlite3_column_count(st); c++)
                if (sqlite3_column_type(st, c) == SQLITE_FLOAT && !isfinite(sqlite3_column_double(st, c)))
                    bad++;
        sqlite3_finalize(st);
        free(sql);
    }
    return bad;
}

/* the whole content of the analysis tables as text (for idempotency) */
static char *dump(struct db *db)
{
    const char *tables[] = {"job_analysis",    "locus_points",  "material_fits",   "static_fits",
                            "scaling_fits",    "plug_onset",    "exponent_search", "exponent_surface",
                            "profile_samples", "rheology_bins", "rheology_cbins",  "paper_comparison",
                            "pile_samples",    "pile_collapse"};
    struct sbuf b = {0};
    for (size_t t = 0; t < sizeof tables / sizeof *tables; t++) {
        char *sql = xasprintf("SELECT * FROM %s ORDER BY 1, 2, 3, 4", tables[t]);
        sqlite3_stmt *st = NULL;
        sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL);
        while (st && sqlite3_step(st) == SQLITE_ROW) {
            for (int c = 0; c < sqlite3_column_count(st); c++) {
                const unsigned char *v = sqlite3_column_text(st, c);
                sbuf_addf(&b, "%s|", v ? (const char *)v : "NULL");
            }
            sbuf_addc(&b, '\n');
        }
        sqlite3_finalize(st);
        free(sql);
    }
    return sbuf_take(&b);
}

/* rheology_trends against the known profiles: d mu/d C_eff = 1.31 and d phi/d C_eff = -0.008 at fixed I in
 * every band with slopes */
static void check_trend_slopes(struct db *db)
{
    const char *w = "FROM rheology_trends WHERE model = 'hooke_jkr' AND status = 'ok'";
    double dmu = qd(db, "SELECT max(abs(dmu_dC_eff - 1.31)) %s", w);
    double dphi = qd(db, "SELECT max(abs(dphi_dC_eff + 0.008)) %s", w);
    CHECK(dmu < 0.02, "the known d mu/d C_eff = 1.31 at fixed I in every band (worst off by %g)", dmu);
    CHECK(dphi < 0.002, "the known d phi/d C_eff = -0.008 at fixed I in every band (worst off by %g)", dphi);
}

static void test_full(void)
{
    char *path = xasprintf("%s/camp.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "open: %s", cause ? cause : "");
    if (!db) return;
    fill(db);
    struct aggregate_counts cn;
    memset(&cn, 0, sizeof cn);
    CHECK(aggregate_run(db, NULL, &cn, &cause) == 0, "aggregate: %s", cause ? cause : "");
    printf("aggregate: %zu jobs, %zu materials (%zu dyn ok, %zu stat ok), %zu profiles (%zu missing), %zu "
           "samples, "
           "%zu bins, %zu searches\n",
           cn.n_jobs, cn.n_materials, cn.n_dyn_ok, cn.n_stat_ok, cn.n_profiles, cn.n_profiles_missing,
           cn.n_samples, cn.n_bins, cn.n_searches);
    CHECK(cn.n_jobs == (size_t)njobs, "every done job analysed (%zu of %d)", cn.n_jobs, njobs);
    CHECK(cn.n_dyn_ok == NDYN, "the dynamic fits ok (%zu)", cn.n_dyn_ok);

    /* dynamic loci: the known line within the stated errors (4 se: t with 14 dof exceeds 4 with p = 0.0013)
     */
    for (int m = 0; m < NDYN; m++) {
        const char *where = "model = 'hooke_jkr' AND Nc = %g AND kn = %g AND Q = %g";
        char *w = xasprintf(where, dynmat[m][0], dynmat[m][1], dynmat[m][2]);
        double x = fit_nc_eff_ab(dynmat[m][0], dynmat[m][1], dynmat[m][2], 0.5, 0.25);
        double tc = qd(db, "SELECT tau_c_dyn FROM material_fits WHERE %s", w);
        double tce = qd(db, "SELECT tau_c_dyn_se FROM material_fits WHERE %s", w);
        double mu = qd(db, "SELECT mu_s_dyn FROM material_fits WHERE %s", w);
        double mue = qd(db, "SELECT mu_s_dyn_se FROM material_fits WHERE %s", w);
        double n = qd(db, "SELECT n_dyn FROM material_fits WHERE %s", w);
        printf("material %d: tau_c_dyn %.4f +- %.4f (true %.4f), mu_s_dyn %.4f +- %.4f (0.44), n %g\n", m, tc,
               tce, 1.31 * x, mu, mue, n);
        CHECK(fabs(tc - 1.31 * x) <= 4 * tce, "material %d: tau_c_dyn %g +- %g, true %g", m, tc, tce,
              1.31 * x);
        CHECK(fabs(mu - 0.44) <= 4 * mue, "material %d: mu_s_dyn %g +- %g", m, mu, mue);
        CHECK(n == 16, "material %d: n_dyn %g", m, n);
        CHECK_REL(qd(db, "SELECT Nc_eff FROM material_fits WHERE %s", w), x, 1e-12, "material Nc_eff");
        free(w);
    }
    char *s;
    CHECK(qd(db, "SELECT n_dyn_excluded FROM material_fits WHERE Nc = 100 AND kn = 2e5 AND Q = 8.7") == 3,
          "three jobs of material 0 excluded");
    s = qs(db, "SELECT reason FROM locus_points WHERE job_id = %lld", job_not_steady);
    CHECK(!strcmp(s, "not_steady"), "reason %s", s);
    free(s);
    s = qs(db, "SELECT reason FROM locus_points WHERE job_id = %lld", job_arrested);
    CHECK(!strcmp(s, "arrested"), "reason %s", s);
    free(s);
    s = qs(db, "SELECT reason FROM locus_points WHERE job_id = %lld", job_no_plug);
    CHECK(!strcmp(s, "no_plug"), "reason %s", s);
    free(s);
    s = qs(db, "SELECT note_dyn FROM material_fits WHERE Nc = 100 AND kn = 2e5 AND Q = 8.7");
    CHECK(strstr(s, "1 not_steady") && strstr(s, "1 arrested") && strstr(s, "1 no_plug"), "note: %s", s);
    free(s);
    /* degenerate materials: a clear row, never NaN */
    s = qs(db, "SELECT status_dyn || ' ' || quote(tau_c_dyn) || ' ' || note_dyn FROM material_fits "
               "WHERE Nc = 300 AND kn = 2e5 AND Q = 8.7");
    CHECK(starts(s, "not_enough_data NULL not enough data: 1 usable"), "one-point material: %s", s);
    free(s);
    s = qs(db, "SELECT status_dyn || ' ' || quote(mu_s_dyn) FROM material_fits WHERE Nc = 120");
    CHECK(!strcmp(s, "x_does_not_vary NULL"), "vertical locus: %s", s);
    free(s);
    s = qs(db, "SELECT status_dyn || ' ' || n_dyn || ' ' || n_dyn_excluded FROM material_fits WHERE Nc = 0");
    CHECK(!strcmp(s, "not_enough_data 0 2"), "cohesionless: %s", s);
    free(s);

    /* across materials: tau_c_dyn = 1.31 Nc_eff */
    double k = qd(
        db, "SELECT slope FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff' AND form = 'proportional'");
    double ke = qd(db, "SELECT slope_se FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff' AND "
                       "form = 'proportional'");
    printf("tau_c_dyn = (%.4f +- %.4f) Nc_eff\n", k, ke);
    CHECK(fabs(k - 1.31) <= 4 * ke && ke > 0, "tau_c_dyn slope %g +- %g", k, ke);
    CHECK(qd(db, "SELECT n FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff' AND form = 'affine'") ==
              NDYN,
          "only the fitted materials");

    /* static loci, pooled per Nc: the thick-pile part */
    const double Ncs[5] = {0, 50, 100, 150, 200};
    for (int m = 0; m < 5; m++) {
        double tc = qd(db, "SELECT tau_c_stat FROM static_fits WHERE Nc = %g", Ncs[m]);
        double tce = qd(db, "SELECT tau_c_stat_se FROM static_fits WHERE Nc = %g", Ncs[m]);
        double mu = qd(db, "SELECT mu_s_stat FROM static_fits WHERE Nc = %g", Ncs[m]);
        double mue = qd(db, "SELECT mu_s_stat_se FROM static_fits WHERE Nc = %g", Ncs[m]);
        double nu = qd(db, "SELECT n_stat FROM static_fits WHERE Nc = %g", Ncs[m]);
        double want_mu = Ncs[m] == 0 ? 0.38 : 0.48;
        printf("static Nc %g: tau_c %.4f +- %.4f (%.2f), mu %.4f +- %.4f (%.2f), %g points\n", Ncs[m], tc,
               tce, 0.07 * Ncs[m], mu, mue, want_mu, nu);
        CHECK(fabs(tc - 0.07 * Ncs[m]) <= 4 * tce, "static Nc %g: tau_c %g +- %g", Ncs[m], tc, tce);
        CHECK(fabs(mu - want_mu) <= 4 * mue, "static Nc %g: mu %g +- %g", Ncs[m], mu, mue);
        CHECK(nu == 14, "static Nc %g: the 14 thick-pile points (%g)", Ncs[m], nu);
        CHECK(qd(db,
                 "SELECT count(*) FROM locus_points WHERE kind = 'stat' AND Nc = %g AND H <= 6 AND "
                 "reason_pooled = 'thin_pile_tail'",
                 Ncs[m]) == 4,
              "static Nc %g: the four thin piles are the tail", Ncs[m]);
        CHECK(qd(db,
                 "SELECT count(*) FROM material_fits WHERE Nc = %g AND status_stat = 'ok' AND "
                 "abs(mu_s_stat - %g) <= 4 * mu_s_stat_se",
                 Ncs[m], want_mu) == 2,
              "static Nc %g: both per-material fits agree", Ncs[m]);
    }
    s = qs(db,
           "SELECT reason FROM locus_points WHERE kind = 'stat' AND Nc = 50 AND H = 30 AND tau IS NOT NULL "
           "AND used = 0");
    CHECK(!strcmp(s, "flow_did_not_start"), "ramp that never flowed: %s", s);
    free(s);
    k = qd(db, "SELECT slope FROM scaling_fits WHERE relation = 'tau_c_stat~Nc' AND form = 'proportional'");
    ke = qd(db,
            "SELECT slope_se FROM scaling_fits WHERE relation = 'tau_c_stat~Nc' AND form = 'proportional'");
    printf("tau_c_stat = (%.5f +- %.5f) Nc\n", k, ke);
    CHECK(fabs(k - 0.07) <= 4 * ke, "tau_c_stat slope %g +- %g", k, ke);

    /* exponent search and plug onset at 29 deg */
    double a = qd(db, "SELECT a FROM exponent_search WHERE theta = 29");
    double b = qd(db, "SELECT b FROM exponent_search WHERE theta = 29");
    double nsrch = qd(db, "SELECT n FROM exponent_search WHERE theta = 29");
    printf("exponents: a %.3f b %.3f over %g jobs; region a [%g, %g] b [%g, %g]\n", a, b, nsrch,
           qd(db, "SELECT a_lo FROM exponent_search WHERE theta = 29"),
           qd(db, "SELECT a_hi FROM exponent_search WHERE theta = 29"),
           qd(db, "SELECT b_lo FROM exponent_search WHERE theta = 29"),
           qd(db, "SELECT b_hi FROM exponent_search WHERE theta = 29"));
    CHECK(fabs(a - 0.5) <= 0.025 + 1e-9 && fabs(b - 0.25) <= 0.05 + 1e-9, "best (a, b) = (%g, %g)", a, b);
    CHECK(qd(db, "SELECT paper_in_region FROM exponent_search WHERE theta = 29") == 1, "truth in the region");
    CHECK(qd(db, "SELECT count(*) FROM exponent_surface WHERE theta = 29") == 41 * 41,
          "whole surface stored");
    CHECK(qd(db, "SELECT count(*) FROM exponent_surface WHERE theta = 29 AND r2_sum > "
                 "(SELECT r2_sum FROM exponent_search WHERE theta = 29)") == 0,
          "the best cell is the maximum of the stored surface");
    CHECK(qd(db, "SELECT count(*) FROM job_analysis WHERE theta = 29 AND plug_flow = 1") == nsrch,
          "search over the plug-flow jobs");
    s = qs(db, "SELECT status FROM exponent_search WHERE theta = 24");
    CHECK(!strcmp(s, "not_enough_data"), "no plug at 24 deg: %s", s);
    free(s);
    double lo = qd(db, "SELECT nc_eff_max_no_plug FROM plug_onset WHERE theta = 29");
    double hi = qd(db, "SELECT nc_eff_min_plug FROM plug_onset WHERE theta = 29");
    s = qs(db, "SELECT status FROM plug_onset WHERE theta = 29");
    CHECK(lo < 0.6 && hi > 0.6 && !strcmp(s, "ok"), "onset bracket [%g, %g] around 0.6 (%s)", lo, hi, s);
    free(s);
    s = qs(db, "SELECT status FROM plug_onset WHERE theta = 24");
    CHECK(!strcmp(s, "no_plug_jobs"), "onset at 24 deg: %s", s);
    free(s);

    /* profiles and the rheology selection */
    s = qs(db, "SELECT profile_source FROM job_analysis WHERE job_id = %lld", job_h5);
    CHECK(!strcmp(s, "result.h5"), "profile of job %lld from %s", job_h5, s);
    free(s);
    s = qs(db, "SELECT profile_source FROM job_analysis WHERE job_id = %lld", job_db_prof);
    CHECK(!strcmp(s, "job_profiles"), "profile from %s", s);
    free(s);
    s = qs(db, "SELECT profile_note FROM job_analysis WHERE job_id = %lld", job_bad_h5);
    CHECK(strstr(s, "checksum"), "corrupt result.h5: %s", s);
    free(s);
    s = qs(db, "SELECT profile_note FROM job_analysis WHERE job_id = %lld", job_no_h5);
    CHECK(strstr(s, "result.h5") && strstr(s, "No such file"), "missing result.h5: %s", s);
    free(s);
    for (int pass = 0; pass < 2; pass++) {
        long long id = pass ? job_h5 : job_db_prof;
        CHECK(qd(db, "SELECT rheology_samples FROM job_analysis WHERE job_id = %lld", id) == 5,
              "5 samples used");
        CHECK(qd(db, "SELECT count(*) FROM profile_samples WHERE job_id = %lld AND reason = 'edge'", id) ==
                  12,
              "6 + 6 edge samples");
        CHECK(qd(db, "SELECT count(*) FROM profile_samples WHERE job_id = %lld AND reason = 'I_below_min'",
                 id) == 3,
              "3 plug samples below I_min");
        CHECK(qd(db,
                 "SELECT count(*) FROM profile_samples WHERE job_id = %lld AND reason = 'between_samples'",
                 id) == 180,
              "180 nodes between the 1-d samples");
        CHECK(qd(db, "SELECT min(z) FROM profile_samples WHERE job_id = %lld AND used = 1", id) == 8.55 &&
                  qd(db, "SELECT max(z) FROM profile_samples WHERE job_id = %lld AND used = 1", id) == 12.55,
              "used samples span z 8.55..12.55");
    }
    /* the yield criterion: gamma_dot is 0.5 below z = 14 and 0 above (nodes 13.95, 14.05), so with threshold
     * f of the maximum the yield point interpolates to z_y = 14.05 - 0.1 f;
     * sigma_zz = 0.55 (22.02 - z) + 0.05 */
    for (int pass = 0; pass < 2; pass++) {
        long long id = pass ? job_h5 : job_db_prof;
        const double fr[] = {0.02, 0.05, 0.1, 0.2};
        for (int c = 0; c < 4; c++) {
            const char *w = "FROM yield_criterion_jobs WHERE job_id = %lld AND plug_frac = %g";
            char *sql = xasprintf("SELECT yield_z %s", w), *sq2 = xasprintf("SELECT yield_sigma %s", w);
            double zy = qd(db, sql, id, fr[c]), sy = qd(db, sq2, id, fr[c]);
            CHECK(fabs(zy - (14.05 - 0.1 * fr[c])) < 1e-9 && fabs(sy - (0.55 * (22.02 - zy) + 0.05)) < 1e-9,
                  "job %lld, plug_frac %g: yield point %.12g (want %.12g), sigma %.12g", id, fr[c], zy,
                  14.05 - 0.1 * fr[c], sy);
            free(sql);
            free(sq2);
        }
    }
    const double n_crit = qd(db, "SELECT count(DISTINCT job_id) FROM job_results WHERE scene = 'incline' AND "
                                 "steady = 1 AND coalesce(arrested, 0) = 0");
    const double n_yc = qd(db, "SELECT count(*) FROM yield_criterion_jobs");
    CHECK(n_yc == 4 * n_crit && n_crit > 0,
          "every steady, flowing incline job measured at the 4 thresholds (%g jobs, %g rows)", n_crit, n_yc);
    CHECK(qd(db, "SELECT count(*) FROM yield_criterion_jobs WHERE status = 'no profile' AND yield_z IS NULL") >
              0,
          "jobs without a profile are left out, with the reason");
    CHECK(qd(db, "SELECT count(*) FROM yield_criterion_fits WHERE model = 'hooke_jkr'") == 4,
          "one criterion row per threshold");
    CHECK(qd(db, "SELECT sum(n) FROM rheology_bins") == (double)cn.n_samples && cn.n_samples > 50,
          "every used sample is in one bin (%zu)", cn.n_samples);
    CHECK(qd(db, "SELECT max(abs(mu_mean - (0.44 + 1.31 * C_eff_mean + 0.5 * I_mean))) FROM rheology_bins") <
              1e-9,
          "bin means follow the known mu(I, C)");
    CHECK(qd(db, "SELECT max(abs(phi_mean - (0.6 - 0.2 * I_mean - 0.008 * C_eff_mean))) FROM rheology_bins") <
              1e-9,
          "bin means follow the known phi(I, C)");
    CHECK(qd(db,
             "SELECT count(*) FROM rheology_bins WHERE I_mean < i_lo OR I_mean >= i_hi OR C_eff_mean < c_lo "
             "OR C_eff_mean >= c_hi") == 0,
          "bin means inside their bins");
    CHECK(qd(db, "SELECT min(i_hi - i_lo) FROM rheology_bins") > 0.0099 &&
              qd(db, "SELECT max(c_hi - c_lo) FROM rheology_bins") < 0.0201,
          "bin widths 0.01 in I, 0.02 in C_eff");
    double m0 = qd(db, "SELECT intercept FROM scaling_fits WHERE relation = 'mu0~C_eff'");
    double m1 = qd(db, "SELECT slope FROM scaling_fits WHERE relation = 'mu0~C_eff'");
    printf("mu(0, C) = %.4f + %.4f C (from %g C bins)\n", m0, m1,
           qd(db, "SELECT n FROM scaling_fits WHERE relation = 'mu0~C_eff'"));
    CHECK(fabs(m0 - 0.44) < 0.02 && fabs(m1 - 1.31) < 0.1, "quasi-static limit recovered: %g + %g C", m0, m1);
    /* the quasi-static I range: the row of the default 0.1 is the scaling fit itself; the known mu is linear
     * in I, so every range recovers the same limit */
    const char *qs01 = "FROM rheology_qs_sensitivity WHERE model = 'hooke_jkr' AND i_qs_max = 0.1";
    CHECK(m0 == qd(db, "SELECT mu0 %s", qs01) && m1 == qd(db, "SELECT dmu0_dC_eff %s", qs01),
          "rheology_qs_sensitivity at i_qs_max 0.1 is scaling_fits' mu0~C_eff");
    CHECK(qd(db, "SELECT count(*) FROM rheology_qs_sensitivity WHERE model = 'hooke_jkr' AND status = 'ok' "
                 "AND abs(mu0 - 0.44) < 0.02 AND abs(dmu0_dC_eff - 1.31) < 0.1") == 4,
          "every quasi-static range recovers mu0 = 0.44 + 1.31 C_eff");

    /* trends in C_eff at fixed I: I falls and C_eff rises with height in every profile, so a line through a
     * band would mix mu's 0.5 I into its slope in C_eff; the intercept per I bin keeps it out */
    /* trends in C_eff at fixed I: I falls and C_eff rises with height in every profile, so a line through a
     * band would mix mu's 0.5 I into its slope in C_eff; the intercept per I bin keeps it out. The known
     * profiles reach I = 0.2: with the default bands of 0.1 only the first has slopes (the merge test then
     * has no second band: a separate aggregation below uses bands of 0.05) */
    CHECK(qd(db, "SELECT count(*) FROM rheology_trends WHERE model = 'hooke_jkr' AND status = 'ok'") == 1 &&
              qd(db, "SELECT count(*) FROM rheology_trends WHERE model = 'hooke_jkr'") == 4,
          "rheology_trends: four bands, the first with slopes");
    check_trend_slopes(db);
    CHECK(qd(db, "SELECT count(*) FROM rheology_trends WHERE status = 'ok' AND (n_bins < n_ibins + 6 OR "
                 "dmu_dC_eff_se IS NULL)") == 0 &&
              qd(db, "SELECT count(*) FROM rheology_trends WHERE status = 'not_enough_data' AND dmu_dC_eff IS "
                     "NOT NULL") == 0,
          "a band with slopes has 5 residual degrees of freedom and errors; one without has no slope");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'dmu/dC_eff(small I)' AND model = "
                 "'hooke_jkr'") == 1,
          "E8 trend: mu rises with C_eff at small I");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'dphi/dC_eff(small I)' AND model = "
                 "'hooke_jkr'") == 1,
          "E8 trend: phi falls with C_eff at small I");
    CHECK(qd(db, "SELECT count(*) FROM paper_comparison WHERE quantity = 'mu_curves_merge' AND model = 'hooke_jkr' "
                 "AND value IS NULL AND within IS NULL") == 1,
          "E8 trend: one band with slopes, no merge measured");

    /* the paper comparison */
    s = qs(db, "SELECT status_dyn || ' ' || n_dyn || ' ' || printf('%%.3f', mu_s_dyn) FROM material_fits "
               "WHERE Nc = 250");
    CHECK(!strcmp(s, "exact_no_errors 2 0.100"), "the two-point locus: %s", s);
    free(s);
    CHECK_REL(qd(db, "SELECT value FROM paper_comparison WHERE quantity = 'mu_s_dyn'"),
              qd(db, "SELECT sum(mu_s_dyn / (mu_s_dyn_se * mu_s_dyn_se)) / sum(1 / (mu_s_dyn_se * mu_s_dyn_se)) "
                     "FROM material_fits WHERE status_dyn = 'ok'"),
              1e-12, "mu_s_dyn: the 1/se^2-weighted mean of the loci with errors");
    CHECK(qd(db, "SELECT n FROM paper_comparison WHERE quantity = 'mu_s_dyn'") == NDYN, "n: the loci with errors");
    s = qs(db, "SELECT note FROM paper_comparison WHERE quantity = 'mu_s_dyn'");
    CHECK(strstr(s, "1 two-point locus(es) left out"), "note: %s", s);
    free(s);
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'mu_s_dyn'") == 1, "mu_s_dyn within");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'tau_c_dyn/Nc_eff'") == 1,
          "slope within");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'tau_c_stat/Nc'") == 1, "0.07 within");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'mu_s_stat(Nc=0)'") == 1,
          "0.38 within");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'mu_s_stat(Nc>0)'") == 1,
          "0.48 within");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'plug_onset_Nc_eff'") == 1,
          "onset within");
    CHECK(count_nonfinite(db) == 0, "no NaN or Inf stored");
    CHECK(qd(db, "SELECT count(*) FROM analysis_exclusions WHERE kind = 'dyn'") >= 3, "exclusions view");
    CHECK(qd(db, "SELECT count(*) FROM dyn_locus WHERE used = 1 AND abs(tau - tau_fit) > 0.3") == 0,
          "dyn_locus view carries the fit");

    /* idempotent: a second run gives the same rows, and one more provenance row */
    char *d1 = dump(db);
    CHECK(aggregate_run(db, NULL, NULL, &cause) == 0, "second aggregate: %s", cause ? cause : "");
    char *d2 = dump(db);
    CHECK(!strcmp(d1, d2), "second run identical (%zu bytes)", strlen(d1));
    CHECK(qd(db, "SELECT count(*) FROM analysis_runs") == 2, "two provenance rows");
    free(d1);
    free(d2);

    /* the report */
    char *out = xasprintf("%s/report", tmp), *why = NULL;
    FILE *devnull = fopen("/dev/null", "w");
    CHECK(aggregate_report(db, out, devnull, &cause) == 0, "report: %s", cause ? cause : "");
    fclose(devnull);
    char *md = xasprintf("%s/report.md", out), *text = NULL;
    size_t len = 0;
    CHECK(read_file(md, &text, &len) == 0 && len > 500, "report.md written (%zu bytes)", len);
    if (text) {
        CHECK(strstr(text, "1.31") && strstr(text, "0.07") && strstr(text, "0.44") && strstr(text, "0.6"),
              "report puts the paper's numbers beside ours");
        CHECK(strstr(text, "tau_c_dyn/Nc_eff"), "report lists the comparison");
    }
    free(text);
    free(md);
    if (plot_available(&why)) {
        const char *pngs[] = {"v_s_vs_Nc_eff.png",
                              "h_c_vs_Nc_eff.png",
                              "yield_loci_dyn.png",
                              "yield_loci_stat.png",
                              "tau_c_dyn_vs_Nc_eff.png",
                              "tau_c_stat_vs_Nc.png",
                              "mu_I.png",
                              "phi_I.png",
                              "velocity_profiles_theta29.png",
                              "exponent_surface_hooke_jkr_theta29.png"};
        for (size_t i = 0; i < sizeof pngs / sizeof *pngs; i++) {
            char *p = xasprintf("%s/%s", out, pngs[i]);
            unsigned char sig[8] = {0};
            FILE *f = fopen(p, "rb");
            size_t got = f ? fread(sig, 1, 8, f) : 0;
            if (f) fclose(f);
            CHECK(got == 8 && sig[0] == 0x89 && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G',
                  "%s is a PNG", pngs[i]);
            free(p);
        }
    } else {
        printf("skipped: report PNGs (%s)\n", why);
    }
    free(why);
    free(out);

    /* trends with bands of 0.05 in I: the known profiles (I up to 0.2) give slopes in several bands, all
     * 1.31, so the mu(I) curves do not merge: the merge is 0 within rounding, and marked only by its sign */
    struct aggregate_opts o;
    aggregate_opts_default(&o);
    o.trend_width = 0.05;
    CHECK(aggregate_run(db, &o, &cn, &cause) == 0, "aggregate with trend_width 0.05: %s", cause ? cause : "");
    CHECK(qd(db, "SELECT count(*) FROM rheology_trends WHERE model = 'hooke_jkr' AND status = 'ok'") >= 2 &&
              fabs(qd(db, "SELECT max(i_lo) FROM rheology_trends") - 0.15) < 1e-12,
          "trend_width 0.05: bands from 0, 0.05, 0.1, 0.15, two or more with slopes (%g)",
          qd(db, "SELECT count(*) FROM rheology_trends WHERE model = 'hooke_jkr' AND status = 'ok'"));
    check_trend_slopes(db);
    CHECK(qd(db, "SELECT count(*) FROM paper_comparison WHERE quantity = 'mu_curves_merge' AND model = 'hooke_jkr' "
                 "AND abs(value) < 0.03 AND se > 0 AND within IS (CASE WHEN abs(value) > 2 * se THEN value > 0 END)") ==
              1,
          "E8 trend: the known mu has one slope in C_eff at every I (merge %g +- %g), marked by its sign",
          qd(db, "SELECT value FROM paper_comparison WHERE quantity = 'mu_curves_merge' AND model = 'hooke_jkr'"),
          qd(db, "SELECT se FROM paper_comparison WHERE quantity = 'mu_curves_merge' AND model = 'hooke_jkr'"));
    char *opts = qs(db, "SELECT options FROM analysis_runs ORDER BY id DESC LIMIT 1");
    CHECK(opts && strstr(opts, "\"trend_width\":0.05") != NULL, "the run's options record trend_width: %s",
          opts ? opts : "(none)");
    free(opts);

    /* campaign filter */
    aggregate_opts_default(&o);
    o.campaign = "sub";
    CHECK(aggregate_run(db, &o, &cn, &cause) == 0, "aggregate --campaign sub: %s", cause ? cause : "");
    CHECK(cn.n_jobs == (size_t)qd(db, "SELECT count(*) FROM campaign_jobs WHERE campaign_id = 2") &&
              cn.n_jobs > 0,
          "campaign filter: %zu jobs", cn.n_jobs);
    o.campaign = "nope";
    free(cause);
    cause = NULL;
    CHECK(aggregate_run(db, &o, &cn, &cause) == -1 && cause && strstr(cause, "no campaign named nope"),
          "unknown campaign refused: %s", cause ? cause : "");
    CHECK(qd(db, "SELECT count(*) FROM analysis_runs") == 4, "a refused run writes nothing");

    /* a locked database: refused with a clear message, the previous analysis kept */
    double before = qd(db, "SELECT count(*) FROM job_analysis");
    sqlite3 *other = NULL;
    sqlite3_open(path, &other);
    sqlite3_exec(other, "BEGIN IMMEDIATE", NULL, NULL, NULL);
    free(cause);
    cause = NULL;
    CHECK(aggregate_run(db, NULL, NULL, &cause) == -1 && cause && strstr(cause, "locked"), "locked: %s",
          cause ? cause : "");
    sqlite3_exec(other, "ROLLBACK", NULL, NULL, NULL);
    sqlite3_close(other);
    CHECK(qd(db, "SELECT count(*) FROM job_analysis") == before, "previous analysis kept");
    db_close(db);
    free(cause);
    free(path);
}

/* ---- poured piles (paper Fig. 6, ACCEPTANCE E9) ----
 * Every settled pile follows one master curve phi = 0.6 - 0.3 C_eff/(1 + C_eff) between base_top 2.02 and
 * z_surface 20.02, with sigma_zz = 0.6 (20.02 - z) + 0.05, except within 3 d of the base and of the surface,
 * where phi is 0.05 lower (the layers that the edge rule must drop). Nodes at 0.05 + 0.1 i. */
#define NZP 260
static const double pzb = 2.02, pzs = 20.02;
static double pile_phi(double ceff)
{
    return 0.6 - 0.3 * ceff / (1 + ceff);
}
static double pile_szz(double z)
{
    return z <= pzs ? 0.6 * (pzs - z) + 0.05 : 0.05;
}
/* q[0] phi, q[1] sigma_zz, q[2] C_eff; phi_off shifts the whole layer */
static void make_pile(double nc_eff, double phi_off, double z[NZP], double q[3][NZP])
{
    for (int i = 0; i < NZP; i++) {
        double zz = 0.05 + 0.1 * i, szz = pile_szz(zz), phi;
        if (zz < pzb)
            phi = 0.6;
        else if (zz <= pzs)
            phi = pile_phi(nc_eff / szz) + phi_off - (zz < pzb + 3 || zz > pzs - 3 ? 0.05 : 0);
        else
            phi = fmax(0.0, 0.6 * (1 - (zz - pzs)));
        z[i] = zz;
        q[0][i] = phi;
        q[1][i] = szz;
        q[2][i] = nc_eff / szz;
    }
}
static const char *const pileq[3] = {"phi", "sigma_zz", "C_eff"};

/* a pile job: settled (1, 0, NaN: not stored), its profile in job_profiles (src 0), in a result.h5 with
 * only z, phi, sigma_zz and C_eff (src 1), or nowhere (src 2) */
static long long add_pile(struct db *db, double Nc, double kn, double settled, double phi_off, int src)
{
    struct jspec s = {"pile", "hooke_jkr", Nc,  kn,  8.7, NAN, 20,  0,   NAN, NAN,
                      NAN,    NAN,         NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0};
    long long id = add_job(db, &s);
    const char *keys[] = {"settled", "z_surface", "base_top"};
    const double vals[] = {settled, pzs, pzb};
    insert_scalars(id, keys, vals, 3);
    double nce = NAN, z[NZP], q[3][NZP];
    nc_eff("hooke_jkr", Nc, kn, 8.7, &nce);
    make_pile(nce, phi_off, z, q);
    if (src == 0) {
        for (int k = 0; k < 3; k++) insert_profile(id, pileq[k], z, q[k], NZP);
    } else if (src == 1) {
        write_profiles_h5(njobs, z, &q[0][0], 3, NZP, pileq, -1);
    }
    return id;
}

/* the z of the used samples of a settled pile: one every d from 2.52, the 3 next to each boundary dropped */
#define NUSED 12
static double used_z(int k)
{
    return 5.55 + k;
}

/* the offset of pile curve P from Q against C = Nc/sigma_zz, from the exact master curve (no
 * interpolation): the points of each inside the other's C range, signed P - Q; r = Nc_eff/Nc */
static double exact_c_offset(double ncp, double rp, double ncq, double rq)
{
    double lop = ncp / pile_szz(used_z(0)), hip = ncp / pile_szz(used_z(NUSED - 1));
    double loq = ncq / pile_szz(used_z(0)), hiq = ncq / pile_szz(used_z(NUSED - 1));
    double sum = 0;
    int m = 0;
    for (int k = 0; k < NUSED; k++) {
        double cp = ncp / pile_szz(used_z(k)), cq = ncq / pile_szz(used_z(k));
        if (cp >= loq && cp <= hiq) {
            sum += pile_phi(rp * cp) - pile_phi(rq * cp);
            m++;
        }
        if (cq >= lop && cq <= hip) {
            sum += pile_phi(rp * cq) - pile_phi(rq * cq);
            m++;
        }
    }
    return m ? sum / m : NAN;
}

static void test_pile(void)
{
    char *path = xasprintf("%s/pile.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "open pile db: %s", cause ? cause : "");
    if (!db) return;
    prepare(db);
    exec_ok(db, "BEGIN");
    /* A and B: equal Nc_eff (1.302), Nc 100 and 200; C: equal Nc with A, kn 10x (Nc_eff 0.412), read from
     * result.h5; D: cohesionless; E: not settled, phi 0.2 lower (would break any collapse); F: no profile */
    long long A = add_pile(db, 100, 2e5, 1, 0, 0), B = add_pile(db, 200, 1.6e6, 1, 0, 0);
    long long C = add_pile(db, 100, 2e6, 1, 0, 1), D = add_pile(db, 0, 2e5, 1, 0, 0);
    long long E = add_pile(db, 100, 2e5, 0, -0.2, 0), F = add_pile(db, 400, 2e5, 1, 0, 2);
    exec_ok(db, "COMMIT");
    finish_prepare();
    struct aggregate_counts cn;
    memset(&cn, 0, sizeof cn);
    CHECK(aggregate_run(db, NULL, &cn, &cause) == 0, "aggregate piles: %s", cause ? cause : "");
    CHECK(cn.n_jobs == 6 && cn.n_piles == 4 && cn.n_pile_samples == 4 * NUSED && cn.n_samples == 0,
          "counts: %zu jobs, %zu piles, %zu pile samples, %zu rheology samples", cn.n_jobs, cn.n_piles,
          cn.n_pile_samples, cn.n_samples);
    CHECK(cn.n_profiles == 5 && cn.n_profiles_missing == 1, "pile profiles read: %zu (%zu missing)",
          cn.n_profiles, cn.n_profiles_missing);
    /* the selection of one pile: 20 base nodes, 180 layer nodes (18 samples), 10 above the surface */
    const long long settled[4] = {A, B, C, D};
    for (int k = 0; k < 4; k++) {
        long long id = settled[k];
        CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld", id) == 210, "210 nodes stored");
        CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND used = 1", id) == NUSED &&
                  qd(db, "SELECT rheology_samples FROM job_analysis WHERE job_id = %lld", id) == NUSED,
              "job %lld: 12 samples used", id);
        CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'edge'", id) == 6 &&
                  qd(db,
                     "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'edge' AND "
                     "z < 5.02",
                     id) == 3,
              "job %lld: 3 + 3 edge samples", id);
        CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'between_samples'",
                 id) == 162 &&
                  qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'below_base'",
                     id) == 20 &&
                  qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'above_surface'",
                     id) == 10,
              "job %lld: between, below, above", id);
        CHECK(qd(db, "SELECT min(z) FROM pile_samples WHERE job_id = %lld AND used = 1", id) == used_z(0) &&
                  qd(db, "SELECT max(z) FROM pile_samples WHERE job_id = %lld AND used = 1", id) ==
                      used_z(NUSED - 1),
              "job %lld: used samples span z 5.55..16.55", id);
    }
    CHECK(
        qd(db, "SELECT max(abs(phi - (0.6 - 0.3 * C_eff / (1 + C_eff)))) FROM pile_samples WHERE used = 1") <
            1e-12,
        "the used samples lie on the master curve (none from the edge layers)");
    CHECK(qd(db, "SELECT max(abs(s.C - j.Nc / s.sigma_zz)) + max(abs(s.C_eff - j.Nc_eff / s.sigma_zz)) FROM "
                 "pile_samples s JOIN job_analysis j USING (job_id) WHERE s.used = 1") < 1e-12,
          "C = Nc/sigma_zz and C_eff = Nc_eff/sigma_zz");
    CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND C = 0 AND C_eff = 0 AND used = 1",
             D) == NUSED,
          "cohesionless pile at C = C_eff = 0");
    CHECK(qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND used = 1", E) == 0 &&
              qd(db, "SELECT count(*) FROM pile_samples WHERE job_id = %lld AND reason = 'job_not_settled'",
                 E) == 180,
          "the pile that did not settle is left out");
    char *s = qs(db, "SELECT profile_source FROM job_analysis WHERE job_id = %lld", C);
    CHECK(!strcmp(s, "result.h5"), "pile C's profile from %s (no I, mu or v_x in the file)", s);
    free(s);
    s = qs(db, "SELECT profile_source FROM job_analysis WHERE job_id = %lld", A);
    CHECK(!strcmp(s, "job_profiles"), "pile A's profile from %s", s);
    free(s);
    s = qs(db, "SELECT profile_note FROM job_analysis WHERE job_id = %lld", F);
    CHECK(strstr(s, "result.h5") != NULL, "pile without profile: %s", s);
    free(s);
    CHECK(qd(db, "SELECT count(*) FROM profile_samples") == 0, "pile nodes stay out of the rheology");
    CHECK(qd(db, "SELECT count(*) FROM pile_points") == 4 * NUSED, "pile_points view");
    CHECK(qd(db, "SELECT n FROM analysis_exclusions WHERE kind = 'pile' AND reason = 'edge'") == 24,
          "exclusions view counts the pile edges");

    /* the collapse: exact against C_eff (A and B coincide; C only by interpolation), not against C */
    const char *ce = "FROM pile_collapse WHERE variable = 'C_eff'",
               *cc = "FROM pile_collapse WHERE variable = 'C'";
    double oe = qd(db, "SELECT offset_max %s", ce), oc = qd(db, "SELECT offset_max %s", cc);
    double rnce[3];
    const double pnc[3] = {100, 200, 100}, pkn[3] = {2e5, 1.6e6, 2e6};
    for (int k = 0; k < 3; k++) {
        nc_eff("hooke_jkr", pnc[k], pkn[k], 8.7, &rnce[k]);
        rnce[k] /= pnc[k];
    }
    double best = 0;
    int bp = -1, bq = -1;
    for (int p = 0; p < 3; p++)
        for (int q = p + 1; q < 3; q++) {
            double off = exact_c_offset(pnc[p], rnce[p], pnc[q], rnce[q]);
            if (fabs(off) > best) {
                best = fabs(off);
                bp = off > 0 ? p : q;
                bq = off > 0 ? q : p;
            }
        }
    printf("pile collapse: offset_max %.3g against C_eff, %.4f against C (exact curves: %.4f, job %lld above "
           "%lld)\n",
           oe, oc, best, settled[bp], settled[bq]);
    CHECK(oe < 1e-3, "phi(C_eff) collapses: largest offset %g", oe);
    CHECK(fabs(oc - best) < 1e-3 && best > 0.03, "phi(C) offset %g, exact %g", oc, best);
    CHECK(qd(db, "SELECT max_job_above %s", cc) == settled[bp] &&
              qd(db, "SELECT max_job_below %s", cc) == settled[bq],
          "the worst pair against C");
    CHECK(qd(db, "SELECT n %s", ce) == 3 * NUSED && qd(db, "SELECT n_zero %s", ce) == NUSED &&
              qd(db, "SELECT n_zero %s", cc) == NUSED && qd(db, "SELECT n_curves %s", cc) == 3 &&
              qd(db, "SELECT n_pairs %s", ce) == 3 && qd(db, "SELECT n_pairs %s", cc) == 3,
          "collapse counts");
    CHECK(qd(db, "SELECT n_piles %s", ce) == 6 && qd(db, "SELECT n_piles_used %s", ce) == 4, "pile counts");
    CHECK(qd(db, "SELECT eta2 %s", ce) > qd(db, "SELECT eta2 %s", cc) &&
              qd(db, "SELECT scatter %s", ce) < qd(db, "SELECT scatter %s", cc),
          "the binned measures agree: eta2 %g vs %g, scatter %g vs %g", qd(db, "SELECT eta2 %s", ce),
          qd(db, "SELECT eta2 %s", cc), qd(db, "SELECT scatter %s", ce), qd(db, "SELECT scatter %s", cc));
    s = qs(db, "SELECT note %s", ce);
    CHECK(strstr(s, "1 pile(s) not settled") && strstr(s, "1 pile(s) without a readable profile") &&
              strstr(s, "12 at C_eff = 0"),
          "note: %s", s);
    free(s);
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'phi_offset_max(C_eff)'") == 1,
          "E9 collapse within 0.01");
    CHECK(qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'phi_offset_max(C)'") == 1 &&
              qd(db, "SELECT value FROM paper_comparison WHERE quantity = 'phi_offset_max(C)'") == oc,
          "E9 non-collapse beyond 0.02");
    CHECK(count_nonfinite(db) == 0, "no NaN or Inf stored");
    char *d1 = dump(db);
    CHECK(aggregate_run(db, NULL, NULL, &cause) == 0, "second pile aggregate: %s", cause ? cause : "");
    char *d2 = dump(db);
    CHECK(!strcmp(d1, d2) && strstr(d1, "job_not_settled"), "second run identical (%zu bytes)", strlen(d1));
    free(d1);
    free(d2);

    /* the report: table, verdict, figures */
    char *out = xasprintf("%s/pile-report", tmp), *why = NULL, *md = xasprintf("%s/report.md", out),
         *text = NULL;
    CHECK(aggregate_report(db, out, NULL, &cause) == 0, "pile report: %s", cause ? cause : "");
    size_t len = 0;
    CHECK(read_file(md, &text, &len) == 0 && text && strstr(text, "phi_offset_max(C_eff)") &&
              strstr(text, "collapses better against C^eff") && strstr(text, "Compaction of poured piles"),
          "report.md has the compaction section");
    free(text);
    if (plot_available(&why)) {
        const char *pngs[] = {"phi_C_eff.png", "phi_C.png", "phi_C_eff.gp"};
        for (size_t i = 0; i < 3; i++) {
            char *pp = xasprintf("%s/%s", out, pngs[i]);
            struct stat sb;
            CHECK(stat(pp, &sb) == 0 && sb.st_size > 100, "%s written", pngs[i]);
            free(pp);
        }
    } else {
        printf("skipped: pile PNGs (%s)\n", why);
    }
    free(why);
    free(md);
    free(out);

    /* without the edge rule the distorted layers enter, and the collapse against C_eff is lost */
    struct aggregate_opts o;
    aggregate_opts_default(&o);
    o.pile_edge_points = 0;
    CHECK(aggregate_run(db, &o, &cn, &cause) == 0 && cn.n_pile_samples == 4 * 18, "no edge rule: %zu samples",
          cn.n_pile_samples);
    oe = qd(db, "SELECT offset_max %s", ce);
    CHECK(oe > 0.01 &&
              qd(db, "SELECT within FROM paper_comparison WHERE quantity = 'phi_offset_max(C_eff)'") == 0,
          "edges kept: offset %g against C_eff, not within", oe);
    db_close(db);
    free(cause);
    free(path);
}

/* an empty database and one where nothing has a plug: clear rows, no crash, no NaN */
static void test_degenerate(void)
{
    char *path = xasprintf("%s/empty.db", tmp), *cause = NULL, *out = xasprintf("%s/empty-report", tmp);
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "open empty");
    if (!db) return;
    char *pre = xasprintf("%s/pre-report", tmp);
    CHECK(aggregate_report(db, pre, NULL, &cause) == -1 && cause && strstr(cause, "sweep aggregate"),
          "report before any aggregate: %s", cause ? cause : "");
    free(pre);
    struct aggregate_counts cn;
    CHECK(aggregate_run(db, NULL, &cn, &cause) == 0 && cn.n_jobs == 0, "empty database aggregates");
    CHECK(qd(db, "SELECT count(*) FROM material_fits") == 0, "no materials");
    CHECK(aggregate_report(db, out, NULL, &cause) == 0, "report of nothing: %s", cause ? cause : "");
    /* cohesionless inclines only, and one ramp job */
    prepare(db);
    exec_ok(db, "BEGIN");
    for (int th = 22; th <= 26; th += 2)
        add_incline(db, 0, 2e5, 8.7, th, 0);
    add_ramp(db, 0, 2e5, 8.7, 20, 0, 1);
    exec_ok(db, "COMMIT");
    finish_prepare();
    CHECK(aggregate_run(db, NULL, &cn, &cause) == 0, "no-plug database aggregates: %s", cause ? cause : "");
    char *s = qs(db, "SELECT status_dyn || '|' || status_stat || '|' || n_stat || '|' || note_stat FROM "
                     "material_fits");
    CHECK(starts(s, "not_enough_data|not_enough_data|1|not enough data: 1 usable static"), "row: %s", s);
    free(s);
    s = qs(db, "SELECT group_concat(status) FROM exponent_search");
    CHECK(!strcmp(s, "not_enough_data,not_enough_data,not_enough_data"), "searches: %s", s);
    free(s);
    s = qs(db,
           "SELECT group_concat(status || ':' || n) FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff'");
    CHECK(!strcmp(s, "not_enough_data:0,not_enough_data:0"), "scaling: %s", s);
    free(s);
    CHECK(qd(db, "SELECT count(*) FROM paper_comparison WHERE quantity = 'mu_s_dyn' AND value IS NULL AND "
                 "within IS NULL") == 1,
          "comparison says nothing rather than NaN");
    CHECK(count_nonfinite(db) == 0, "no NaN or Inf stored");
    CHECK(aggregate_report(db, out, NULL, &cause) == 0, "report without fits: %s", cause ? cause : "");
    db_close(db);
    free(cause);
    free(path);
    free(out);
}

/* A static locus with piles of both preparations (dem ramp --prepare): at N_c = 100 settled piles on
 * tau = 7 + 0.60 sigma and piles left by a stopped flow on 7 + 0.48 sigma, H = 10 ... 40 each; at N_c = 50
 * settled piles only (0.48). Where flow-prepared points exist the settled ones are left out, in the pooled
 * and in the material fit ("settle_preparation"); elsewhere settled piles are fitted as before. */
static void add_ramp_prepared(struct db *db, double Nc, double H, double mu, const char *prep)
{
    const double sigma = 0.55 * H, tau = (0.07 * Nc + mu * sigma) * (1.0 + 0.003 * nrand());
    struct jspec s = {"ramp", "hooke_jkr", Nc,    2e5,   8.7, NAN, H,   0,
                      NAN,    NAN,         NAN,   NAN,   NAN, NAN, NAN, atan(tau / sigma) * 180 / M_PI,
                      sigma,  tau,         1,     0};
    long long id = add_job(db, &s);
    if (prep) {
        char *sql = xasprintf("UPDATE jobs SET params = '{\"params\":{\"prepare\":\"%s\"}}' "
                              "WHERE id = %lld", prep, id);
        exec_ok(db, sql);
        free(sql);
    }
}

static void test_preparation(void)
{
    char *path = xasprintf("%s/prep.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "open prep");
    if (!db) return;
    prepare(db);
    exec_ok(db, "BEGIN");
    for (double H = 10; H <= 40; H += 5) {
        add_ramp_prepared(db, 100, H, 0.60, H == 10 ? "settle" : NULL); /* explicit or default: settle */
        add_ramp_prepared(db, 100, H, 0.48, "flow");
        add_ramp_prepared(db, 50, H, 0.48, NULL);
    }
    exec_ok(db, "COMMIT");
    finish_prepare();
    struct aggregate_counts cn;
    CHECK(aggregate_run(db, NULL, &cn, &cause) == 0, "preparations aggregate: %s", cause ? cause : "");
    const double mu100 = qd(db, "SELECT mu_s_stat FROM static_fits WHERE Nc = 100");
    const double se100 = qd(db, "SELECT mu_s_stat_se FROM static_fits WHERE Nc = 100");
    const double mu50 = qd(db, "SELECT mu_s_stat FROM static_fits WHERE Nc = 50");
    printf("preparations: N_c = 100 mu %.4f +- %.4f (flow piles: 0.48), N_c = 50 mu %.4f (settled only: "
           "0.48)\n", mu100, se100, mu50);
    CHECK(fabs(mu100 - 0.48) <= 4 * se100 && se100 < 0.02, "N_c = 100: the flow-prepared locus, mu %g +- %g",
          mu100, se100);
    CHECK(fabs(mu50 - 0.48) < 0.02, "N_c = 50: settled piles alone are fitted, mu %g", mu50);
    CHECK(qd(db, "SELECT count(*) FROM locus_points WHERE kind = 'stat' AND Nc = 100 AND used_pooled = 0 AND "
                 "reason_pooled = 'settle_preparation' AND used = 0 AND reason = 'settle_preparation'") == 7,
          "N_c = 100: the 7 settled piles are left out of both fits, with the reason");
    CHECK(qd(db, "SELECT n_points FROM static_fits WHERE Nc = 100") == 7 &&
              qd(db, "SELECT n_points FROM static_fits WHERE Nc = 50") == 7,
          "7 valid points per N_c");
    CHECK(qd(db, "SELECT count(*) FROM locus_points WHERE kind = 'stat' AND "
                 "reason_pooled = 'settle_preparation' AND Nc = 50") == 0,
          "N_c = 50: no settled pile left out");
    db_close(db);
    free(cause);
    free(path);
}

/* plot.c on its own: literal text for enhanced labels, quotes in titles, nothing-to-draw, log axes */
static void test_plot(void)
{
    char *lit = plot_literal("hooke_jkr {x}^2");
    CHECK(!strcmp(lit, "hooke\\_jkr \\{x\\}\\^2"), "literal: %s", lit);
    free(lit);
    char *why = NULL, *cause = NULL;
    if (!plot_available(&why)) {
        printf("skipped: plot rendering (%s)\n", why);
        free(why);
        return;
    }
    struct plot *p = plot_create("a \"quoted\" title", "x", "y");
    double x[3] = {-1, 1, 10}, y[3] = {1, 2, 3};
    plot_set_log(p, 1, 1);
    plot_add(p, PLOT_POINTS, "with \\ and \" inside", x, y, NULL, 3);
    plot_add_function_range(p, "f", "2*x", 1, 10);
    char *png = xasprintf("%s/plot-test.png", tmp), *gp = xasprintf("%s/plot-test.gp", tmp), *text = NULL;
    CHECK(plot_render(p, png, &cause) == 0, "render: %s", cause ? cause : "");
    size_t len = 0;
    CHECK(read_file(gp, &text, &len) == 0 && !strstr(text, "\n-1 "), "x <= 0 dropped on a log axis");
    free(text);
    plot_destroy(p);
    p = plot_create("empty", "x", "y");
    plot_set_log(p, 0, 1);
    double yn[2] = {-1, 0}, xn[2] = {1, 2};
    plot_add(p, PLOT_POINTS, "nothing positive", xn, yn, NULL, 2);
    CHECK(plot_render(p, png, &cause) == 1, "nothing to draw: 1");
    plot_destroy(p);
    p = plot_create("bad", "x", "y");
    plot_add_function(p, "bad", "x +* (");
    CHECK(plot_render(p, png, &cause) == -1 && cause && strstr(cause, "gnuplot"),
          "gnuplot error reported: %.80s", cause ? cause : "");
    plot_destroy(p);
    plot_destroy(NULL);
    free(png);
    free(gp);
    free(cause);
    free(why);
}

int main(void)
{
    tmp = xasprintf("/tmp/sweep-test-agg-%d", (int)getpid());
    mkdir_p(tmp);
    setenv("SWEEP_BUSY_TIMEOUT_MS", "200", 1);
    test_plot();
    test_full();
    test_pile();
    test_degenerate();
    test_preparation();
    if (getenv("KEEP")) return test_report();
    char *cmd = xasprintf("rm -rf '%s'", tmp);
    if (system(cmd) != 0) printf("could not remove %s\n", tmp);
    free(cmd);
    free(tmp);
    return test_report();
}
