/* h5io.c: see h5io.h. Every HDF5 id opened in a function is closed in that function (the file id lives
 * on the handle), so a file is never left with open objects and H5Fclose really closes it. */
#include "h5io.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic.h"
#include "util.h"

#define FNV_BASIS 0xcbf29ce484222325ULL
#define FNV_PRIME 0x100000001b3ULL
#define CHECKSUM_ATTR "fnv1a64"
#define CHECKSUM_NOTE                                                                                        \
    "fnv1a64 attribute of each dataset: 64-bit FNV-1a of its values as little-endian bytes, C order"

/* The buffer of a writer's in-memory file: HDF5's core driver allocates and grows it through our
 * callbacks (below) and, when the file is closed, hands it to us instead of freeing it. */
struct image {
    void *mem;  /* the closed file's buffer (ours to write and free); NULL until then */
    size_t cap; /* its allocated size (bytes); the file proper is the superblock's end-of-file address */
};

struct h5io {
    hid_t file;         /* -1 once closed */
    hid_t gcpl;         /* writer: group creation list (creation order tracked); -1 for readers */
    char *path;         /* as the caller named it: every message starts with it */
    char *tmp;          /* writer: temporary file (atomic.h); NULL for a reader */
    int tmp_fd;         /* writer: the temporary file, open for writing until the commit; -1 otherwise */
    struct image img;   /* writer: the in-memory file (core driver buffer), ours once HDF5 closes it */
    int committed;      /* writer: h5io_commit succeeded */
    int64_t version;    /* layout_version */
    int64_t n_datasets; /* writer: datasets written so far */
    int rc;             /* writer: first error (sticky); 0 when none */
    int last;           /* code of the last recorded failure */
    char *err;          /* message of the first (writer) or last (reader) failure */
};

/* ---- errors ---- */

/* The HDF5 error stack as one short reason: the system's message when a file-driver call failed
 * ("errno = 28, error message = 'No space left on device'"), else the most specific description. Clears
 * the stack. Fresh memory. */
struct h5reason {
    char first[300];
    char sys[120];
};

static herr_t reason_cb(unsigned n, const H5E_error2_t *e, void *data)
{
    struct h5reason *r = data;
    const char *d = e->desc ? e->desc : "";
    if (n == 0) snprintf(r->first, sizeof r->first, "%s", d);
    const char *m = strstr(d, "error message = '");
    if (m && !r->sys[0]) {
        m += strlen("error message = '");
        const char *q = strchr(m, '\'');
        int len = q ? (int)(q - m) : (int)strlen(m);
        snprintf(r->sys, sizeof r->sys, "%.*s", len, m);
    }
    return 0;
}

static char *h5_reason(void)
{
    struct h5reason r = {{0}, {0}};
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, reason_cb, &r);
    H5Eclear2(H5E_DEFAULT);
    if (r.sys[0]) return xstrdup(r.sys);
    if (r.first[0]) return xasprintf("HDF5: %s", r.first);
    return xstrdup("HDF5 error");
}

/* Record a failure "<path>: <message>" on f and return rc. A writer keeps its first failure. */
__attribute__((format(printf, 3, 4))) static int seterr(h5io *f, int rc, const char *fmt, ...)
{
    if (f->tmp && f->rc) return f->rc;
    va_list ap;
    va_start(ap, fmt);
    char *m = NULL;
    if (vasprintf(&m, fmt, ap) < 0) m = NULL;
    va_end(ap);
    free(f->err);
    f->err = xasprintf("%s: %s", f->path, m ? m : "(no memory for the message)");
    free(m);
    if (f->tmp) f->rc = rc;
    f->last = rc;
    return rc;
}

/* The code of the failure just recorded (never 0). */
static int lastrc(const h5io *f)
{
    return f->last ? f->last : H5IO_EIO;
}

/* seterr with the HDF5 reason appended: "<what>: <reason>". */
static int seterr_h5(h5io *f, int rc, const char *what)
{
    char *why = h5_reason();
    int r = seterr(f, rc, "%s: %s", what, why);
    free(why);
    return r;
}

/* ---- types ---- */

static hid_t mem_type(enum h5io_type t)
{
    switch (t) {
    case H5IO_F64:
        return H5T_NATIVE_DOUBLE;
    case H5IO_I64:
        return H5T_NATIVE_INT64;
    case H5IO_U64:
        return H5T_NATIVE_UINT64;
    case H5IO_U8:
        return H5T_NATIVE_UINT8;
    default:
        return -1;
    }
}

static hid_t file_type(enum h5io_type t)
{
    switch (t) {
    case H5IO_F64:
        return H5T_IEEE_F64LE;
    case H5IO_I64:
        return H5T_STD_I64LE;
    case H5IO_U64:
        return H5T_STD_U64LE;
    case H5IO_U8:
        return H5T_STD_U8LE;
    default:
        return -1;
    }
}

static size_t type_size(enum h5io_type t)
{
    return t == H5IO_U8 ? 1 : 8;
}

static const char *type_name(int t)
{
    switch (t) {
    case H5IO_F64:
        return "float64";
    case H5IO_I64:
        return "int64";
    case H5IO_U64:
        return "uint64";
    case H5IO_U8:
        return "uint8";
    case H5IO_STR:
        return "string";
    default:
        return "an unsupported type";
    }
}

/* Our type of an HDF5 datatype; -1 for anything else (e.g. float32, int32, compound). */
static int classify(hid_t tid)
{
    size_t sz = H5Tget_size(tid);
    switch (H5Tget_class(tid)) {
    case H5T_FLOAT:
        return sz == 8 ? H5IO_F64 : -1;
    case H5T_INTEGER:
        if (sz == 8) return H5Tget_sign(tid) == H5T_SGN_NONE ? H5IO_U64 : H5IO_I64;
        if (sz == 1 && H5Tget_sign(tid) == H5T_SGN_NONE) return H5IO_U8;
        return -1;
    case H5T_STRING:
        return H5IO_STR;
    default:
        return -1;
    }
}

uint64_t h5io_fnv1a64(const void *data, size_t n, size_t elem_size)
{
    const unsigned char *p = data;
    uint64_t h = FNV_BASIS;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    for (size_t i = 0; i < n; i++)
        for (size_t b = elem_size; b-- > 0;) {
            h ^= p[i * elem_size + b];
            h *= FNV_PRIME;
        }
#else
    size_t nb = n * elem_size;
    for (size_t i = 0; i < nb; i++) {
        h ^= p[i];
        h *= FNV_PRIME;
    }
#endif
    return h;
}

/* ---- paths ---- */

static const char *objname(const char *obj)
{
    return (obj && obj[0]) ? obj : "/";
}

/* 1 when every component of path exists as a link (so H5Oopen cannot fail for a missing parent), 0 when
 * one is missing, -1 on an HDF5 failure. */
static int path_exists(hid_t file, const char *path)
{
    if (!path[0] || strcmp(path, "/") == 0) return 1;
    char *p = xstrdup(path);
    int rc = 1;
    for (char *s = p + 1; rc == 1; s++) {
        if (*s != '/' && *s != '\0') continue;
        char c = *s;
        *s = '\0';
        htri_t e = H5Lexists(file, p, H5P_DEFAULT);
        rc = e > 0 ? 1 : (e == 0 ? 0 : -1);
        *s = c;
        if (c == '\0') break;
    }
    free(p);
    if (rc < 0) H5Eclear2(H5E_DEFAULT);
    return rc;
}

/* Create every missing group along path (path itself included). */
static int ensure_group(h5io *f, const char *path)
{
    char *p = xstrdup(path);
    int rc = 0;
    for (char *s = p + 1; *p && rc == 0; s++) {
        if (*s != '/' && *s != '\0') continue;
        char c = *s;
        *s = '\0';
        if (p[0] && strcmp(p, "/") != 0) {
            htri_t e = H5Lexists(f->file, p, H5P_DEFAULT);
            if (e == 0) {
                hid_t g = H5Gcreate2(f->file, p, H5P_DEFAULT, f->gcpl, H5P_DEFAULT);
                if (g < 0) {
                    char *what = xasprintf("group %s: cannot create", p);
                    rc = seterr_h5(f, H5IO_EIO, what);
                    free(what);
                } else {
                    H5Gclose(g);
                }
            } else if (e < 0) {
                char *what = xasprintf("group %s: cannot look up", p);
                rc = seterr_h5(f, H5IO_EIO, what);
                free(what);
            }
        }
        *s = c;
        if (c == '\0') break;
    }
    free(p);
    return rc;
}

/* Create the parent groups of dataset path. */
static int ensure_parent(h5io *f, const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash || slash == path) return 0;
    char *parent = xasprintf("%.*s", (int)(slash - path), path);
    int rc = ensure_group(f, parent);
    free(parent);
    return rc;
}

/* ---- attributes (low level; obj is an open HDF5 object) ---- */

/* Write scalar attribute name of type ftype from v (memory type mtype), replacing an existing one. */
static herr_t put_attr(hid_t obj, const char *name, hid_t ftype, hid_t mtype, const void *v)
{
    herr_t rc = -1;
    hid_t space = -1, a = -1;
    htri_t e = H5Aexists(obj, name);
    if (e < 0 || (e > 0 && H5Adelete(obj, name) < 0)) goto fail;
    if ((space = H5Screate(H5S_SCALAR)) < 0) goto fail;
    if ((a = H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT)) < 0) goto fail;
    if (H5Awrite(a, mtype, v) < 0) goto fail;
    rc = 0;
fail:
    if (a >= 0) H5Aclose(a);
    if (space >= 0) H5Sclose(space);
    return rc;
}

static herr_t put_str(hid_t obj, const char *name, const char *v)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return -1;
    herr_t rc = -1;
    if (H5Tset_size(t, strlen(v) + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
        H5Tset_cset(t, H5T_CSET_UTF8) < 0)
        goto fail;
    rc = put_attr(obj, name, t, t, v);
fail:
    H5Tclose(t);
    return rc;
}

/* ---- writing ---- */

/* File access list: close strongly (no object can keep the file open behind our back) and, where the
 * library has the switch (1.10.7+), no file locks: our files are never written in place, and locks
 * fail on some cluster file systems. writing: pin the format to HDF5 1.8's (checksummed metadata). */
static hid_t make_fapl(int writing)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0) return -1;
    H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
    if (writing) H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
#if H5_VERSION_GE(1, 10, 7)
    H5Pset_file_locking(fapl, 0, 1);
#endif
    return fapl;
}

/* Growth step of the in-memory file image of a writer (HDF5 core driver): 1 MiB. */
#define CORE_INCREMENT ((size_t)1 << 20)

/* File image callbacks (H5Pset_file_image_callbacks): the C library's functions, except that the buffer
 * of a file being closed is kept in the writer's struct image (udata) for h5io_commit to write out.
 * udata is the handle's own struct image, shared by every copy of the property list (it outlives them:
 * the file is closed before the handle is freed). */
static void *image_malloc(size_t n, H5FD_file_image_op_t op, void *udata)
{
    (void)op, (void)udata;
    return malloc(n);
}

static void *image_memcpy(void *dst, const void *src, size_t n, H5FD_file_image_op_t op, void *udata)
{
    (void)op, (void)udata;
    return memcpy(dst, src, n);
}

static void *image_realloc(void *p, size_t n, H5FD_file_image_op_t op, void *udata)
{
    struct image *im = udata;
    void *q = realloc(p, n);
    if (q && op == H5FD_FILE_IMAGE_OP_FILE_RESIZE) im->cap = n;
    return q;
}

static herr_t image_free(void *p, H5FD_file_image_op_t op, void *udata)
{
    struct image *im = udata;
    if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && !im->mem)
        im->mem = p;
    else
        free(p);
    return 0;
}

static void *image_udata_copy(void *udata)
{
    return udata;
}

static herr_t image_udata_free(void *udata)
{
    (void)udata;
    return 0;
}

/* Length of the HDF5 file in a closed writer's buffer: the end-of-file address of its superblock
 * (version 2, which the V18 format bounds give: signature 8 bytes, version, size of offsets, size of
 * lengths, flags, then base, extension, end-of-file and root addresses of 8 bytes each; HDF5 file format
 * specification, "Superblock"), i.e. what HDF5's own file driver would truncate the file to at close.
 * 0 when the buffer does not hold such a superblock. */
static size_t image_length(const struct image *im)
{
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    const unsigned char *b = im->mem;
    if (!b || im->cap < 48 || memcmp(b, sig, 8) != 0 || (b[8] != 2 && b[8] != 3) || b[9] != 8) return 0;
    uint64_t base = 0, eof = 0;
    for (int k = 7; k >= 0; k--) {
        base = base << 8 | b[12 + k];
        eof = eof << 8 | b[28 + k];
    }
    if (base != 0 || eof < 48 || eof > im->cap) return 0;
    return (size_t)eof;
}

h5io *h5io_create(const char *path, const char *layout, int64_t layout_version, char **cause)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5io *f = xcalloc(1, sizeof *f);
    f->file = f->gcpl = -1;
    f->tmp_fd = -1;
    f->path = xstrdup(path);
    f->tmp = atomic_begin(path);
    f->version = layout_version;
    hid_t fapl = make_fapl(1), fcpl = H5Pcreate(H5P_FILE_CREATE);
    f->gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (fapl < 0 || fcpl < 0 || f->gcpl < 0) {
        seterr_h5(f, H5IO_EIO, "cannot set up HDF5 property lists");
        goto fail;
    }
    /* The file is built in memory (core driver, no backing store) and written by h5io_commit with plain
     * write(2): HDF5 never meets a failing write, so a full disk cannot reach its close path (in HDF5
     * 1.10.8 a file whose close fails on a write error stays half-destroyed in the ID table, and the
     * library's exit handler then crashes, SIGSEGV). The temporary file is created now, so an unwritable
     * directory is reported here, as before. */
    H5FD_file_image_callbacks_t cb = {image_malloc,     image_memcpy,     image_realloc, image_free,
                                      image_udata_copy, image_udata_free, &f->img};
    if (H5Pset_fapl_core(fapl, CORE_INCREMENT, 0) < 0 || H5Pset_file_image_callbacks(fapl, &cb) < 0) {
        seterr_h5(f, H5IO_EIO, "cannot select the in-memory HDF5 driver");
        goto fail;
    }
    f->tmp_fd = open(f->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (f->tmp_fd < 0) {
        seterr(f, H5IO_EIO, "cannot create %s: %s", f->tmp, strerror(errno));
        goto fail;
    }
    /* the root group is made from fcpl (a group creation list too) */
    unsigned order = H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED;
    H5Pset_link_creation_order(fcpl, order);
    H5Pset_attr_creation_order(fcpl, order);
    H5Pset_link_creation_order(f->gcpl, order);
    H5Pset_attr_creation_order(f->gcpl, order);
    f->file = H5Fcreate(f->tmp, H5F_ACC_TRUNC, fcpl, fapl);
    if (f->file < 0) {
        char *what = xasprintf("cannot create %s", f->tmp);
        seterr_h5(f, H5IO_EIO, what);
        free(what);
        goto fail;
    }
    h5io_set_str(f, "/", "layout", layout);
    h5io_set_i64(f, "/", "layout_version", layout_version);
    h5io_set_str(f, "/", "h5io_checksum", CHECKSUM_NOTE);
    if (f->rc) goto fail;
    H5Pclose(fapl);
    H5Pclose(fcpl);
    return f;
fail:
    *cause = xstrdup(f->err ? f->err : "h5io_create failed");
    if (fapl >= 0) H5Pclose(fapl);
    if (fcpl >= 0) H5Pclose(fcpl);
    h5io_close(f);
    return NULL;
}

static int writable(h5io *f, const char *what)
{
    if (!f->tmp || f->committed || f->file < 0)
        return seterr(f, H5IO_EUSAGE, "%s: the file is not open for writing", what);
    return f->rc;
}

int h5io_group(h5io *f, const char *path, const char *description)
{
    int rc = writable(f, path);
    if (rc) return rc;
    if ((rc = ensure_group(f, path)) != 0) return rc;
    if (description) return h5io_set_str(f, path, "description", description);
    return 0;
}

int h5io_write(h5io *f, const char *path, enum h5io_type type, int rank, const size_t *dims, const void *data,
               const char *units, const char *description)
{
    int rc = writable(f, path);
    if (rc) return rc;
    if (rank < 1 || rank > H5IO_MAX_RANK || mem_type(type) < 0)
        return seterr(f, H5IO_EUSAGE, "dataset %s: rank %d or type %s not supported", path, rank,
                      type_name(type));
    hsize_t hd[H5IO_MAX_RANK];
    size_t n = 1;
    for (int k = 0; k < rank; k++) {
        hd[k] = dims[k];
        if (dims[k] && n > SIZE_MAX / dims[k])
            return seterr(f, H5IO_EUSAGE, "dataset %s: dimensions overflow", path);
        n *= dims[k];
    }
    if (n > 0 && !data) return seterr(f, H5IO_EUSAGE, "dataset %s: no data", path);
    if ((rc = ensure_parent(f, path)) != 0) return rc;
    if (path_exists(f->file, path) != 0) return seterr(f, H5IO_EUSAGE, "dataset %s: already exists", path);

    hid_t space = -1, dcpl = -1, d = -1;
    if ((space = H5Screate_simple(rank, hd, NULL)) < 0 || (dcpl = H5Pcreate(H5P_DATASET_CREATE)) < 0) {
        rc = seterr_h5(f, H5IO_EIO, "cannot make a dataspace");
        goto fail;
    }
    /* contiguous, written once: no fill values (they would double the writing) */
    H5Pset_layout(dcpl, H5D_CONTIGUOUS);
    H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
    if ((d = H5Dcreate2(f->file, path, file_type(type), space, H5P_DEFAULT, dcpl, H5P_DEFAULT)) < 0) {
        char *what = xasprintf("dataset %s: cannot create", path);
        rc = seterr_h5(f, H5IO_EIO, what);
        free(what);
        goto fail;
    }
    if (n > 0 && H5Dwrite(d, mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
        char *what = xasprintf("dataset %s: cannot write %zu values", path, n);
        rc = seterr_h5(f, H5IO_EIO, what);
        free(what);
        goto fail;
    }
    uint64_t sum = h5io_fnv1a64(data, n, type_size(type));
    if (put_attr(d, CHECKSUM_ATTR, H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum) < 0 ||
        (units && put_str(d, "units", units) < 0) ||
        (description && put_str(d, "description", description) < 0)) {
        char *what = xasprintf("dataset %s: cannot write its attributes", path);
        rc = seterr_h5(f, H5IO_EIO, what);
        free(what);
        goto fail;
    }
    f->n_datasets++;
    rc = 0;
fail:
    if (d >= 0) H5Dclose(d);
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    return rc;
}

int h5io_write_f64(h5io *f, const char *path, size_t n, const double *v, const char *units, const char *desc)
{
    return h5io_write(f, path, H5IO_F64, 1, &n, v, units, desc);
}

int h5io_write_f64_2d(h5io *f, const char *path, size_t rows, size_t cols, const double *v, const char *units,
                      const char *desc)
{
    size_t dims[2] = {rows, cols};
    return h5io_write(f, path, H5IO_F64, 2, dims, v, units, desc);
}

int h5io_write_i64(h5io *f, const char *path, size_t n, const int64_t *v, const char *units, const char *desc)
{
    return h5io_write(f, path, H5IO_I64, 1, &n, v, units, desc);
}

int h5io_write_i64_2d(h5io *f, const char *path, size_t rows, size_t cols, const int64_t *v,
                      const char *units, const char *desc)
{
    size_t dims[2] = {rows, cols};
    return h5io_write(f, path, H5IO_I64, 2, dims, v, units, desc);
}

int h5io_write_u64(h5io *f, const char *path, size_t n, const uint64_t *v, const char *units,
                   const char *desc)
{
    return h5io_write(f, path, H5IO_U64, 1, &n, v, units, desc);
}

int h5io_write_u8(h5io *f, const char *path, size_t n, const uint8_t *v, const char *units, const char *desc)
{
    return h5io_write(f, path, H5IO_U8, 1, &n, v, units, desc);
}

/* Set one attribute on obj (created as a group when missing): put(o) does the HDF5 part. */
static int set_attr(h5io *f, const char *obj, const char *name, enum h5io_type t, const void *v)
{
    obj = objname(obj);
    int rc = writable(f, obj);
    if (rc) return rc;
    if (strcmp(obj, "/") != 0 && path_exists(f->file, obj) != 1 && (rc = ensure_group(f, obj)) != 0)
        return rc;
    hid_t o = H5Oopen(f->file, obj, H5P_DEFAULT);
    herr_t e = -1;
    if (o >= 0) {
        if (t == H5IO_STR)
            e = put_str(o, name, v);
        else
            e = put_attr(o, name, file_type(t), mem_type(t), v);
        H5Oclose(o);
    }
    if (e < 0) {
        char *what = xasprintf("attribute '%s' of %s: cannot write", name, obj);
        rc = seterr_h5(f, H5IO_EIO, what);
        free(what);
    }
    return rc;
}

int h5io_set_f64(h5io *f, const char *obj, const char *name, double v)
{
    return set_attr(f, obj, name, H5IO_F64, &v);
}

int h5io_set_i64(h5io *f, const char *obj, const char *name, int64_t v)
{
    return set_attr(f, obj, name, H5IO_I64, &v);
}

int h5io_set_str(h5io *f, const char *obj, const char *name, const char *v)
{
    return set_attr(f, obj, name, H5IO_STR, v ? v : "");
}

/* Write n bytes of buf to fd (the whole of it, retrying short writes and EINTR); -1 with errno set. */
static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

int h5io_commit(h5io *f)
{
    int rc = writable(f, "commit");
    char *cause = NULL;
    if (rc) goto fail;
    /* The marker that vouches for the datasets goes into the file last. */
    int64_t one = 1;
    hid_t root = H5Oopen(f->file, "/", H5P_DEFAULT);
    herr_t e = root < 0 ? -1 : put_attr(root, "n_datasets", H5T_STD_I64LE, H5T_NATIVE_INT64, &f->n_datasets);
    if (e >= 0) e = put_attr(root, "complete", H5T_STD_I64LE, H5T_NATIVE_INT64, &one);
    if (root >= 0) H5Oclose(root);
    if (e < 0) {
        rc = seterr_h5(f, H5IO_EIO, "cannot write the complete marker");
        goto fail;
    }
    /* Closing flushes every cached metadata object into the in-memory file (no I/O can fail here) and
     * hands its buffer to image_free. */
    herr_t c = H5Fclose(f->file);
    f->file = -1;
    if (c < 0) {
        rc = seterr_h5(f, H5IO_EIO, "cannot close");
        goto fail;
    }
    size_t len = image_length(&f->img);
    if (len == 0) {
        rc = seterr(f, H5IO_EIO, "the in-memory file has no HDF5 superblock of version 2 or 3");
        goto fail;
    }
    if (write_all(f->tmp_fd, f->img.mem, len) != 0) {
        rc = seterr(f, H5IO_EIO, "write %s: %s", f->tmp, strerror(errno));
        goto fail;
    }
    free(f->img.mem);
    f->img.mem = NULL;
    int fd = f->tmp_fd;
    f->tmp_fd = -1;
    if (close(fd) != 0) { /* NFS and others report a failed write-back here */
        rc = seterr(f, H5IO_EIO, "close %s: %s", f->tmp, strerror(errno));
        goto fail;
    }
    if (atomic_commit(f->tmp, f->path, &cause) != 0) { /* fsync, rename, fsync dir; unlinks tmp on failure */
        rc = seterr(f, H5IO_EIO, "%s", cause);
        goto fail;
    }
    f->committed = 1;
    return 0;
fail:
    free(cause);
    if (f->tmp && !f->committed) {
        if (f->file >= 0) H5Fclose(f->file);
        f->file = -1;
        if (f->tmp_fd >= 0) close(f->tmp_fd);
        f->tmp_fd = -1;
        free(f->img.mem);
        f->img.mem = NULL;
        H5Eclear2(H5E_DEFAULT);
        atomic_abort(f->tmp);
    }
    return rc;
}

/* ---- reading ---- */

static int get_attr_raw(h5io *f, const char *obj, const char *name, enum h5io_type want, void *v);

h5io *h5io_open(const char *path, const char *layout, int64_t max_version, int *rcp, char **cause)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5io *f = xcalloc(1, sizeof *f);
    f->file = f->gcpl = -1;
    f->tmp_fd = -1;
    f->path = xstrdup(path);
    int rc = 0;
    char *lay = NULL;
    hid_t fapl = -1;
    struct stat st;
    /* The system's reason first: HDF5 would only say "unable to open file". Then the signature: h5io
     * files have no user block, so an HDF5 file of ours starts with it (HDF5 format spec, superblock). */
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8] = {0};
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0 || fstat(fd, &st) != 0) {
        rc = seterr(f, errno == ENOENT ? H5IO_ENOTFOUND : H5IO_EIO, "%s", strerror(errno));
        if (fd >= 0) close(fd);
        goto fail;
    }
    ssize_t got = pread(fd, head, sizeof head, 0);
    close(fd);
    if (got != (ssize_t)sizeof head || memcmp(head, sig, sizeof sig) != 0) {
        rc = seterr(f, H5IO_ECORRUPT, "not an HDF5 file (%lld bytes; truncated, or not written by dem)",
                    (long long)st.st_size);
        goto fail;
    }
    if ((fapl = make_fapl(0)) < 0 || (f->file = H5Fopen(path, H5F_ACC_RDONLY, fapl)) < 0) {
        rc = seterr_h5(f, H5IO_ECORRUPT, "damaged or truncated HDF5 file");
        goto fail;
    }
    if ((rc = h5io_get_str(f, "/", "layout", &lay)) != 0) {
        rc = seterr(f, rc == H5IO_ENOTFOUND ? H5IO_EMISMATCH : rc,
                    "no root attribute 'layout': not a dem file");
        goto fail;
    }
    if (layout && strcmp(lay, layout) != 0) {
        rc = seterr(f, H5IO_EMISMATCH, "layout is '%s', expected '%s'", lay, layout);
        goto fail;
    }
    if ((rc = h5io_get_i64(f, "/", "layout_version", &f->version)) != 0) goto fail;
    if (max_version > 0 && f->version > max_version) {
        rc = seterr(f, H5IO_EMISMATCH, "layout '%s' version %lld is newer than this reader's %lld", lay,
                    (long long)f->version, (long long)max_version);
        goto fail;
    }
    int64_t complete = 0;
    if (!h5io_has_attr(f, "/", "complete") || h5io_get_i64(f, "/", "complete", &complete) != 0 ||
        complete != 1) {
        rc = seterr(f, H5IO_ECORRUPT, "incomplete file: no 'complete' marker (the writer did not finish)");
        goto fail;
    }
    free(lay);
    H5Pclose(fapl);
    return f;
fail:
    if (rcp) *rcp = rc;
    *cause = xstrdup(f->err ? f->err : "h5io_open failed");
    free(lay);
    if (fapl >= 0) H5Pclose(fapl);
    h5io_close(f);
    return NULL;
}

int64_t h5io_layout_version(const h5io *f)
{
    return f->version;
}

int h5io_exists(h5io *f, const char *path)
{
    return f->file >= 0 && path_exists(f->file, objname(path)) == 1;
}

/* Open object obj; on failure an error (not found / HDF5) on f and -1. */
static hid_t open_obj(h5io *f, const char *obj, const char *kind)
{
    if (f->file < 0) {
        seterr(f, H5IO_EUSAGE, "%s %s: the file is not open", kind, obj);
        return -1;
    }
    if (path_exists(f->file, obj) != 1) {
        seterr(f, H5IO_ENOTFOUND, "%s %s: not found", kind, obj);
        return -1;
    }
    hid_t o = H5Oopen(f->file, obj, H5P_DEFAULT);
    if (o < 0) {
        char *what = xasprintf("%s %s: cannot open", kind, obj);
        seterr_h5(f, H5IO_ECORRUPT, what);
        free(what);
    }
    return o;
}

int h5io_has_attr(h5io *f, const char *obj, const char *name)
{
    obj = objname(obj);
    if (f->file < 0 || path_exists(f->file, obj) != 1) return 0;
    hid_t o = H5Oopen(f->file, obj, H5P_DEFAULT);
    if (o < 0) {
        H5Eclear2(H5E_DEFAULT);
        return 0;
    }
    htri_t e = H5Aexists(o, name);
    H5Oclose(o);
    if (e < 0) H5Eclear2(H5E_DEFAULT);
    return e > 0;
}

/* Open dataset path and describe it: our type (or -1), rank, dims. */
static hid_t open_dataset(h5io *f, const char *path, int *type, int *rank, hsize_t hd[H5IO_MAX_RANK])
{
    hid_t d = open_obj(f, path, "dataset"), t = -1, s = -1;
    if (d < 0) return -1;
    if (H5Iget_type(d) != H5I_DATASET) {
        seterr(f, H5IO_EMISMATCH, "dataset %s: is not a dataset", path);
        goto fail;
    }
    if ((t = H5Dget_type(d)) < 0 || (s = H5Dget_space(d)) < 0) {
        char *what = xasprintf("dataset %s: cannot read its header", path);
        seterr_h5(f, H5IO_ECORRUPT, what);
        free(what);
        goto fail;
    }
    *type = classify(t);
    *rank = H5Sget_simple_extent_ndims(s);
    if (*rank < 0 || *rank > H5IO_MAX_RANK) {
        seterr(f, H5IO_EMISMATCH, "dataset %s: rank %d not supported", path, *rank);
        goto fail;
    }
    H5Sget_simple_extent_dims(s, hd, NULL);
    H5Tclose(t);
    H5Sclose(s);
    return d;
fail:
    if (t >= 0) H5Tclose(t);
    if (s >= 0) H5Sclose(s);
    H5Oclose(d);
    return -1;
}

int h5io_shape(h5io *f, const char *path, enum h5io_type *type, int *rank, size_t dims[H5IO_MAX_RANK])
{
    hsize_t hd[H5IO_MAX_RANK];
    int t, r;
    hid_t d = open_dataset(f, path, &t, &r, hd);
    if (d < 0) return lastrc(f);
    H5Dclose(d);
    if (t < 0) return seterr(f, H5IO_EMISMATCH, "dataset %s: unsupported type", path);
    *type = (enum h5io_type)t;
    *rank = r;
    for (int k = 0; k < r; k++)
        dims[k] = (size_t)hd[k];
    return 0;
}

/* "1000" for rank 1, "1000x3" otherwise, into buf; any0: a 0 means "any length" and prints as "*". */
static void shape_str(char *buf, size_t n, int rank, const hsize_t *hd, int any0)
{
    size_t off = 0;
    buf[0] = '\0';
    for (int k = 0; k < rank && off < n; k++) {
        if (any0 && hd[k] == 0)
            off += (size_t)snprintf(buf + off, n - off, "%s*", k ? "x" : "");
        else
            off += (size_t)snprintf(buf + off, n - off, "%s%llu", k ? "x" : "", (unsigned long long)hd[k]);
    }
}

/* The reader behind h5io_read and h5io_read_into: checks and reads dataset path. exact: dims must match
 * and buf receives the data; else dims[k] == 0 is free, *out receives fresh memory. */
static int read_dataset(h5io *f, const char *path, enum h5io_type type, int rank, size_t *dims, int exact,
                        void *buf, void **out)
{
    hsize_t hd[H5IO_MAX_RANK];
    int t, r, rc;
    void *mem = NULL;
    hid_t d = open_dataset(f, path, &t, &r, hd);
    if (d < 0) return lastrc(f);
    if (t != (int)type) {
        rc = seterr(f, H5IO_EMISMATCH, "dataset %s: expected %s, found %s", path, type_name(type),
                    type_name(t));
        goto fail;
    }
    hsize_t want[H5IO_MAX_RANK] = {0};
    for (int k = 0; k < rank && k < H5IO_MAX_RANK; k++)
        want[k] = dims[k];
    int shape_ok = (r == rank);
    for (int k = 0; shape_ok && k < rank; k++)
        if ((exact || dims[k] != 0) && want[k] != hd[k]) shape_ok = 0;
    if (!shape_ok) {
        char ws[96], fs[96];
        shape_str(ws, sizeof ws, rank, want, !exact);
        shape_str(fs, sizeof fs, r, hd, 0);
        if (rank == 1 && r == 1)
            rc = seterr(f, H5IO_EMISMATCH, "dataset %s: expected %s elements, found %s", path, ws, fs);
        else
            rc = seterr(f, H5IO_EMISMATCH, "dataset %s: expected shape %s (rank %d), found %s (rank %d)",
                        path, ws, rank, r ? fs : "scalar", r);
        goto fail;
    }
    size_t n = 1;
    for (int k = 0; k < r; k++)
        n *= (size_t)hd[k];
    mem = exact ? buf : (n ? xmalloc(n * type_size(type)) : NULL);
    if (n > 0 && H5Dread(d, mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, mem) < 0) {
        char *what = xasprintf("dataset %s: cannot read", path);
        rc = seterr_h5(f, H5IO_ECORRUPT, what);
        free(what);
        goto fail;
    }
    uint64_t stored, got = h5io_fnv1a64(mem, n, type_size(type));
    H5Dclose(d);
    d = -1;
    if (!h5io_has_attr(f, path, CHECKSUM_ATTR)) {
        rc = seterr(f, H5IO_ECORRUPT, "dataset %s: no %s checksum attribute", path, CHECKSUM_ATTR);
        goto fail;
    }
    if ((rc = get_attr_raw(f, path, CHECKSUM_ATTR, H5IO_U64, &stored)) != 0) goto fail;
    if (stored != got) {
        rc = seterr(f, H5IO_ECORRUPT,
                    "dataset %s: checksum mismatch (stored 0x%016llx, computed 0x%016llx): file corrupt",
                    path, (unsigned long long)stored, (unsigned long long)got);
        goto fail;
    }
    if (!exact) {
        for (int k = 0; k < r; k++)
            dims[k] = (size_t)hd[k];
        *out = mem;
    }
    return 0;
fail:
    if (d >= 0) H5Dclose(d);
    if (!exact) free(mem);
    return rc;
}

int h5io_read(h5io *f, const char *path, enum h5io_type type, int rank, size_t *dims, void **out)
{
    if (rank < 1 || rank > H5IO_MAX_RANK || mem_type(type) < 0)
        return seterr(f, H5IO_EUSAGE, "dataset %s: rank %d or type %s not supported", path, rank,
                      type_name(type));
    return read_dataset(f, path, type, rank, dims, 0, NULL, out);
}

int h5io_read_into(h5io *f, const char *path, enum h5io_type type, int rank, const size_t *dims, void *buf)
{
    if (rank < 1 || rank > H5IO_MAX_RANK || mem_type(type) < 0)
        return seterr(f, H5IO_EUSAGE, "dataset %s: rank %d or type %s not supported", path, rank,
                      type_name(type));
    size_t d[H5IO_MAX_RANK];
    memcpy(d, dims, (size_t)rank * sizeof *d);
    return read_dataset(f, path, type, rank, d, 1, buf, NULL);
}

static int read_1d(h5io *f, const char *path, enum h5io_type t, size_t n, void **out, size_t *n_out)
{
    size_t dims[1] = {n};
    int rc = h5io_read(f, path, t, 1, dims, out);
    if (rc == 0 && n_out) *n_out = dims[0];
    return rc;
}

int h5io_read_f64(h5io *f, const char *path, size_t n, double **out, size_t *n_out)
{
    return read_1d(f, path, H5IO_F64, n, (void **)out, n_out);
}

int h5io_read_i64(h5io *f, const char *path, size_t n, int64_t **out, size_t *n_out)
{
    return read_1d(f, path, H5IO_I64, n, (void **)out, n_out);
}

int h5io_read_u64(h5io *f, const char *path, size_t n, uint64_t **out, size_t *n_out)
{
    return read_1d(f, path, H5IO_U64, n, (void **)out, n_out);
}

int h5io_read_u8(h5io *f, const char *path, size_t n, uint8_t **out, size_t *n_out)
{
    return read_1d(f, path, H5IO_U8, n, (void **)out, n_out);
}

/* Read scalar attribute name of obj as want (F64: float class; I64/U64: integer class; STR: string into
 * a fresh char *). */
static int get_attr_raw(h5io *f, const char *obj, const char *name, enum h5io_type want, void *v)
{
    obj = objname(obj);
    int rc = 0, cls;
    hid_t o = open_obj(f, obj, "object"), a = -1, t = -1, s = -1, mt = -1;
    char *str = NULL;
    if (o < 0) return lastrc(f);
    htri_t e = H5Aexists(o, name);
    if (e <= 0) {
        H5Eclear2(H5E_DEFAULT);
        rc = seterr(f, H5IO_ENOTFOUND, "attribute '%s' of %s: not found", name, obj);
        goto fail;
    }
    if ((a = H5Aopen(o, name, H5P_DEFAULT)) < 0 || (t = H5Aget_type(a)) < 0 || (s = H5Aget_space(a)) < 0) {
        char *what = xasprintf("attribute '%s' of %s: cannot open", name, obj);
        rc = seterr_h5(f, H5IO_ECORRUPT, what);
        free(what);
        goto fail;
    }
    cls = classify(t);
    if (H5Sget_simple_extent_npoints(s) != 1) {
        rc = seterr(f, H5IO_EMISMATCH, "attribute '%s' of %s: not a scalar", name, obj);
        goto fail;
    }
    int ok =
        (want == H5IO_F64 && cls == H5IO_F64) || (want == H5IO_STR && cls == H5IO_STR) ||
        ((want == H5IO_I64 || want == H5IO_U64) && (cls == H5IO_I64 || cls == H5IO_U64 || cls == H5IO_U8));
    if (!ok) {
        rc = seterr(f, H5IO_EMISMATCH, "attribute '%s' of %s: expected %s, found %s", name, obj,
                    type_name(want), type_name(cls));
        goto fail;
    }
    herr_t r;
    if (want != H5IO_STR) {
        r = H5Aread(a, mem_type(want), v);
    } else if (H5Tis_variable_str(t) > 0) {
        char *vs = NULL;
        mt = H5Tcopy(t); /* same character set: HDF5 does not convert ASCII <-> UTF-8 */
        r = H5Aread(a, mt, &vs);
        if (r >= 0) {
            str = xstrdup(vs ? vs : "");
            H5free_memory(vs);
        }
    } else {
        size_t sz = H5Tget_size(t);
        mt = H5Tcopy(t);
        str = xcalloc(sz + 1, 1);
        r = H5Aread(a, mt, str);
    }
    if (r < 0) {
        char *what = xasprintf("attribute '%s' of %s: cannot read", name, obj);
        rc = seterr_h5(f, H5IO_ECORRUPT, what);
        free(what);
        goto fail;
    }
    if (want == H5IO_STR) {
        *(char **)v = str;
        str = NULL;
    }
fail:
    free(str);
    if (mt >= 0) H5Tclose(mt);
    if (s >= 0) H5Sclose(s);
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    H5Oclose(o);
    return rc;
}

int h5io_get_f64(h5io *f, const char *obj, const char *name, double *v)
{
    double x;
    int rc = get_attr_raw(f, obj, name, H5IO_F64, &x);
    if (rc == 0) *v = x;
    return rc;
}

int h5io_get_i64(h5io *f, const char *obj, const char *name, int64_t *v)
{
    int64_t x;
    int rc = get_attr_raw(f, obj, name, H5IO_I64, &x);
    if (rc == 0) *v = x;
    return rc;
}

int h5io_get_str(h5io *f, const char *obj, const char *name, char **v)
{
    return get_attr_raw(f, obj, name, H5IO_STR, v);
}

/* Names collected by an iteration callback. */
struct names {
    char **v;
    size_t n, cap;
};

static void names_add(struct names *s, const char *name)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 16;
        s->v = xrealloc(s->v, s->cap * sizeof *s->v);
    }
    s->v[s->n++] = xstrdup(name);
}

void h5io_names_free(char **names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

static herr_t attr_name_cb(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)loc;
    (void)info;
    names_add(data, name);
    return 0;
}

int h5io_attrs(h5io *f, const char *obj, struct h5io_attr **out, size_t *n)
{
    obj = objname(obj);
    struct names s = {NULL, 0, 0};
    struct h5io_attr *a = NULL;
    size_t i = 0;
    int rc = 0;
    hid_t o = open_obj(f, obj, "object");
    if (o < 0) return lastrc(f);
    if (H5Aiterate2(o, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, attr_name_cb, &s) < 0) {
        H5Eclear2(H5E_DEFAULT); /* creation order not tracked: name order */
        h5io_names_free(s.v, s.n);
        s = (struct names){NULL, 0, 0};
        if (H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, NULL, attr_name_cb, &s) < 0) {
            char *what = xasprintf("object %s: cannot list attributes", obj);
            rc = seterr_h5(f, H5IO_ECORRUPT, what);
            free(what);
            goto fail;
        }
    }
    H5Oclose(o);
    o = -1;
    a = xcalloc(s.n ? s.n : 1, sizeof *a);
    for (i = 0; i < s.n; i++) {
        a[i].name = s.v[i];
        s.v[i] = NULL;
        hid_t ao = H5Aopen_by_name(f->file, obj, a[i].name, H5P_DEFAULT, H5P_DEFAULT);
        hid_t t = ao >= 0 ? H5Aget_type(ao) : -1;
        int cls = t >= 0 ? classify(t) : -1;
        if (t >= 0) H5Tclose(t);
        if (ao >= 0) H5Aclose(ao);
        H5Eclear2(H5E_DEFAULT);
        a[i].type = (enum h5io_type)cls;
        if (cls == H5IO_F64)
            rc = get_attr_raw(f, obj, a[i].name, H5IO_F64, &a[i].f64);
        else if (cls == H5IO_I64 || cls == H5IO_U8) {
            a[i].type = H5IO_I64;
            rc = get_attr_raw(f, obj, a[i].name, H5IO_I64, &a[i].i64);
        } else if (cls == H5IO_U64)
            rc = get_attr_raw(f, obj, a[i].name, H5IO_U64, &a[i].u64);
        else if (cls == H5IO_STR)
            rc = get_attr_raw(f, obj, a[i].name, H5IO_STR, &a[i].str);
        else
            rc = seterr(f, H5IO_EMISMATCH, "attribute '%s' of %s: unsupported type", a[i].name, obj);
        if (rc) {
            i++;
            goto fail;
        }
    }
    free(s.v);
    *out = a;
    *n = s.n;
    return 0;
fail:
    if (o >= 0) H5Oclose(o);
    h5io_attrs_free(a, i);
    h5io_names_free(s.v, s.n);
    return rc;
}

void h5io_attrs_free(struct h5io_attr *a, size_t n)
{
    if (!a) return;
    for (size_t i = 0; i < n; i++) {
        free(a[i].name);
        free(a[i].str);
    }
    free(a);
}

static herr_t link_name_cb(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g;
    (void)info;
    names_add(data, name);
    return 0;
}

int h5io_list(h5io *f, const char *group, char ***names, size_t *n)
{
    group = objname(group);
    struct names s = {NULL, 0, 0};
    hid_t g = open_obj(f, group, "group");
    if (g < 0) return lastrc(f);
    if (H5Iget_type(g) != H5I_GROUP) {
        H5Oclose(g);
        return seterr(f, H5IO_EMISMATCH, "group %s: is not a group", group);
    }
    if (H5Literate(g, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, link_name_cb, &s) < 0) {
        H5Eclear2(H5E_DEFAULT);
        h5io_names_free(s.v, s.n);
        s = (struct names){NULL, 0, 0};
        if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, link_name_cb, &s) < 0) {
            H5Oclose(g);
            h5io_names_free(s.v, s.n);
            char *what = xasprintf("group %s: cannot list", group);
            int rc = seterr_h5(f, H5IO_ECORRUPT, what);
            free(what);
            return rc;
        }
    }
    H5Oclose(g);
    *names = s.v;
    *n = s.n;
    return 0;
}

/* Collect the full paths of all datasets (recursive link visit from the root). */
static herr_t visit_cb(hid_t root, const char *name, const H5L_info_t *info, void *data)
{
    (void)info;
    hid_t o = H5Oopen(root, name, H5P_DEFAULT);
    if (o < 0) return -1;
    int is_dataset = H5Iget_type(o) == H5I_DATASET;
    H5Oclose(o);
    if (is_dataset) {
        char *p = xasprintf("/%s", name);
        names_add(data, p);
        free(p);
    }
    return 0;
}

int h5io_verify(h5io *f)
{
    struct names s = {NULL, 0, 0};
    int rc = 0;
    if (f->file < 0) return seterr(f, H5IO_EUSAGE, "verify: the file is not open");
    if (H5Lvisit(f->file, H5_INDEX_NAME, H5_ITER_INC, visit_cb, &s) < 0) {
        rc = seterr_h5(f, H5IO_ECORRUPT, "cannot walk the file's groups");
        goto fail;
    }
    for (size_t i = 0; i < s.n; i++) {
        enum h5io_type t = H5IO_F64;
        int r = 0;
        size_t dims[H5IO_MAX_RANK] = {0};
        void *data = NULL;
        if ((rc = h5io_shape(f, s.v[i], &t, &r, dims)) != 0) goto fail;
        if (r == 0) { /* scalar datasets are not ours */
            rc = seterr(f, H5IO_EMISMATCH, "dataset %s: scalar datasets are not expected", s.v[i]);
            goto fail;
        }
        for (int k = 0; k < r; k++)
            dims[k] = 0;
        if ((rc = h5io_read(f, s.v[i], t, r, dims, &data)) != 0) goto fail;
        free(data);
    }
    int64_t want = -1;
    if ((rc = h5io_get_i64(f, "/", "n_datasets", &want)) != 0) goto fail;
    if (want != (int64_t)s.n) {
        rc = seterr(f, H5IO_ECORRUPT, "%zu datasets found, the writer recorded %lld", s.n, (long long)want);
        goto fail;
    }
fail:
    h5io_names_free(s.v, s.n);
    return rc;
}

/* ---- both ---- */

const char *h5io_errmsg(const h5io *f)
{
    return f && f->err ? f->err : "";
}

void h5io_close(h5io *f)
{
    if (!f) return;
    if (f->file >= 0) H5Fclose(f->file);
    if (f->gcpl >= 0) H5Pclose(f->gcpl);
    if (f->tmp_fd >= 0) close(f->tmp_fd);
    free(f->img.mem); /* a writer closed above without a commit */
    H5Eclear2(H5E_DEFAULT);
    if (f->tmp && !f->committed) atomic_abort(f->tmp);
    free(f->tmp);
    free(f->path);
    free(f->err);
    free(f);
}
