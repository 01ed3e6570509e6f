/* ingest.c: see ingest.h. summary.yaml is flat `key: value` (schema/dem-cli.md); values that read as
 * numbers are stored as numbers, the rest as text. Keys the results table has no column for are kept in
 * result_scalars only. */
#include "ingest.h"

#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "xalloc.h"
#include "ydoc.h"

/* The summary keys with a column in results (schema/002-results.sql), in column order, with what a value
 * must be (schema/dem-cli.md, "Summary keys") and the scenes whose summary must hold the key:
 *   col:   r real, i integer, t text (the column's type)
 *   check: t a non-empty scalar;  c a whole number >= 0 (counts);  f a finite number;
 *          m a finite number or .nan (a measurement the run may legitimately not have made: dem writes .nan
 *            for a yield point of a flow without a plug, a surface it could not find, ...);  b 0 or 1
 *   need:  "*" every scene, else the scenes that must report it (space-separated). A key present in the
 *          summary of a scene that need not report it is still checked. */
static const struct {
    const char *key;
    char kind, check;
    const char *need;
} columns[] = {
    {"scene", 't', 't', "*"},
    {"model", 't', 't', "*"},
    {"n_grains", 'i', 'c', "*"},
    {"steps", 'i', 'c', "*"},
    {"sim_time", 'r', 'f', "*"},
    {"wall_s", 'r', 'f', "*"},
    {"particle_steps_per_s", 'r', 'f', "*"},
    {"dem_version", 't', 't', "*"},
    {"restitution", 'r', 'f', "collision"},
    {"contact_time", 'r', 'f', "collision"},
    {"max_overlap", 'r', 'f', "collision"},
    {"stuck", 'i', 'b', "collision"},
    {"v_s", 'r', 'm', "incline"},
    {"h_c", 'r', 'm', "incline"},
    {"phi_bulk", 'r', 'm', "incline pile"},
    {"yield_z", 'r', 'm', "incline"},
    {"yield_tau", 'r', 'm', "incline"},
    {"yield_sigma", 'r', 'm', "incline"},
    {"steady", 'i', 'b', "incline"},
    {"arrested", 'i', 'b', "incline"},
    {"theta_start", 'r', 'm', "ramp"},
    {"base_sigma", 'r', 'm', "ramp"},
    {"base_tau", 'r', 'm', "ramp"},
};
#define NCOL ((int)(sizeof columns / sizeof *columns))

int ingest_summary_exists(const char *run_dir)
{
    char *p = path_join(run_dir, "summary.yaml");
    struct stat st;
    int rc = stat(p, &st) == 0 && S_ISREG(st.st_mode);
    free(p);
    return rc;
}

/* kind: 'r' real column, 'i' integer column, 't' text column, 'a' any (result_scalars) */

/* A number of summary.yaml: ynode_number, except that a denormal result (a genuine tiny value dem printed
 * with %.17g) is accepted as it is; overflow and .nan/.inf keep their codes. */
static int summary_number(const yaml_node_t *v, double *x, int *is_int)
{
    int num = ynode_number(v, x, is_int);
    if (num == -2) {
        double y = strtod(ynode_str(v), NULL);
        if (isfinite(y)) *x = y, num = 1;
        else num = -1;
    }
    return num;
}

static void bind_value(sqlite3_stmt *st, int i, yaml_node_t *v, char kind)
{
    double x;
    int is_int;
    int num = summary_number(v, &x, &is_int);
    const char *s = ynode_str(v);
    if (!s || (ynode_plain(v) && (!*s || !strcmp(s, "~") || !strcmp(s, "null")))) return; /* NULL */
    if (kind == 't')
        sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
    else if (num == 1 && (kind == 'i' || (kind == 'a' && is_int)) && x == (double)(long long)x)
        sqlite3_bind_int64(st, i, (long long)x);
    else if (num == 1)
        sqlite3_bind_double(st, i, x);
    else if (ynode_plain(v) && (!strcmp(s, "true") || !strcmp(s, "false")))
        sqlite3_bind_int(st, i, s[0] == 't');
    else if (kind == 'a') /* result_scalars: any type; .nan/.inf and words stay text, never fake numbers */
        sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
    /* a typed column of results that is not a number stays NULL; its text is kept in result_scalars */
}

/* 1 when scene is one of the space-separated words of need ("*": any) */
static int needed_by(const char *need, const char *scene)
{
    if (!strcmp(need, "*")) return 1;
    size_t n = strlen(scene);
    for (const char *p = need; *p;) {
        const char *e = strchr(p, ' ');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, scene, n)) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

static int is_nan_word(const yaml_node_t *v)
{
    const char *s = ynode_str(v);
    return ynode_plain(v) && s && (!strcmp(s, ".nan") || !strcmp(s, ".NaN") || !strcmp(s, ".NAN"));
}

/* NULL when v is what check asks for (see columns[]), else what is wrong with it (static text) */
static const char *value_problem(const yaml_node_t *v, char check)
{
    double x;
    int is_int = 0;
    int num = summary_number(v, &x, &is_int);
    const char *s = ynode_str(v);
    if (!s || !*s) return "is empty";
    switch (check) {
    case 't':
        return NULL;
    case 'c':
        return num == 1 && x >= 0 && x == floor(x) ? NULL : "is not a whole number >= 0";
    case 'f':
        return num == 1 ? NULL : num < 0 ? "is not finite" : "is not a number";
    case 'm':
        return num == 1 || is_nan_word(v) ? NULL
               : num < 0                  ? "is infinite (a value is a number or .nan)"
                                          : "is not a number (nor .nan)";
    case 'b':
        return num == 1 && (x == 0 || x == 1) ? NULL : "is not a flag (0 or 1)";
    }
    return NULL;
}

/* the job's scene and model (NULL when the job has none) into fresh strings; 0, 1 when there is no such
 * job, -1 on a database error */
static int job_identity(struct db *db, long long job_id, char **scene, char **model)
{
    *scene = *model = NULL;
    sqlite3_stmt *st = db_stmt(db, "SELECT scene, model FROM jobs WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_int64(st, 1, job_id);
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        *scene = xstrdup((const char *)sqlite3_column_text(st, 0));
        if (sqlite3_column_type(st, 1) != SQLITE_NULL)
            *model = xstrdup((const char *)sqlite3_column_text(st, 1));
    }
    sqlite3_reset(st);
    return rc == SQLITE_ROW ? 0 : rc == SQLITE_DONE ? 1 : db_fail(db, "cannot read job %lld", job_id);
}

/* the summary at path against the contract and the job it claims to be; 0, 1 with *cause (garbage), -1 */
static int check_summary(struct db *db, long long job_id, const char *path, yaml_node_t *const val[],
                         char **cause)
{
    char *scene = NULL, *model = NULL;
    int rc = job_identity(db, job_id, &scene, &model);
    if (rc != 0) { /* -1: database error; 1: no such job, nothing to compare with (the insert will say) */
        rc = rc < 0 ? -1 : 0;
        goto done;
    }
    rc = 1;
    struct sbuf b = {0};
    /* which run it is first (columns 0 and 1: scene, model), then what it holds */
    for (int i = 0; i < NCOL; i++) {
        const char *why = NULL;
        if (!val[i]) {
            if (needed_by(columns[i].need, scene)) {
                set_cause(cause, "%s lacks the key %s, which every %s summary holds", path, columns[i].key,
                          scene);
                goto done;
            }
            continue;
        }
        if ((why = value_problem(val[i], columns[i].check))) {
            sbuf_add_escaped(&b, ynode_str(val[i]), 40);
            set_cause(cause, "%s: %s = %s %s", path, columns[i].key, sbuf_str(&b), why);
            sbuf_free(&b);
            goto done;
        }
        if (i == 0 && strcmp(ynode_str(val[0]), scene) != 0) {
            sbuf_add_escaped(&b, ynode_str(val[0]), 40);
            set_cause(cause, "%s is the summary of a %s run, but the job's scene is %s", path, sbuf_str(&b),
                      scene);
            sbuf_free(&b);
            goto done;
        }
        if (i == 1 && model && strcmp(ynode_str(val[1]), model) != 0) {
            sbuf_add_escaped(&b, ynode_str(val[1]), 40);
            set_cause(cause, "%s reports model %s, but the job asked for %s", path, sbuf_str(&b), model);
            sbuf_free(&b);
            goto done;
        }
    }
    rc = 0;
done:
    free(scene);
    free(model);
    return rc;
}

/* ingest_summary with the summary read from path (RUN_DIR/summary.yaml, or a copy set aside) */
static int ingest_summary_at(struct db *db, long long job_id, long long attempt_id, const char *run_dir,
                             const char *path, char **cause)
{
    char *text = NULL;
    size_t len = 0;
    struct ydoc *doc = NULL;
    int rc = 1;
    if (read_file(path, &text, &len) != 0) {
        set_cause(cause, "no summary.yaml in %s (%s)", run_dir, strerror(errno));
        goto done;
    }
    if (ydoc_load(path, text, len, &doc, cause) != 0) goto done;
    yaml_node_t *root = ydoc_root(doc);
    if (!root || root->type != YAML_MAPPING_NODE ||
        root->data.mapping.pairs.top == root->data.mapping.pairs.start) {
        set_cause(cause, "%s is not a flat key: value mapping", path);
        goto done;
    }
    yaml_node_t *val[NCOL] = {0};
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        const char *k = ynode_str(ydoc_node(doc, p->key));
        yaml_node_t *v = ydoc_node(doc, p->value);
        if (!k || !v || v->type != YAML_SCALAR_NODE) {
            set_cause(cause, "%s: key %s is not a scalar (expected flat key: value)", path, k ? k : "?");
            goto done;
        }
        for (int i = 0; i < NCOL; i++)
            if (!strcmp(k, columns[i].key)) val[i] = v;
    }
    rc = check_summary(db, job_id, path, val, cause);
    if (rc != 0) goto done;
    rc = -1;
    sqlite3_stmt *st =
        db_stmt(db, "INSERT OR REPLACE INTO results(job_id, attempt_id, ingested_at, scene, model, "
                    "n_grains, steps, sim_time, wall_s, particle_steps_per_s, dem_version, "
                    "restitution, contact_time, max_overlap, stuck, v_s, h_c, phi_bulk, yield_z, "
                    "yield_tau, yield_sigma, steady, arrested, theta_start, base_sigma, base_tau) "
                    "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    if (!st) goto done;
    sqlite3_bind_int64(st, 1, job_id);
    if (attempt_id > 0) sqlite3_bind_int64(st, 2, attempt_id);
    sqlite3_bind_double(st, 3, now_wall());
    for (int i = 0; i < NCOL; i++)
        if (val[i]) bind_value(st, 4 + i, val[i], columns[i].kind);
    if (db_step_done(db, st) != 0) goto done;
    st = db_stmt(db, "DELETE FROM result_scalars WHERE job_id = ?");
    if (!st) goto done;
    sqlite3_bind_int64(st, 1, job_id);
    if (db_step_done(db, st) != 0) goto done;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        st = db_stmt(db, "INSERT OR REPLACE INTO result_scalars(job_id, key, value) VALUES (?, ?, ?)");
        if (!st) goto done;
        sqlite3_bind_int64(st, 1, job_id);
        sqlite3_bind_text(st, 2, ynode_str(ydoc_node(doc, p->key)), -1, SQLITE_TRANSIENT);
        bind_value(st, 3, ydoc_node(doc, p->value), 'a');
        if (db_step_done(db, st) != 0) goto done;
    }
    rc = 0;
done:
    ydoc_destroy(doc);
    free(text);
    return rc;
}

int ingest_summary(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **cause)
{
    char *path = path_join(run_dir, "summary.yaml");
    int rc = ingest_summary_at(db, job_id, attempt_id, run_dir, path, cause);
    free(path);
    return rc;
}

/* ---- result.h5 profiles (HDF5 1.10 C API) ---- */

static const char *const profile_names[] = {"v_x", "phi",   "gamma_dot", "I",       "sigma_zz", "tau_xz",
                                            "mu",  "C_eff", "v_rms_x",   "v_rms_y", "v_rms_z"};

/* FNV-1a, 64 bits, over the bytes as stored in memory (little-endian on the machines HDF5 files come from) */
static uint64_t fnv1a64(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

/* a string attribute (fixed or variable length) into buf; 0 or -1 */
static int h5_str_attr(hid_t obj, const char *name, char *buf, size_t n)
{
    buf[0] = '\0';
    if (H5Aexists(obj, name) <= 0) return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT), t = a >= 0 ? H5Aget_type(a) : -1;
    int rc = -1;
    if (t >= 0 && H5Tget_class(t) == H5T_STRING) {
        if (H5Tis_variable_str(t) > 0) {
            char *v = NULL;
            hid_t mt = H5Tcopy(H5T_C_S1);
            H5Tset_size(mt, H5T_VARIABLE);
            if (H5Aread(a, mt, &v) >= 0 && v) {
                snprintf(buf, n, "%s", v);
                H5free_memory(v);
                rc = 0;
            }
            H5Tclose(mt);
        } else {
            size_t sz = H5Tget_size(t);
            char *v = xcalloc(sz + 1, 1);
            if (H5Aread(a, t, v) >= 0) {
                snprintf(buf, n, "%s", v);
                rc = 0;
            }
            free(v);
        }
    }
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    return rc;
}

static int h5_num_attr(hid_t obj, const char *name, hid_t mtype, void *out)
{
    if (H5Aexists(obj, name) <= 0) return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0) return -1;
    int rc = H5Aread(a, mtype, out) >= 0 ? 0 : -1;
    H5Aclose(a);
    return rc;
}

/* a 1-d float64 dataset of /profiles in file, checksum verified; fresh array or NULL with *cause */
static double *h5_profile(const char *file, hid_t g, const char *name, hsize_t *n, char **cause)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) {
        set_cause(cause, "%s: cannot open /profiles/%s", file, name);
        return NULL;
    }
    hid_t sp = H5Dget_space(d);
    double *v = NULL;
    hsize_t dims[1] = {0};
    if (H5Sget_simple_extent_ndims(sp) != 1 || H5Sget_simple_extent_dims(sp, dims, NULL) != 1 ||
        dims[0] == 0 || dims[0] > 100000000) {
        set_cause(cause, "%s: /profiles/%s is not a 1-d array", file, name);
        goto done;
    }
    v = xcalloc((size_t)dims[0], sizeof *v);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
        set_cause(cause, "%s: cannot read /profiles/%s", file, name);
        free(v);
        v = NULL;
        goto done;
    }
    unsigned long long sum = 0;
    if (h5_num_attr(d, "fnv1a64", H5T_NATIVE_ULLONG, &sum) == 0 &&
        fnv1a64(v, (size_t)dims[0] * sizeof *v) != (uint64_t)sum) {
        set_cause(cause, "%s: /profiles/%s fails its fnv1a64 checksum", file, name);
        free(v);
        v = NULL;
        goto done;
    }
    *n = dims[0];
done:
    H5Sclose(sp);
    H5Dclose(d);
    return v;
}

int ingest_profiles(struct db *db, long long job_id, const char *run_dir, long *nrows, char **cause)
{
    char *path = path_join(run_dir, "result.h5");
    struct stat st;
    int rc = 1;
    hid_t f = -1, g = -1;
    double *z = NULL;
    *nrows = 0;
    if (stat(path, &st) != 0) {
        set_cause(cause, "no result.h5");
        goto done;
    }
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors are reported here, not printed by the library */
    f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    rc = 2; /* from here on, a file that says it is a result but cannot be read whole is damaged */
    if (f < 0) {
        set_cause(cause, "%s is not a readable HDF5 file", path);
        goto done;
    }
    char layout[64];
    long long version = 0, complete = 0;
    if (h5_str_attr(f, "layout", layout, sizeof layout) != 0 || strcmp(layout, "cohesim-result") != 0 ||
        h5_num_attr(f, "layout_version", H5T_NATIVE_LLONG, &version) != 0 || version != 1) {
        set_cause(cause, "%s: not layout cohesim-result version 1", path);
        rc = 1; /* another layout (a newer dem): not ours to judge; the job stands without profiles */
        goto done;
    }
    if (h5_num_attr(f, "complete", H5T_NATIVE_LLONG, &complete) != 0 || complete != 1) {
        set_cause(cause, "%s is incomplete", path);
        goto done;
    }
    if (H5Lexists(f, "profiles", H5P_DEFAULT) <= 0) {
        rc = 1; /* a scene without depth profiles (collision, ramp): nothing to ingest, nothing to report */
        goto done;
    }
    g = H5Gopen2(f, "profiles", H5P_DEFAULT);
    hsize_t nz = 0;
    if (g < 0 || H5Lexists(g, "z", H5P_DEFAULT) <= 0) {
        set_cause(cause, "%s: /profiles has no z", path);
        goto done;
    }
    if (!(z = h5_profile(path, g, "z", &nz, cause))) goto done;
    /* read everything first, so that a bad dataset stores nothing */
    double *q[sizeof profile_names / sizeof *profile_names] = {0};
    size_t nq = sizeof profile_names / sizeof *profile_names;
    for (size_t k = 0; k < nq; k++) {
        if (H5Lexists(g, profile_names[k], H5P_DEFAULT) <= 0) continue;
        hsize_t n = 0;
        q[k] = h5_profile(path, g, profile_names[k], &n, cause);
        if (!q[k] || n != nz) {
            if (q[k])
                set_cause(cause, "%s: /profiles/%s has %llu nodes, z has %llu", path, profile_names[k],
                          (unsigned long long)n, (unsigned long long)nz);
            for (size_t j = 0; j <= k; j++)
                free(q[j]);
            goto done;
        }
    }
    rc = -1;
    sqlite3_stmt *del = db_stmt(db, "DELETE FROM job_profiles WHERE job_id = ?");
    if (!del) goto free_q;
    sqlite3_bind_int64(del, 1, job_id);
    if (db_step_done(db, del) != 0) goto free_q;
    for (size_t k = 0; k < nq; k++) {
        if (!q[k]) continue;
        for (hsize_t i = 0; i < nz; i++) {
            sqlite3_stmt *ins =
                db_stmt(db, "INSERT INTO job_profiles(job_id, quantity, i, z, value) VALUES (?,?,?,?,?)");
            if (!ins) goto free_q;
            sqlite3_bind_int64(ins, 1, job_id);
            sqlite3_bind_text(ins, 2, profile_names[k], -1, SQLITE_STATIC);
            sqlite3_bind_int64(ins, 3, (sqlite3_int64)i);
            sqlite3_bind_double(ins, 4, z[i]);
            if (isfinite(q[k][i])) sqlite3_bind_double(ins, 5, q[k][i]);
            if (db_step_done(db, ins) != 0) goto free_q;
            (*nrows)++;
        }
    }
    rc = 0;
free_q:
    for (size_t k = 0; k < nq; k++)
        free(q[k]);
done:
    free(z);
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
    free(path);
    return rc;
}

int ingest_run(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **warn,
               char **cause)
{
    char *sum = path_join(run_dir, "summary.yaml");
    char *aside = attempt_id > 0
                      ? xasprintf("%s/.sweep/attempt-%lld.rejected-summary.yaml", run_dir, attempt_id)
                      : NULL;
    struct stat st;
    /* the summary was set aside for this attempt, and the transaction that recorded why did not commit:
     * judge the set-aside copy again, to record the same reason */
    int again = aside && stat(sum, &st) != 0 && stat(aside, &st) == 0;
    int rc = -1;
    if (db_exec(db, "SAVEPOINT ingest_run") != 0) goto done;
    rc = ingest_summary_at(db, job_id, attempt_id, run_dir, again ? aside : sum, cause);
    if (rc == 0) {
        long n = 0;
        char *pc = NULL;
        int pr = ingest_profiles(db, job_id, run_dir, &n, &pc);
        if (pr < 0) {
            rc = -1;
        } else if (pr == 2) {
            rc = 1;
            set_cause(cause, "%s", pc);
        } else if (pr == 1 && warn) {
            free(*warn);
            *warn = pc;
            pc = NULL;
        }
        free(pc);
    }
    if (again && rc == 0) {
        rc = 1;
        set_cause(cause, "its summary.yaml was set aside as %s", aside);
    }
    if (rc != 0) db_exec(db, "ROLLBACK TO ingest_run"); /* nothing of a refused run stays */
    db_exec(db, "RELEASE ingest_run");
    if (rc == 1 && !again && aside && stat(sum, &st) == 0) {
        char *sdir = path_dirname(aside);
        mkdir_p(sdir);
        free(sdir);
        rename(sum, aside); /* should this fail, the retry finds it again and counts another failure */
    }
done:
    free(sum);
    free(aside);
    return rc;
}
