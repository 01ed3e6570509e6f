/* test_ckpt_compare.c: bit-for-bit comparison of two HDF5 files, for the restart and kill tests
 * (tests/solver/test_restart.sh, test_kill.sh, docs/durability.md), plus small readers the shell tests use
 * instead of parsing h5dump output.
 *
 *   test_ckpt_compare                         self test (what tests/run.sh runs): "N passed, N failed"
 *   test_ckpt_compare cmp A B [NAME...]       0 when A and B are the same, 1 with the differences on stdout
 *                                             (at most 20 lines), 2 when a file cannot be read
 *   test_ckpt_compare attr FILE /OBJ/NAME     print a scalar attribute (%.17g, %lld or the string); 2 if absent
 *   test_ckpt_compare rows FILE DATASET       print the first dimension of a dataset (0 for none); 2 if absent
 *   test_ckpt_compare col FILE DATASET C      print column C of a 2-D float64 dataset, one value per line
 *   test_ckpt_compare offset FILE DATASET     print the file offset of a contiguous dataset's raw data
 *   test_ckpt_compare seti64 FILE /OBJ/NAME V set (or create) an int64 attribute in place (damage tests)
 *   test_ckpt_compare delattr FILE /OBJ/NAME  delete an attribute in place (damage tests)
 *
 * "The same" (cmp): the same set of groups and datasets (every link, recursively, by name); for each object
 * the same set of attribute names, and for every attribute and dataset the same datatype (H5Tequal), the same
 * shape and the same raw bytes (read in the file's own datatype, so two NaNs are equal only with the same
 * payload and 0.0 differs from -0.0). Attributes named in NAME... (on any object) are left out, e.g. wall_s:
 * wall time is not state. Variable-length strings are compared as strings.
 * Uses the HDF5 C API directly (not solver/h5io), so the comparison does not trust the code under test. */
#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "harness.h"
#include "util.h"

#define MAX_REPORT 20

/* ---- object and attribute listings ---- */

struct names {
    char **v;
    size_t n, cap;
};

static void names_add(struct names *s, const char *name)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 32;
        s->v = xrealloc(s->v, s->cap * sizeof *s->v);
    }
    s->v[s->n++] = xstrdup(name);
}

static void names_free(struct names *s)
{
    for (size_t k = 0; k < s->n; k++) free(s->v[k]);
    free(s->v);
    memset(s, 0, sizeof *s);
}

static int names_has(const struct names *s, const char *name)
{
    for (size_t k = 0; k < s->n; k++)
        if (strcmp(s->v[k], name) == 0) return 1;
    return 0;
}

static herr_t on_link(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g, (void)info;
    names_add(data, name);
    return 0;
}

static herr_t on_attr(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)loc, (void)info;
    names_add(data, name);
    return 0;
}

/* ---- comparison ---- */

struct cmp {
    FILE *out;
    int reported, differ;
    const char *const *excl;
    int nexcl;
};

static void differ(struct cmp *c, const char *fmt, const char *obj, const char *what)
{
    c->differ = 1;
    if (c->reported++ < MAX_REPORT) {
        fprintf(c->out, fmt, obj, what);
        fputc('\n', c->out);
    }
}

static int excluded(const struct cmp *c, const char *name)
{
    for (int k = 0; k < c->nexcl; k++)
        if (strcmp(c->excl[k], name) == 0) return 1;
    return 0;
}

/* Same shape of two dataspaces; *npoints receives the element count. */
static int same_space(hid_t sa, hid_t sb, hssize_t *npoints)
{
    int ra = H5Sget_simple_extent_ndims(sa), rb = H5Sget_simple_extent_ndims(sb);
    if (ra < 0 || ra != rb || ra > 32) return 0;
    hsize_t da[32], db[32];
    H5Sget_simple_extent_dims(sa, da, NULL);
    H5Sget_simple_extent_dims(sb, db, NULL);
    for (int k = 0; k < ra; k++)
        if (da[k] != db[k]) return 0;
    *npoints = H5Sget_simple_extent_npoints(sa);
    return *npoints >= 0;
}

/* Compare type, shape and bytes of two attributes (is_attr) or datasets; 1 same, 0 different. */
static int same_values(hid_t a, hid_t b, int is_attr, const char **why)
{
    hid_t ta = is_attr ? H5Aget_type(a) : H5Dget_type(a), tb = is_attr ? H5Aget_type(b) : H5Dget_type(b);
    hid_t sa = is_attr ? H5Aget_space(a) : H5Dget_space(a), sb = is_attr ? H5Aget_space(b) : H5Dget_space(b);
    hssize_t np = 0;
    int same = 0;
    unsigned char *ba = NULL, *bb = NULL;
    *why = "type";
    if (H5Tequal(ta, tb) <= 0) goto done;
    *why = "shape";
    if (!same_space(sa, sb, &np)) goto done;
    *why = "values";
    if (H5Tget_class(ta) == H5T_STRING && H5Tis_variable_str(ta) > 0) {
        char **va = xcalloc((size_t)np + 1, sizeof *va), **vb = xcalloc((size_t)np + 1, sizeof *vb);
        herr_t ea = is_attr ? H5Aread(a, ta, va) : H5Dread(a, ta, H5S_ALL, H5S_ALL, H5P_DEFAULT, va);
        herr_t eb = is_attr ? H5Aread(b, tb, vb) : H5Dread(b, tb, H5S_ALL, H5S_ALL, H5P_DEFAULT, vb);
        same = ea >= 0 && eb >= 0;
        for (hssize_t k = 0; same && k < np; k++) same = va[k] && vb[k] && strcmp(va[k], vb[k]) == 0;
        if (ea >= 0) H5Dvlen_reclaim(ta, sa, H5P_DEFAULT, va);
        if (eb >= 0) H5Dvlen_reclaim(tb, sb, H5P_DEFAULT, vb);
        free(va);
        free(vb);
        goto done;
    }
    size_t bytes = (size_t)np * H5Tget_size(ta);
    ba = xmalloc(bytes + 1);
    bb = xmalloc(bytes + 1);
    herr_t ea = is_attr ? H5Aread(a, ta, ba) : H5Dread(a, ta, H5S_ALL, H5S_ALL, H5P_DEFAULT, ba);
    herr_t eb = is_attr ? H5Aread(b, tb, bb) : H5Dread(b, tb, H5S_ALL, H5S_ALL, H5P_DEFAULT, bb);
    if (ea < 0 || eb < 0) *why = "unreadable";
    else same = memcmp(ba, bb, bytes) == 0;
done:
    free(ba);
    free(bb);
    H5Tclose(ta), H5Tclose(tb), H5Sclose(sa), H5Sclose(sb);
    return same;
}

static void compare_attrs(struct cmp *c, hid_t oa, hid_t ob, const char *path)
{
    struct names na = {0}, nb = {0};
    H5Aiterate2(oa, H5_INDEX_NAME, H5_ITER_INC, NULL, on_attr, &na);
    H5Aiterate2(ob, H5_INDEX_NAME, H5_ITER_INC, NULL, on_attr, &nb);
    for (size_t k = 0; k < na.n; k++) {
        if (excluded(c, na.v[k])) continue;
        if (!names_has(&nb, na.v[k])) {
            differ(c, "%s: attribute %s only in the first file", path, na.v[k]);
            continue;
        }
        hid_t a = H5Aopen(oa, na.v[k], H5P_DEFAULT), b = H5Aopen(ob, na.v[k], H5P_DEFAULT);
        const char *why = "unreadable";
        if (a < 0 || b < 0 || !same_values(a, b, 1, &why)) {
            char *what = xasprintf("%s (%s)", na.v[k], why);
            differ(c, "%s: attribute %s differs", path, what);
            free(what);
        }
        if (a >= 0) H5Aclose(a);
        if (b >= 0) H5Aclose(b);
    }
    for (size_t k = 0; k < nb.n; k++)
        if (!excluded(c, nb.v[k]) && !names_has(&na, nb.v[k]))
            differ(c, "%s: attribute %s only in the second file", path, nb.v[k]);
    names_free(&na);
    names_free(&nb);
}

static void compare_object(struct cmp *c, hid_t fa, hid_t fb, const char *path)
{
    hid_t oa = H5Oopen(fa, path, H5P_DEFAULT), ob = H5Oopen(fb, path, H5P_DEFAULT);
    if (oa < 0 || ob < 0) {
        differ(c, "%s: cannot open the object%s", path, "");
        goto done;
    }
    H5I_type_t ka = H5Iget_type(oa), kb = H5Iget_type(ob);
    if (ka != kb) {
        differ(c, "%s: kind of object differs%s", path, "");
        goto done;
    }
    compare_attrs(c, oa, ob, path);
    const char *why = NULL;
    if (ka == H5I_DATASET && !same_values(oa, ob, 0, &why)) differ(c, "%s: dataset differs (%s)", path, why);
done:
    if (oa >= 0) H5Oclose(oa);
    if (ob >= 0) H5Oclose(ob);
}

/* 0 same, 1 different (report on out), 2 a file cannot be opened. */
static int compare_files(const char *a, const char *b, const char *const *excl, int nexcl, FILE *out)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t fa = H5Fopen(a, H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(b, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (fa < 0 || fb < 0) {
        fprintf(out, "cannot open %s as HDF5\n", fa < 0 ? a : b);
        if (fa >= 0) H5Fclose(fa);
        if (fb >= 0) H5Fclose(fb);
        return 2;
    }
    struct cmp c = {out, 0, 0, excl, nexcl};
    struct names la = {0}, lb = {0};
    H5Lvisit(fa, H5_INDEX_NAME, H5_ITER_INC, on_link, &la);
    H5Lvisit(fb, H5_INDEX_NAME, H5_ITER_INC, on_link, &lb);
    compare_object(&c, fa, fb, "/");
    for (size_t k = 0; k < la.n; k++) {
        if (!names_has(&lb, la.v[k])) differ(&c, "/%s: only in the first file%s", la.v[k], "");
        else {
            char *p = xasprintf("/%s", la.v[k]);
            compare_object(&c, fa, fb, p);
            free(p);
        }
    }
    for (size_t k = 0; k < lb.n; k++)
        if (!names_has(&la, lb.v[k])) differ(&c, "/%s: only in the second file%s", lb.v[k], "");
    if (c.reported > MAX_REPORT) fprintf(out, "... %d differences in all\n", c.reported);
    names_free(&la);
    names_free(&lb);
    H5Fclose(fa);
    H5Fclose(fb);
    return c.differ;
}

/* ---- readers for the shell tests ---- */

static int print_attr(const char *file, const char *path)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    const char *slash = strrchr(path, '/');
    if (!slash) return 2;
    char *obj = slash == path ? xstrdup("/") : xasprintf("%.*s", (int)(slash - path), path);
    int rc = 2;
    hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT), a = -1, t = -1;
    if (f < 0 || H5Aexists_by_name(f, obj, slash + 1, H5P_DEFAULT) <= 0) goto done;
    a = H5Aopen_by_name(f, obj, slash + 1, H5P_DEFAULT, H5P_DEFAULT);
    t = a >= 0 ? H5Aget_type(a) : -1;
    if (t < 0) goto done;
    switch (H5Tget_class(t)) {
    case H5T_FLOAT: {
        double v;
        if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0) printf("%.17g\n", v), rc = 0;
        break;
    }
    case H5T_INTEGER: {
        long long v;
        if (H5Aread(a, H5T_NATIVE_LLONG, &v) >= 0) printf("%lld\n", v), rc = 0;
        break;
    }
    case H5T_STRING:
        if (H5Tis_variable_str(t) > 0) {
            char *v = NULL;
            if (H5Aread(a, t, &v) >= 0) printf("%s\n", v), rc = 0;
            H5free_memory(v);
        } else {
            size_t n = H5Tget_size(t);
            char *v = xcalloc(n + 1, 1);
            if (H5Aread(a, t, v) >= 0) printf("%s\n", v), rc = 0;
            free(v);
        }
        break;
    default: break;
    }
done:
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    if (f >= 0) H5Fclose(f);
    free(obj);
    return rc;
}

/* rows (col < 0) or column col of a 2-D float64 dataset. */
static int print_dataset(const char *file, const char *path, int col)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    int rc = 2;
    hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT), d = -1, s = -1;
    if (f < 0 || (d = H5Dopen2(f, path, H5P_DEFAULT)) < 0 || (s = H5Dget_space(d)) < 0) goto done;
    hsize_t dims[32] = {0};
    int rank = H5Sget_simple_extent_ndims(s);
    if (rank < 1 || rank > 32) goto done;
    H5Sget_simple_extent_dims(s, dims, NULL);
    if (col < 0) {
        printf("%llu\n", (unsigned long long)dims[0]);
        rc = 0;
        goto done;
    }
    if (rank != 2 || (hsize_t)col >= dims[1]) goto done;
    double *v = xmalloc((size_t)(dims[0] * dims[1] + 1) * sizeof *v);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0) {
        for (hsize_t r = 0; r < dims[0]; r++) printf("%.17g\n", v[r * dims[1] + (hsize_t)col]);
        rc = 0;
    }
    free(v);
done:
    if (s >= 0) H5Sclose(s);
    if (d >= 0) H5Dclose(d);
    if (f >= 0) H5Fclose(f);
    return rc;
}

/* offset FILE DATASET: where the raw bytes of a contiguous dataset start (for flipping a byte of data). */
static int print_offset(const char *file, const char *path)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    int rc = 2;
    hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT), d = f >= 0 ? H5Dopen2(f, path, H5P_DEFAULT) : -1;
    haddr_t off = d >= 0 ? H5Dget_offset(d) : HADDR_UNDEF;
    if (off != HADDR_UNDEF) printf("%llu\n", (unsigned long long)off), rc = 0;
    if (d >= 0) H5Dclose(d);
    if (f >= 0) H5Fclose(f);
    return rc;
}

/* seti64 (value != NULL) or delattr (value == NULL) on FILE, in place. */
static int edit_attr(const char *file, const char *path, const char *value)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    const char *slash = strrchr(path, '/');
    if (!slash) return 2;
    char *obj = slash == path ? xstrdup("/") : xasprintf("%.*s", (int)(slash - path), path);
    const char *name = slash + 1;
    int rc = 2;
    hid_t f = H5Fopen(file, H5F_ACC_RDWR, H5P_DEFAULT), o = f >= 0 ? H5Oopen(f, obj, H5P_DEFAULT) : -1;
    if (o < 0) goto done;
    if (H5Aexists(o, name) > 0 && H5Adelete(o, name) < 0) goto done;
    if (value) {
        long long v = atoll(value);
        hid_t sp = H5Screate(H5S_SCALAR), a = H5Acreate2(o, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
        if (a >= 0 && H5Awrite(a, H5T_NATIVE_LLONG, &v) >= 0) rc = 0;
        if (a >= 0) H5Aclose(a);
        H5Sclose(sp);
    } else {
        rc = 0;
    }
done:
    if (o >= 0) H5Oclose(o);
    if (f >= 0 && H5Fclose(f) < 0) rc = 2;
    free(obj);
    return rc;
}

/* ---- self test ---- */

static char dir[256];

/* A small h5io file: groups, datasets of each type, attributes of each type. bump modifies one thing:
 * 0 nothing, 1 one ulp in /g/x[2], 2 attribute /g time, 3 attribute wall_s, 4 an extra dataset, 5 shape of
 * /g/m, 6 -0.0 for 0.0 in /g/x[0], 7 a string attribute, 8 one byte of /u8. */
static char *sample(const char *name, int bump)
{
    char *path = xasprintf("%s/%s", dir, name), *cause = NULL;
    h5io *h = h5io_create(path, "cohesim-test", 1, &cause);
    if (!h) {
        printf("FAIL cannot create %s: %s\n", path, cause);
        free(cause);
        return path;
    }
    double x[4] = {0.0, 1.0 / 3.0, 2.5, NAN}, m[6] = {1, 2, 3, 4, 5, 6};
    int64_t id[3] = {7, -8, 9};
    uint8_t u[5] = {0, 1, 0, 1, 1};
    if (bump == 1) x[2] = nextafter(x[2], 3.0);
    if (bump == 6) x[0] = -0.0;
    if (bump == 8) u[4] = 2;
    h5io_group(h, "/g", "a group");
    h5io_write_f64(h, "/g/x", 4, x, "d", "positions");
    h5io_write_f64_2d(h, "/g/m", bump == 5 ? 2 : 3, bump == 5 ? 3 : 2, m, "-", NULL);
    h5io_write_i64(h, "/g/id", 3, id, "-", NULL);
    h5io_write_u8(h, "/u8", 5, u, "-", NULL);
    if (bump == 4) h5io_write_f64(h, "/g/extra", 1, x, "-", NULL);
    h5io_set_f64(h, "/g", "time", bump == 2 ? 1.0000000000000002 : 1.0);
    h5io_set_f64(h, "/g", "wall_s", bump == 3 ? 9.5 : 3.25);
    h5io_set_i64(h, "/", "step", 12);
    h5io_set_str(h, "/", "scene", bump == 7 ? "ramp" : "pile");
    if (h5io_commit(h)) printf("FAIL commit %s: %s\n", path, h5io_errmsg(h));
    h5io_close(h);
    return path;
}

static int run_cmp(const char *a, const char *b, int excl_wall)
{
    static const char *const ex[] = {"wall_s"};
    FILE *sink = fopen("/dev/null", "w");
    int rc = compare_files(a, b, ex, excl_wall ? 1 : 0, sink ? sink : stdout);
    if (sink) fclose(sink);
    return rc;
}

static int self_test(void)
{
    snprintf(dir, sizeof dir, "%s/cohesim-ckcmp.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) {
        printf("FAIL mkdtemp\n");
        return 1;
    }
    static const char *what[] = {"identical",      "one ulp in a dataset", "a float attribute",
                                 "wall_s",         "an extra dataset",     "a dataset's shape",
                                 "-0.0 for 0.0",   "a string attribute",   "one uint8 value"};
    char *base = sample("base.h5", 0), *again = sample("again.h5", 0);
    CHECK(run_cmp(base, again, 1) == 0, "two writes of the same content compare equal (NaN included)");
    CHECK(run_cmp(base, base, 0) == 0, "a file equals itself");
    for (int k = 1; k <= 8; k++) {
        char name[32];
        snprintf(name, sizeof name, "bump%d.h5", k);
        char *p = sample(name, k);
        int rc = run_cmp(base, p, 1), want = k == 3 ? 0 : 1;
        CHECK(rc == want, "%s: compare returned %d, want %d", what[k], rc, want);
        if (k == 3) CHECK(run_cmp(base, p, 0) == 1, "wall_s differs when not excluded");
        CHECK(run_cmp(p, base, 1) == want, "%s: symmetric", what[k]);
        unlink(p);
        free(p);
    }
    char *missing = xasprintf("%s/none.h5", dir);
    CHECK(run_cmp(base, missing, 1) == 2, "a missing file is an error (2), not a difference");
    free(missing);
    unlink(base);
    unlink(again);
    free(base);
    free(again);
    rmdir(dir);
    return test_report();
}

int main(int argc, char **argv)
{
    if (argc == 1) return self_test();
    if (strcmp(argv[1], "cmp") == 0 && argc >= 4)
        return compare_files(argv[2], argv[3], (const char *const *)argv + 4, argc - 4, stdout);
    if (strcmp(argv[1], "attr") == 0 && argc == 4) return print_attr(argv[2], argv[3]);
    if (strcmp(argv[1], "rows") == 0 && argc == 4) return print_dataset(argv[2], argv[3], -1);
    if (strcmp(argv[1], "col") == 0 && argc == 5) return print_dataset(argv[2], argv[3], atoi(argv[4]));
    if (strcmp(argv[1], "offset") == 0 && argc == 4) return print_offset(argv[2], argv[3]);
    if (strcmp(argv[1], "seti64") == 0 && argc == 5) return edit_attr(argv[2], argv[3], argv[4]);
    if (strcmp(argv[1], "delattr") == 0 && argc == 4) return edit_attr(argv[2], argv[3], NULL);
    fprintf(stderr, "usage: %s [cmp A B [ATTR...] | attr FILE /OBJ/NAME | rows|offset FILE DATASET |\n"
                    "       col FILE DATASET C | seti64 FILE /OBJ/NAME V | delattr FILE /OBJ/NAME]\n",
            argv[0]);
    return 2;
}
