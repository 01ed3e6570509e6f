/* test_h5io.c: h5io and atomic. Round trips of every type, the error messages (shape, type, missing),
 * damage detection (truncation at many sizes, flipped bytes in raw data and metadata, missing complete
 * marker), atomic replacement under SIGKILL at random (seeded) moments, write failures (file size limit
 * standing in for a full disk, permission denied), and the checkpoint-sized write timing (informational).
 * Scratch files live in a fresh directory under $TMPDIR (or /tmp), removed at the end. */
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "atomic.h"
#include "h5io.h"
#include "harness.h"
#include "util.h"

static char dir[256];

/* Under SANITIZE=address: HDF5 1.10 itself leaks a few internal blocks when it rejects a file whose metadata
 * is damaged (test_flipped does that hundreds of times). Not ours to fix; LeakSanitizer reads this hook. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libhdf5";
}

static char *tpath(const char *name)
{
    return xasprintf("%s/%s", dir, name);
}

static int has(const char *s, const char *sub)
{
    return s && strstr(s, sub) != NULL;
}

static long file_size(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

static void copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[65536];
    size_t n;
    while (a && b && (n = fread(buf, 1, sizeof buf, a)) > 0)
        fwrite(buf, 1, n, b);
    if (a) fclose(a);
    if (b) fclose(b);
}

static void flip_byte(const char *p, long off)
{
    int fd = open(p, O_RDWR);
    unsigned char c;
    if (fd < 0) return;
    if (pread(fd, &c, 1, off) == 1) {
        c ^= 0x10;
        if (pwrite(fd, &c, 1, off) != 1) perror("pwrite");
    }
    close(fd);
}

/* Number of stale temporary files of final ("<dir>/.<base>.tmp.*"). */
static int count_temps(const char *base)
{
    char *cmd = xasprintf("ls -a %s | grep -c '^\\.%s\\.tmp\\.' ", dir, base);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p && fscanf(p, "%d", &n) != 1) n = -1;
    if (p) pclose(p);
    free(cmd);
    return n;
}

/* A small file of every type; values derived from gen so contents can be checked. */
#define NG 10
static int write_sample(const char *path, int64_t gen, char **cause)
{
    h5io *f = h5io_create(path, "test-layout", 2, cause);
    if (!f) return -1;
    double x[NG], pos[NG * 3];
    int64_t id[NG], pair[4 * 2];
    uint64_t rng[4] = {1, UINT64_MAX, 0x8000000000000000ULL, (uint64_t)gen};
    uint8_t fr[NG];
    for (int i = 0; i < NG; i++) {
        x[i] = gen + 0.25 * i - 1e-300 * i;
        id[i] = (int64_t)gen * 1000000000000LL - i;
        fr[i] = (uint8_t)(i * 37 + gen);
        for (int k = 0; k < 3; k++)
            pos[3 * i + k] = gen + i + 0.1 * k;
    }
    for (int i = 0; i < 8; i++)
        pair[i] = INT64_MIN + i + gen;
    h5io_set_i64(f, "/", "generation", gen);
    h5io_set_f64(f, "/", "time", 12.5 + gen);
    h5io_set_str(f, "/", "model", "hooke_jkr");
    h5io_group(f, "/grains", "per-grain state");
    h5io_write_f64(f, "/grains/x", NG, x, "d", "x position");
    h5io_write_f64_2d(f, "/grains/pos", NG, 3, pos, "d", NULL);
    h5io_write_i64(f, "/grains/id", NG, id, "-", "grain id");
    h5io_write_u8(f, "/grains/frozen", NG, fr, NULL, NULL);
    h5io_write_i64_2d(f, "/contacts/pair", 4, 2, pair, NULL, "contact pairs i, j");
    h5io_write_f64(f, "/contacts/empty", 0, NULL, "d", "no contacts");
    h5io_write_u64(f, "/rng", 4, rng, NULL, "xoshiro256** state");
    h5io_set_f64(f, "/parameters", "Nc", 3.5);
    h5io_set_i64(f, "/parameters", "seed", -42);
    h5io_set_str(f, "/parameters", "model", "");
    h5io_set_f64(f, "/parameters", "theta", 24.0);
    int rc = h5io_commit(f);
    if (rc) *cause = xstrdup(h5io_errmsg(f));
    h5io_close(f);
    return rc;
}

static void test_fnv(void)
{
    /* published FNV-1a 64 test vectors (Fowler, Noll, Vo; IETF draft-eastlake-fnv) */
    CHECK(h5io_fnv1a64("", 0, 1) == 0xcbf29ce484222325ULL, "empty");
    CHECK(h5io_fnv1a64("a", 1, 1) == 0xaf63dc4c8601ec8cULL, "\"a\"");
    CHECK(h5io_fnv1a64("foobar", 6, 1) == 0x85944171f73967e8ULL, "\"foobar\"");
    double v = 1.0; /* bytes 00 00 00 00 00 00 f0 3f */
    unsigned char le[8] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f};
    CHECK(h5io_fnv1a64(&v, 1, 8) == h5io_fnv1a64(le, 8, 1), "double hashed as its little-endian bytes");
}

static void test_roundtrip(void)
{
    char *p = tpath("sample.h5"), *cause = NULL;
    CHECK(write_sample(p, 7, &cause) == 0, "write: %s", cause ? cause : "");
    free(cause);
    cause = NULL;
    CHECK(count_temps("sample.h5") == 0, "no temporary file left after commit");
    int rc = 99;
    h5io *f = h5io_open(p, "test-layout", 2, &rc, &cause);
    CHECK(f != NULL, "open: %s", cause ? cause : "");
    if (!f) goto done;
    CHECK(h5io_layout_version(f) == 2, "layout version");
    CHECK(h5io_verify(f) == 0, "verify: %s", h5io_errmsg(f));

    double *x = NULL, *pos = NULL, *empty = (double *)1;
    int64_t *id = NULL, *pair = NULL;
    uint64_t *rng = NULL;
    uint8_t *fr = NULL;
    size_t n = 0;
    CHECK(h5io_read_f64(f, "/grains/x", NG, &x, &n) == 0 && n == NG, "read x: %s", h5io_errmsg(f));
    int ok = x != NULL;
    for (int i = 0; ok && i < NG; i++)
        ok = x[i] == 7 + 0.25 * i - 1e-300 * i;
    CHECK(ok, "x values bit-exact");
    size_t d2[2] = {0, 3};
    CHECK(h5io_read(f, "/grains/pos", H5IO_F64, 2, d2, (void **)&pos) == 0 && d2[0] == NG, "read pos: %s",
          h5io_errmsg(f));
    ok = pos != NULL;
    for (int i = 0; ok && i < 3 * NG; i++)
        ok = pos[i] == 7 + i / 3 + 0.1 * (i % 3);
    CHECK(ok, "pos (2-D, row-major) values");
    CHECK(h5io_read_i64(f, "/grains/id", 0, &id, &n) == 0 && n == NG, "read id (any length)");
    ok = id != NULL;
    for (int i = 0; ok && i < NG; i++)
        ok = id[i] == 7 * 1000000000000LL - i;
    CHECK(ok, "int64 values");
    CHECK(h5io_read_u8(f, "/grains/frozen", NG, &fr, NULL) == 0, "read u8");
    ok = fr != NULL;
    for (int i = 0; ok && i < NG; i++)
        ok = fr[i] == (uint8_t)(i * 37 + 7);
    CHECK(ok, "uint8 values");
    size_t dp[2] = {4, 2};
    CHECK(h5io_read(f, "/contacts/pair", H5IO_I64, 2, dp, (void **)&pair) == 0, "read pairs");
    ok = pair != NULL;
    for (int i = 0; ok && i < 8; i++)
        ok = pair[i] == INT64_MIN + i + 7;
    CHECK(ok, "int64 2-D extremes");
    CHECK(h5io_read_u64(f, "/rng", 4, &rng, NULL) == 0 && rng[1] == UINT64_MAX &&
              rng[2] == 0x8000000000000000ULL && rng[3] == 7,
          "uint64 values");
    CHECK(h5io_read_f64(f, "/contacts/empty", 0, &empty, &n) == 0 && n == 0 && empty == NULL,
          "empty dataset reads as 0 elements");
    int64_t into[NG];
    size_t di[1] = {NG};
    CHECK(h5io_read_into(f, "/grains/id", H5IO_I64, 1, di, into) == 0 && into[NG - 1] == id[NG - 1],
          "read_into caller buffer");
    enum h5io_type t;
    int r;
    size_t dims[H5IO_MAX_RANK];
    CHECK(h5io_shape(f, "/grains/pos", &t, &r, dims) == 0 && t == H5IO_F64 && r == 2 && dims[0] == NG &&
              dims[1] == 3,
          "shape");

    double tm = 0, nc = 0;
    int64_t gen = 0, seed = 0;
    char *s = NULL, *units = NULL, *desc = NULL, *empty_s = NULL;
    CHECK(h5io_get_i64(f, "/", "generation", &gen) == 0 && gen == 7, "root int64 attribute");
    CHECK(h5io_get_f64(f, NULL, "time", &tm) == 0 && tm == 19.5, "root double attribute");
    CHECK(h5io_get_str(f, "/", "model", &s) == 0 && s && strcmp(s, "hooke_jkr") == 0,
          "root string attribute");
    CHECK(h5io_get_f64(f, "/parameters", "Nc", &nc) == 0 && nc == 3.5, "group double attribute");
    CHECK(h5io_get_i64(f, "/parameters", "seed", &seed) == 0 && seed == -42, "group int64 attribute");
    CHECK(h5io_get_str(f, "/parameters", "model", &empty_s) == 0 && empty_s && !empty_s[0], "empty string");
    CHECK(h5io_get_str(f, "/grains/x", "units", &units) == 0 && units && strcmp(units, "d") == 0, "units");
    CHECK(h5io_get_str(f, "/grains/x", "description", &desc) == 0 && desc && strcmp(desc, "x position") == 0,
          "description");
    CHECK(!h5io_has_attr(f, "/grains/frozen", "units") && h5io_has_attr(f, "/grains/frozen", "fnv1a64"),
          "units optional, checksum always");
    CHECK(h5io_exists(f, "/grains/x") && h5io_exists(f, "/contacts") && !h5io_exists(f, "/nope/x"), "exists");

    struct h5io_attr *a = NULL;
    size_t na = 0;
    CHECK(h5io_attrs(f, "/parameters", &a, &na) == 0 && na == 4, "attribute list: %s", h5io_errmsg(f));
    CHECK(na == 4 && strcmp(a[0].name, "Nc") == 0 && a[0].type == H5IO_F64 && a[0].f64 == 3.5 &&
              strcmp(a[1].name, "seed") == 0 && a[1].type == H5IO_I64 && a[1].i64 == -42 &&
              a[2].type == H5IO_STR && strcmp(a[3].name, "theta") == 0 && a[3].f64 == 24.0,
          "attribute list in creation order with values");
    h5io_attrs_free(a, na);
    char **names = NULL;
    size_t nn = 0;
    CHECK(h5io_list(f, "/grains", &names, &nn) == 0 && nn == 4 && strcmp(names[0], "x") == 0 &&
              strcmp(names[3], "frozen") == 0,
          "group members in creation order");
    h5io_names_free(names, nn);

    free(x), free(pos), free(id), free(pair), free(rng), free(fr), free(s), free(units), free(desc);
    free(empty_s);
    h5io_close(f);
done:
    free(cause);
    free(p);
}

static void test_mismatch(void)
{
    char *p = tpath("checkpoint.h5"), *cause = NULL;
    CHECK(write_sample(p, 1, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    h5io *f = h5io_open(p, "test-layout", 0, NULL, &cause);
    CHECK(f != NULL, "open");
    if (!f) goto done;
    double *x = NULL;
    int rc = h5io_read_f64(f, "/grains/x", 1000, &x, NULL);
    char *want = xasprintf("%s: dataset /grains/x: expected 1000 elements, found 10", p);
    CHECK(rc == H5IO_EMISMATCH && has(h5io_errmsg(f), want) && x == NULL, "length mismatch: '%s'",
          h5io_errmsg(f));
    free(want);
    size_t d[2] = {NG, 4};
    void *buf = NULL;
    rc = h5io_read(f, "/grains/pos", H5IO_F64, 2, d, &buf);
    CHECK(rc == H5IO_EMISMATCH &&
              has(h5io_errmsg(f), "dataset /grains/pos: expected shape 10x4 (rank 2), found 10x3"),
          "2-D shape mismatch: '%s'", h5io_errmsg(f));
    rc = h5io_read_f64(f, "/grains/pos", 0, &x, NULL);
    CHECK(rc == H5IO_EMISMATCH && has(h5io_errmsg(f), "found 10x3 (rank 2)"), "rank mismatch: '%s'",
          h5io_errmsg(f));
    int64_t *id = NULL;
    rc = h5io_read_i64(f, "/grains/x", 0, &id, NULL);
    CHECK(rc == H5IO_EMISMATCH && has(h5io_errmsg(f), "/grains/x: expected int64, found float64"),
          "type mismatch: '%s'", h5io_errmsg(f));
    rc = h5io_read_f64(f, "/grains/vz", 0, &x, NULL);
    CHECK(rc == H5IO_ENOTFOUND && has(h5io_errmsg(f), p) && has(h5io_errmsg(f), "/grains/vz: not found"),
          "missing dataset: '%s'", h5io_errmsg(f));
    rc = h5io_read_f64(f, "/nogroup/vz", 0, &x, NULL);
    CHECK(rc == H5IO_ENOTFOUND, "missing group: '%s'", h5io_errmsg(f));
    double v = 0;
    int64_t iv = 0;
    rc = h5io_get_f64(f, "/parameters", "seed", &v);
    CHECK(rc == H5IO_EMISMATCH &&
              has(h5io_errmsg(f), "attribute 'seed' of /parameters: expected float64, found int64"),
          "attribute type mismatch: '%s'", h5io_errmsg(f));
    rc = h5io_get_i64(f, "/parameters", "kn", &iv);
    CHECK(rc == H5IO_ENOTFOUND && has(h5io_errmsg(f), "attribute 'kn' of /parameters: not found"),
          "missing attribute: '%s'", h5io_errmsg(f));
    h5io_close(f);

    f = h5io_open(p, "cohesim-checkpoint", 0, &rc, &cause);
    CHECK(!f && rc == H5IO_EMISMATCH && has(cause, p) &&
              has(cause, "layout is 'test-layout', expected 'cohesim-checkpoint'"),
          "layout mismatch: '%s'", cause);
    free(cause);
    cause = NULL;
    f = h5io_open(p, "test-layout", 1, &rc, &cause);
    CHECK(!f && rc == H5IO_EMISMATCH && has(cause, "version 2 is newer than this reader's 1"),
          "newer version refused: '%s'", cause);
    free(cause);
    cause = NULL;
    char *text = tpath("text.h5");
    FILE *tf = fopen(text, "w");
    fputs("key: value\n", tf);
    fclose(tf);
    f = h5io_open(text, NULL, 0, &rc, &cause);
    CHECK(!f && rc == H5IO_ECORRUPT && has(cause, text) && has(cause, "not an HDF5 file (11 bytes"),
          "not an HDF5 file: '%s'", cause);
    free(cause);
    cause = NULL;
    free(text);

    /* a variable-length string attribute, as h5py and other tools write them, reads too */
    hid_t fid = H5Fopen(p, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t vt = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR);
    H5Tset_size(vt, H5T_VARIABLE);
    const char *note = "written elsewhere";
    hid_t va = H5Acreate2(fid, "note", vt, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(va, vt, &note);
    H5Aclose(va), H5Sclose(sp), H5Tclose(vt), H5Fclose(fid);
    f = h5io_open(p, "test-layout", 0, NULL, &cause);
    char *got = NULL;
    CHECK(f && h5io_get_str(f, "/", "note", &got) == 0 && got && strcmp(got, note) == 0,
          "variable-length string attribute: %s", f ? h5io_errmsg(f) : cause);
    free(got);
    h5io_close(f);
    free(cause);
    cause = NULL;

    char *missing = tpath("absent.h5");
    f = h5io_open(missing, NULL, 0, &rc, &cause);
    CHECK(!f && rc == H5IO_ENOTFOUND && has(cause, missing) && has(cause, "No such file"),
          "missing file: '%s'", cause);
    free(missing);
done:
    free(cause);
    free(p);
}

/* Writer misuse and abandonment never touch the final file. */
static void test_writer_errors(void)
{
    char *p = tpath("keep.h5"), *cause = NULL;
    CHECK(write_sample(p, 3, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    h5io *f = h5io_create(p, "test-layout", 2, &cause);
    double v[3] = {1, 2, 3};
    h5io_write_f64(f, "/a", 3, v, NULL, NULL);
    h5io_close(f); /* abandoned: no commit */
    CHECK(count_temps("keep.h5") == 0, "abandoned writer removes its temporary file");
    f = h5io_create(p, "test-layout", 2, &cause);
    h5io_write_f64(f, "/a", 3, v, NULL, NULL);
    int rc1 = h5io_write_f64(f, "/a", 3, v, NULL, NULL);
    int rc2 = h5io_write_f64(f, "/b", 3, v, NULL, NULL);
    int rc3 = h5io_commit(f);
    CHECK(rc1 == H5IO_EUSAGE && rc2 == rc1 && rc3 == rc1 && has(h5io_errmsg(f), "dataset /a: already exists"),
          "first error is sticky and fails the commit: '%s'", h5io_errmsg(f));
    h5io_close(f);
    CHECK(count_temps("keep.h5") == 0, "failed commit removes its temporary file");
    h5io *r = h5io_open(p, "test-layout", 0, NULL, &cause);
    int64_t gen = -1;
    CHECK(r && h5io_get_i64(r, "/", "generation", &gen) == 0 && gen == 3, "old content kept");
    h5io_close(r);
    free(cause);
    free(p);
}

static void test_truncated(void)
{
    char *p = tpath("full.h5"), *q = tpath("cut.h5"), *cause = NULL;
    CHECK(write_sample(p, 5, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    long size = file_size(p);
    long cuts[] = {0, 1, 8, 47, 100, 512, size / 4, size / 2, (3 * size) / 4, size - 100, size - 8, size - 1};
    int ncut = (int)(sizeof cuts / sizeof cuts[0]), detected = 0;
    for (int i = 0; i < ncut; i++) {
        copy_file(p, q);
        if (truncate(q, cuts[i]) != 0) continue;
        int rc = 0;
        h5io *f = h5io_open(q, "test-layout", 0, &rc, &cause);
        int bad = 0;
        if (f) {
            bad = h5io_verify(f) != 0;
            h5io_close(f);
        } else {
            bad = rc == H5IO_ECORRUPT && has(cause, q);
            if (!bad) printf("cut at %ld: rc %d '%s'\n", cuts[i], rc, cause);
            if (i == 0 || i == ncut / 2 || i == ncut - 1) printf("info cut at %ld: %s\n", cuts[i], cause);
        }
        detected += bad;
        free(cause);
        cause = NULL;
    }
    CHECK(detected == ncut, "%d of %d truncations (file %ld bytes) detected with the path and ECORRUPT",
          detected, ncut, size);
    free(p);
    free(q);
}

/* Everything a reader sees below path, as text: each attribute with its value, each dataset with its
 * type, shape and data checksum (datasets are read, so their own checksums are verified). */
static char *describe(h5io *f, const char *path)
{
    char *out = xstrdup("");
    struct h5io_attr *a = NULL;
    size_t na = 0;
    if (h5io_attrs(f, path, &a, &na) != 0) {
        free(out);
        return xasprintf("<attributes of %s unreadable>", path);
    }
    for (size_t i = 0; i < na; i++) {
        char *t = xasprintf("%s%s@%s=%d:%.17g:%lld:%llu:%s\n", out, path, a[i].name, (int)a[i].type, a[i].f64,
                            (long long)a[i].i64, (unsigned long long)a[i].u64, a[i].str ? a[i].str : "");
        free(out);
        out = t;
    }
    h5io_attrs_free(a, na);
    enum h5io_type ty;
    int r;
    size_t dims[H5IO_MAX_RANK] = {0};
    if (strcmp(path, "/") != 0 && h5io_shape(f, path, &ty, &r, dims) == 0) {
        void *data = NULL;
        size_t d[H5IO_MAX_RANK] = {0};
        int rc = h5io_read(f, path, ty, r, d, &data);
        size_t n = 1;
        for (int k = 0; k < r; k++)
            n *= dims[k];
        uint64_t h = rc == 0 ? h5io_fnv1a64(data, n, ty == H5IO_U8 ? 1 : 8) : 0;
        char *t = xasprintf("%s%s: type %d rank %d %zu %zu rc %d %016llx\n", out, path, (int)ty, r, dims[0],
                            dims[1], rc, (unsigned long long)h);
        free(out);
        free(data);
        return t;
    }
    char **names = NULL;
    size_t nn = 0;
    if (h5io_list(f, path, &names, &nn) != 0) {
        char *t = xasprintf("%s<%s unreadable>\n", out, path);
        free(out);
        return t;
    }
    for (size_t i = 0; i < nn; i++) {
        char *child =
            strcmp(path, "/") == 0 ? xasprintf("/%s", names[i]) : xasprintf("%s/%s", path, names[i]);
        char *sub = describe(f, child);
        char *t = xasprintf("%s%s", out, sub);
        free(out), free(sub), free(child);
        out = t;
    }
    h5io_names_free(names, nn);
    return out;
}

static void test_flipped(void)
{
    char *p = tpath("flip.h5"), *q = tpath("flip2.h5"), *cause = NULL;
    CHECK(write_sample(p, 9, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    /* where the raw data of /grains/x lies (contiguous layout) */
    hid_t fid = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(fid, "/grains/x", H5P_DEFAULT);
    long off = (long)H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(fid);
    CHECK(off > 0, "raw data offset %ld", off);
    int ok_all = 1;
    for (int k = 0; k < NG * 8; k += 13) {
        copy_file(p, q);
        flip_byte(q, off + k);
        h5io *f = h5io_open(q, "test-layout", 0, NULL, &cause);
        double *x = NULL, *pos = NULL;
        size_t d2[2] = {NG, 3};
        int rc = f ? h5io_read_f64(f, "/grains/x", NG, &x, NULL) : -99;
        int ok = f && rc == H5IO_ECORRUPT && has(h5io_errmsg(f), q) &&
                 has(h5io_errmsg(f), "dataset /grains/x: checksum mismatch") && x == NULL &&
                 h5io_read(f, "/grains/pos", H5IO_F64, 2, d2, (void **)&pos) == 0 &&
                 h5io_verify(f) == H5IO_ECORRUPT;
        if (k == 0) printf("info flipped raw byte: %s\n", f ? h5io_errmsg(f) : cause);
        ok_all &= ok;
        free(pos);
        free(cause);
        cause = NULL;
        h5io_close(f);
    }
    CHECK(ok_all, "a flipped byte in raw data fails that dataset's read and verify, not the others");

    /* Every 11th byte of the file flipped in turn (metadata included). Each flip must be detected (open or
     * verify fails: HDF5's metadata checksums, our data checksums) or be harmless: the whole content,
     * every attribute and every dataset's shape and data, reads back exactly as the original. Flips in
     * unused space (HDF5's allocation slack) are the harmless ones. */
    char *orig = NULL;
    h5io *f0 = h5io_open(p, "test-layout", 0, NULL, &cause);
    if (f0) orig = describe(f0, "/");
    h5io_close(f0);
    long size = file_size(p), detected = 0, harmless = 0, damaged = 0;
    for (long o = 0; orig && o < size; o += 11) {
        copy_file(p, q);
        flip_byte(q, o);
        h5io *f = h5io_open(q, "test-layout", 0, NULL, &cause);
        if (!f || h5io_verify(f) != 0) {
            detected++;
        } else {
            char *now = describe(f, "/");
            if (strcmp(now, orig) == 0) {
                harmless++;
            } else {
                if (damaged < 10) printf("FAIL-info flip at %ld changed the content undetected\n", o);
                damaged++;
            }
            free(now);
        }
        free(cause);
        cause = NULL;
        h5io_close(f);
    }
    printf("info single-byte flips across the file (%ld bytes, every 11th): %ld detected, %ld harmless "
           "(unused space), %ld undetected damage\n",
           size, detected, harmless, damaged);
    CHECK(orig && damaged == 0 && detected > harmless, "no flipped byte changed the content undetected (%ld)",
          damaged);
    free(orig);
    free(p);
    free(q);
}

static void test_incomplete(void)
{
    char *p = tpath("inc.h5"), *cause = NULL;
    CHECK(write_sample(p, 2, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    /* remove the marker behind h5io's back, as a writer that died before the end would have left it */
    hid_t fid = H5Fopen(p, H5F_ACC_RDWR, H5P_DEFAULT);
    CHECK(fid >= 0 && H5Adelete(fid, "complete") >= 0, "marker removed");
    H5Fclose(fid);
    int rc = 0;
    h5io *f = h5io_open(p, "test-layout", 0, &rc, &cause);
    CHECK(!f && rc == H5IO_ECORRUPT && has(cause, p) && has(cause, "incomplete file: no 'complete' marker"),
          "missing marker: '%s'", cause);
    free(cause);
    cause = NULL;
    fid = H5Fopen(p, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t s = H5Screate(H5S_SCALAR);
    int64_t zero = 0;
    hid_t a = H5Acreate2(fid, "complete", H5T_STD_I64LE, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, &zero);
    H5Aclose(a);
    H5Sclose(s);
    H5Fclose(fid);
    f = h5io_open(p, "test-layout", 0, &rc, &cause);
    CHECK(!f && rc == H5IO_ECORRUPT, "complete = 0 refused: '%s'", cause);
    free(cause);
    cause = NULL;

    /* a dataset removed after the fact: the count recorded at commit disagrees */
    char *q = tpath("inc2.h5");
    CHECK(write_sample(q, 2, &cause) == 0, "write");
    fid = H5Fopen(q, H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(fid, "/grains/frozen", H5P_DEFAULT);
    H5Fclose(fid);
    f = h5io_open(q, "test-layout", 0, &rc, &cause);
    CHECK(f && h5io_verify(f) == H5IO_ECORRUPT &&
              has(h5io_errmsg(f), "6 datasets found, the writer recorded 7"),
          "missing dataset detected by verify: '%s'", f ? h5io_errmsg(f) : cause);
    h5io_close(f);
    free(cause);
    free(q);
    free(p);
}

/* ---- atomic replacement under SIGKILL ---- */

#define NK 25000 /* 400 kB per file: a write takes long enough to be killed in the middle */

static int write_gen(const char *path, int64_t gen, double *a, int64_t *b)
{
    for (int i = 0; i < NK; i++) {
        a[i] = (double)gen + 0.5 * i;
        b[i] = gen * 7 + i;
    }
    char *cause = NULL;
    h5io *f = h5io_create(path, "test-kill", 1, &cause);
    if (!f) {
        free(cause);
        return -1;
    }
    h5io_set_i64(f, "/", "generation", gen);
    h5io_write_f64(f, "/a", NK, a, NULL, NULL);
    h5io_write_i64(f, "/b", NK, b, NULL, NULL);
    h5io_set_i64(f, "/", "generation_end", gen);
    int rc = h5io_commit(f);
    h5io_close(f);
    return rc;
}

/* Opens, verifies and checks that the file is one whole generation; returns it, or -1. */
static int64_t check_gen(const char *path, double *a, int64_t *b)
{
    char *cause = NULL;
    int64_t gen = -1, gen2 = -2;
    h5io *f = h5io_open(path, "test-kill", 1, NULL, &cause);
    if (!f) {
        printf("kill test: %s\n", cause);
        free(cause);
        return -1;
    }
    size_t d[1] = {NK};
    int ok = h5io_verify(f) == 0 && h5io_get_i64(f, "/", "generation", &gen) == 0 &&
             h5io_get_i64(f, "/", "generation_end", &gen2) == 0 && gen == gen2 &&
             h5io_read_into(f, "/a", H5IO_F64, 1, d, a) == 0 &&
             h5io_read_into(f, "/b", H5IO_I64, 1, d, b) == 0;
    for (int i = 0; ok && i < NK; i += 997)
        ok = a[i] == (double)gen + 0.5 * i && b[i] == gen * 7 + i;
    if (!ok) printf("kill test: generation %lld broken: %s\n", (long long)gen, h5io_errmsg(f));
    h5io_close(f);
    return ok ? gen : -1;
}

static void test_kill(void)
{
    char *p = tpath("killed.h5");
    double *a = xmalloc(NK * sizeof *a);
    int64_t *b = xmalloc(NK * sizeof *b);
    CHECK(write_gen(p, 0, a, b) == 0, "first generation");
    /* Kill moments: uniform in [0.05, 1.2] T, T the time a fresh child takes (fork included) to write 4
     * generations, measured here: fsync latency and process start-up vary by machine and load. */
    double tw = wall_seconds();
    pid_t cal = fork();
    if (cal == 0) {
        for (int64_t g = 1; g <= 4; g++)
            write_gen(p, g, a, b);
        _exit(0);
    }
    waitpid(cal, NULL, 0);
    tw = wall_seconds() - tw;
    int64_t last = check_gen(p, a, b);
    CHECK(last == 4, "calibration writer finished (generation %lld)", (long long)last);
    uint64_t s = 0x9e3779b97f4a7c15ULL; /* fixed seed: the same sequence of kill moments each run */
    int kills = 0, intact = 0, advanced = 0, mid_write = 0;
    double t0 = wall_seconds();
    /* at least 60 kills; more (up to 300) until both outcomes were seen often enough, so that the coverage
     * does not depend on the machine's speed or load */
    int k = 0;
    for (; k < 60 || ((mid_write < 10 || advanced < 5) && k < 300); k++) {
        /* every 60 kills with too few commits between: writes got slower since the calibration (the disk
         * busy with another program's fsyncs), so the moments stretch to match */
        if (k > 0 && k % 60 == 0 && advanced < 5) tw *= 2;
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double u = (double)(s >> 11) * 0x1.0p-53;
        useconds_t delay = (useconds_t)(1e6 * tw * (0.05 + 1.15 * u));
        pid_t pid = fork();
        if (pid == 0) {
            for (int64_t g = last + 1;; g++)
                write_gen(p, g, a, b);
        }
        usleep(delay);
        kill(pid, SIGKILL);
        int st;
        waitpid(pid, &st, 0);
        kills += WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL;
        char *tmp = xasprintf("%s/.killed.h5.tmp.%ld", dir, (long)pid);
        mid_write += file_size(tmp) >= 0; /* killed between creating its temporary file and the rename */
        free(tmp);
        int64_t g = check_gen(p, a, b);
        if (g >= last) intact++;
        if (g > last) advanced++;
        if (g >= 0) last = g;
    }
    double dt = wall_seconds() - t0;
    printf("info kill test: a fresh writer's 4 generations %.1f ms; %d kills in %.2f s, %d in the middle of "
           "a write; final file "
           "intact after %d, with new content after %d\n",
           1e3 * tw, kills, dt, mid_write, intact, advanced);
    CHECK(kills == k, "%d of %d writers killed by SIGKILL", kills, k);
    CHECK(intact == k, "the final file opened, verified and was one whole generation after %d of %d kills",
          intact, k);
    CHECK(mid_write >= 10 && advanced >= 5,
          "kills landed inside writes (%d) and writers committed between (%d)", mid_write, advanced);
    int stale = count_temps("killed.h5");
    int removed = atomic_cleanup_stale(p);
    CHECK(stale > 0 && removed == stale && count_temps("killed.h5") == 0,
          "atomic_cleanup_stale removed the %d stale temporary files of dead writers (%d)", stale, removed);
    free(a);
    free(b);
    free(p);
}

/* ---- write failures ---- */

/* Runs fn(path) in a child (so limits and identities stay there); the child sends back the message of
 * the failure it met and exits 0 when the write failed as it should. Returns the message (or NULL). */
static char *in_child(int (*fn)(const char *, char **), const char *path, int *failed)
{
    int fd[2];
    if (pipe(fd) != 0) return NULL;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        char *cause = NULL;
        int rc = fn(path, &cause);
        if (cause && write(fd[1], cause, strlen(cause)) < 0) _exit(3);
        _exit(rc != 0 ? 0 : 1);
    }
    close(fd[1]);
    char buf[2048];
    size_t n = 0;
    ssize_t r;
    while (n < sizeof buf - 1 && (r = read(fd[0], buf + n, sizeof buf - 1 - n)) > 0)
        n += (size_t)r;
    buf[n] = '\0';
    close(fd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    *failed = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    return xstrdup(buf);
}

/* A 2 MB checkpoint under a 256 KiB file size limit: writes fail with EFBIG, as they would with ENOSPC. */
static int big_write_limited(const char *path, char **cause)
{
    struct rlimit rl = {256 * 1024, 256 * 1024};
    signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &rl);
    size_t n = 262144;
    double *v = xcalloc(n, sizeof *v);
    h5io *f = h5io_create(path, "test-layout", 2, cause);
    if (!f) return -1;
    h5io_write_f64(f, "/grains/x", n, v, "d", NULL);
    int rc = h5io_commit(f);
    if (rc) *cause = xstrdup(h5io_errmsg(f));
    h5io_close(f);
    free(v);
    return rc;
}

static int raw_write_limited(const char *path, char **cause)
{
    struct rlimit rl = {4096, 4096};
    signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &rl);
    char *buf = xcalloc(1, 100000);
    int rc = atomic_write_file(path, buf, 100000, cause);
    free(buf);
    return rc;
}

static int write_unprivileged(const char *path, char **cause)
{
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) {
        *cause = xstrdup("cannot drop privileges");
        return 0;
    }
    double v = 1;
    h5io *f = h5io_create(path, "test-layout", 2, cause);
    if (!f) return -1;
    h5io_write_f64(f, "/x", 1, &v, NULL, NULL);
    int rc = h5io_commit(f);
    h5io_close(f);
    return rc;
}

static void test_write_failures(void)
{
    char *p = tpath("full-disk.h5"), *cause = NULL;
    CHECK(write_sample(p, 4, &cause) == 0, "write");
    free(cause);
    cause = NULL;
    int failed = 0;
    char *msg = in_child(big_write_limited, p, &failed);
    printf("info size-limited write: %s\n", msg);
    CHECK(failed && has(msg, p) && has(msg, "File too large"),
          "write beyond the file size limit reported: '%s'", msg);
    free(msg);
    CHECK(count_temps("full-disk.h5") == 0, "its temporary file removed");
    h5io *f = h5io_open(p, "test-layout", 0, NULL, &cause);
    int64_t gen = 0;
    CHECK(f && h5io_verify(f) == 0 && h5io_get_i64(f, "/", "generation", &gen) == 0 && gen == 4,
          "old file intact after the failed write");
    h5io_close(f);
    free(cause);
    cause = NULL;

    char *raw = tpath("raw.bin");
    msg = in_child(raw_write_limited, raw, &failed);
    CHECK(failed && has(msg, "write ") && has(msg, ".raw.bin.tmp.") && has(msg, "File too large"),
          "atomic_write_file reports the failing write: '%s'", msg);
    CHECK(count_temps("raw.bin") == 0 && file_size(raw) < 0, "nothing left behind");
    free(msg);
    free(raw);
    printf("info a real ENOSPC needs a full file system (a root-only tmpfs mount): tested with RLIMIT_FSIZE "
           "(EFBIG) instead, which takes the same write-failure paths\n");

    /* permission denied: a directory the writer may not write */
    char *sub = tpath("ro"), *rp = tpath("ro/result.h5");
    mkdir(sub, 0755);
    if (geteuid() != 0) chmod(sub, 0555);
    msg = in_child(write_unprivileged, rp, &failed);
    CHECK(failed && has(msg, rp) && has(msg, "Permission denied"), "permission denied reported: '%s'", msg);
    free(msg);
    chmod(sub, 0755);
    free(rp);
    free(sub);
    free(p);
}

/* A checkpoint-sized file: 10,000 grains x 20 arrays + 60,000 contacts (pairs, 3 doubles, flag). */
static void test_checkpoint_size(void)
{
    const size_t n = 10000, nc = 60000;
    char *p = tpath("ckpt.h5"), *cause = NULL;
    double *v = xmalloc(n * sizeof *v), *ct = xmalloc(3 * nc * sizeof *ct);
    int64_t *id = xmalloc(n * sizeof *id), *pair = xmalloc(2 * nc * sizeof *pair);
    uint8_t *flag = xmalloc(nc), *frozen = xmalloc(n);
    for (size_t i = 0; i < n; i++)
        v[i] = 0.001 * (double)i, id[i] = (int64_t)i, frozen[i] = i % 7 == 0;
    for (size_t i = 0; i < nc; i++) {
        pair[2 * i] = (int64_t)(i % n), pair[2 * i + 1] = (int64_t)((i * 31) % n), flag[i] = i & 1;
        for (int k = 0; k < 3; k++)
            ct[3 * i + k] = 1e-3 * (double)i + k;
    }
    static const char *names[18] = {"x",  "y",  "z",  "vx",  "vy",  "vz",  "wx",     "wy",   "wz",
                                    "ax", "ay", "az", "alx", "aly", "alz", "radius", "mass", "inv_inertia"};
    double t0 = wall_seconds();
    h5io *f = h5io_create(p, "test-layout", 1, &cause);
    for (int k = 0; f && k < 18; k++) {
        char *path = xasprintf("/grains/%s", names[k]);
        h5io_write_f64(f, path, n, v, "d", names[k]);
        free(path);
    }
    h5io_write_i64(f, "/grains/id", n, id, "-", "grain id");
    h5io_write_u8(f, "/grains/frozen", n, frozen, "-", "1 for base grains");
    h5io_write_i64_2d(f, "/contacts/pair", nc, 2, pair, "-", "i, j");
    h5io_write_f64_2d(f, "/contacts/xi", nc, 3, ct, "d", "tangential displacement");
    h5io_write_u8(f, "/contacts/flag", nc, flag, "-", NULL);
    for (int k = 0; k < 40; k++) {
        char *name = xasprintf("param%02d", k);
        h5io_set_f64(f, "/parameters", name, k * 0.5);
        free(name);
    }
    int rc = f ? h5io_commit(f) : -1;
    double tw = wall_seconds() - t0;
    CHECK(rc == 0, "checkpoint written: %s", f ? h5io_errmsg(f) : cause);
    h5io_close(f);
    t0 = wall_seconds();
    f = h5io_open(p, "test-layout", 0, NULL, &cause);
    rc = f ? h5io_verify(f) : -1;
    double tr = wall_seconds() - t0;
    CHECK(rc == 0, "checkpoint verified");
    h5io_close(f);
    long size = file_size(p), raw = (long)(n * (18 * 8 + 8 + 1) + nc * (16 + 24 + 1));
    printf("info checkpoint 10000 grains x 20 arrays + 60000 contacts: %ld bytes (raw data %ld), write+fsync "
           "%.1f ms, open+verify %.1f ms\n",
           size, raw, 1e3 * tw, 1e3 * tr);
    CHECK(size >= raw && size < raw + 64 * 1024, "file size %ld within 64 KiB of the raw data %ld", size,
          raw);
    free(v), free(ct), free(id), free(pair), free(flag), free(frozen), free(cause), free(p);
}

int main(void)
{
    const char *t = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/cohesim-h5io-XXXXXX", t && t[0] ? t : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_fnv();
    test_roundtrip();
    test_mismatch();
    test_writer_errors();
    test_truncated();
    test_flipped();
    test_incomplete();
    test_kill();
    test_write_failures();
    test_checkpoint_size();
    char *cmd = xasprintf("rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("could not remove %s\n", dir);
    free(cmd);
    return test_report();
}
