/* h5io.h: a thin HDF5 layer for the solver's files (checkpoint.h5, result.h5, snapshots). Service module:
 * one opaque handle per open file; not thread-safe (serial HDF5). Layouts built on it: schema/result-h5.md,
 * schema/checkpoint-h5.md.
 *
 * What every file written here carries (so h5dump alone explains it, and damage is detected):
 *   root attributes  layout          string, e.g. "cohesim-checkpoint" (chosen by the caller)
 *                    layout_version  int64, the caller's version of that layout
 *                    h5io_checksum   string "fnv1a64 of each dataset's values, little-endian bytes, C order"
 *                    n_datasets      int64, the number of datasets, written at commit
 *                    complete        int64 1, written LAST, after every dataset has been flushed to the file
 *   every dataset    fnv1a64         uint64: 64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime
 *                                    0x100000001b3) over the dataset's values as little-endian bytes in C
 *                                    (row-major) order, i.e. exactly the file's raw bytes; verified on read
 *                    units           string, optional ("-" for dimensionless), units d, (d/g)^1/2, m g
 *                    description     string, optional
 * Datasets are contiguous, uncompressed, little-endian (float64, int64, uint64, uint8), rank 1..4; their
 * parent groups are created on demand. The file format is HDF5 1.8's (libver bounds V18..V18): its
 * superblock and object headers carry HDF5's own metadata checksums, our fnv1a64 covers the raw data, so
 * a flipped byte anywhere that matters is reported.
 *
 * Writing goes through atomic.h: h5io_create creates the empty temporary file "<dir>/.<name>.tmp.<pid>"
 * (so an unwritable directory fails there) and builds the HDF5 file in memory (core driver, no backing
 * store); h5io_commit writes n_datasets and complete, takes the file image, writes it to the temporary
 * file with write(2) (every short write, write and close error checked), fsyncs and renames it over the
 * final path, fsyncs the directory. HDF5 itself never writes to disk, so a full disk (ENOSPC), a size
 * limit (EFBIG) or an I/O error is met by our own checked calls and reported as "<path>: write <tmp>:
 * No space left on device"; the temporary file is removed and the final path is untouched. (With HDF5's
 * own file driver, HDF5 1.10.8 left a file whose close failed half-destroyed and crashed in its exit
 * handler.) Memory: a writer holds the whole file in memory, twice during the commit. Until the commit
 * the final path keeps its previous content; h5io_close without a commit removes the temporary file.
 * A SIGKILL at any instant leaves the old file or the new one.
 *
 * Reading: h5io_open refuses a file that is missing, not HDF5, truncated (HDF5 compares the file size with
 * the end address stored in the superblock), of another layout, of a newer layout version, or without the
 * complete marker. Every dataset read checks type, rank and shape against the caller's expectation and
 * the checksum against the data; h5io_verify checks every dataset of the file.
 *
 * Errors: functions return H5IO_OK (0) or a negative enum h5io_rc; the message is kept on the handle
 * (h5io_errmsg) and always starts with the file path as given by the caller, then the object, e.g.
 *   "run/checkpoint.h5: dataset /grains/x: expected 1000 elements, found 10"
 *   "run/checkpoint.h5: dataset /grains/vx: checksum mismatch (stored 0x..., computed 0x...): file corrupt"
 * HDF5's automatic error printing is switched off (H5Eset_auto2, process-wide) and its error stack is
 * turned into the message. On a writing handle the first error is sticky: later calls do nothing and
 * return it, h5io_commit fails with it and removes the temporary file, so a caller may issue all its
 * writes and check only the commit. On a reading handle each failing call replaces the message.
 *
 * Memory: arrays returned by the readers and strings returned through pointers are fresh memory (free()).
 * Paths name HDF5 objects from the root ("/grains/x"); "/" (or "") is the root group. */
#ifndef COHESIM_H5IO_H
#define COHESIM_H5IO_H
#include <stddef.h>
#include <stdint.h>

typedef struct h5io h5io;

enum h5io_type {
    H5IO_F64, /* double   <-> IEEE float64 LE */
    H5IO_I64, /* int64_t  <-> int64 LE */
    H5IO_U64, /* uint64_t <-> uint64 LE (RNG state) */
    H5IO_U8,  /* uint8_t  <-> uint8 (flags) */
    H5IO_STR  /* attributes only: UTF-8 string */
};

enum h5io_rc {
    H5IO_OK = 0,
    H5IO_EIO = -1,       /* cannot create/open/write/read: system or HDF5 failure (disk full, permission) */
    H5IO_ECORRUPT = -2,  /* not HDF5, truncated, bit-flipped (checksum), incomplete (no complete marker) */
    H5IO_EMISMATCH = -3, /* the object exists with another type, rank, shape, layout or version */
    H5IO_ENOTFOUND = -4, /* no such dataset, group or attribute */
    H5IO_EUSAGE = -5     /* API misuse (writing on a reading handle, rank out of range, ...) */
};

#define H5IO_MAX_RANK 4

/* One attribute as listed by h5io_attrs: the member matching type holds the value. */
struct h5io_attr {
    char *name;
    enum h5io_type type;
    double f64;
    int64_t i64;
    uint64_t u64;
    char *str;
};

/* ---- writing ---- */

/* Start writing path (through a temporary file, see above) with root attributes layout and
 * layout_version. NULL on failure, with the reason in *cause (caller frees). */
h5io *h5io_create(const char *path, const char *layout, int64_t layout_version, char **cause);
/* Create group path (and its parents) if missing; description (may be NULL) becomes its attribute. */
int h5io_group(h5io *f, const char *path, const char *description);
/* Write a new dataset of rank 1..H5IO_MAX_RANK with dims[0..rank-1] (row-major data, any dim may be 0;
 * data may be NULL when there are no elements). units and description may be NULL (no attribute). */
int h5io_write(h5io *f, const char *path, enum h5io_type type, int rank, const size_t *dims, const void *data,
               const char *units, const char *description);
/* Typed shorthands: 1-D of n values, 2-D of rows x cols (row-major, e.g. positions n x 3). */
int h5io_write_f64(h5io *f, const char *path, size_t n, const double *v, const char *units, const char *desc);
int h5io_write_f64_2d(h5io *f, const char *path, size_t rows, size_t cols, const double *v, const char *units,
                      const char *desc);
int h5io_write_i64(h5io *f, const char *path, size_t n, const int64_t *v, const char *units,
                   const char *desc);
int h5io_write_i64_2d(h5io *f, const char *path, size_t rows, size_t cols, const int64_t *v,
                      const char *units, const char *desc);
int h5io_write_u64(h5io *f, const char *path, size_t n, const uint64_t *v, const char *units,
                   const char *desc);
int h5io_write_u8(h5io *f, const char *path, size_t n, const uint8_t *v, const char *units, const char *desc);
/* Scalar attribute name on object obj ("/" = root; a missing obj is created as a group). An existing
 * attribute of that name is replaced. */
int h5io_set_f64(h5io *f, const char *obj, const char *name, double v);
int h5io_set_i64(h5io *f, const char *obj, const char *name, int64_t v);
int h5io_set_str(h5io *f, const char *obj, const char *name, const char *v);
/* Finish: flush, write n_datasets and complete, close, then atomically replace the final path.
 * Returns the sticky error if any call failed before (nothing is replaced then). The handle stays valid
 * for h5io_errmsg; release it with h5io_close. */
int h5io_commit(h5io *f);

/* ---- reading ---- */

/* Open path read-only after the checks above: layout must equal `layout` (NULL: any) and layout_version
 * must be <= max_version (<= 0: any). NULL on failure with the reason in *cause; *rc (may be NULL)
 * receives the enum h5io_rc class of the failure (H5IO_ECORRUPT for truncated/incomplete files). */
h5io *h5io_open(const char *path, const char *layout, int64_t max_version, int *rc, char **cause);
/* The layout_version of an open file (writing: the one given to h5io_create). */
int64_t h5io_layout_version(const h5io *f);
/* 1 when a dataset or group path exists, else 0. */
int h5io_exists(h5io *f, const char *path);
/* 1 when obj has attribute name, else 0. */
int h5io_has_attr(h5io *f, const char *obj, const char *name);
/* Type, rank and dims (dims[0..rank-1]) of dataset path, without reading it. */
int h5io_shape(h5io *f, const char *path, enum h5io_type *type, int *rank, size_t dims[H5IO_MAX_RANK]);
/* Read dataset path into fresh memory *out (NULL when it has no elements). The dataset must have this
 * type and rank; dims[k] != 0 must match, dims[k] == 0 accepts any length and is set to it. Checksum
 * verified. */
int h5io_read(h5io *f, const char *path, enum h5io_type type, int rank, size_t *dims, void **out);
/* Same into the caller's buffer buf, whose shape dims must match exactly. */
int h5io_read_into(h5io *f, const char *path, enum h5io_type type, int rank, const size_t *dims, void *buf);
/* 1-D shorthands: n == 0 accepts any length; *n_out (may be NULL) receives the length. */
int h5io_read_f64(h5io *f, const char *path, size_t n, double **out, size_t *n_out);
int h5io_read_i64(h5io *f, const char *path, size_t n, int64_t **out, size_t *n_out);
int h5io_read_u64(h5io *f, const char *path, size_t n, uint64_t **out, size_t *n_out);
int h5io_read_u8(h5io *f, const char *path, size_t n, uint8_t **out, size_t *n_out);
/* Scalar attributes (type must match: f64 needs a float attribute, i64 a signed or unsigned integer
 * one; strings fixed or variable length). *v untouched on failure. */
int h5io_get_f64(h5io *f, const char *obj, const char *name, double *v);
int h5io_get_i64(h5io *f, const char *obj, const char *name, int64_t *v);
int h5io_get_str(h5io *f, const char *obj, const char *name, char **v);
/* All scalar attributes of obj in creation order (name order where not tracked): fresh array *out of *n
 * entries; free with h5io_attrs_free. Non-scalar or unsupported attributes are an H5IO_EMISMATCH. */
int h5io_attrs(h5io *f, const char *obj, struct h5io_attr **out, size_t *n);
void h5io_attrs_free(struct h5io_attr *a, size_t n);
/* Names of the members of group path (creation order where tracked): fresh *names[*n], free with
 * h5io_names_free. */
int h5io_list(h5io *f, const char *group, char ***names, size_t *n);
void h5io_names_free(char **names, size_t n);
/* Read every dataset of the file and check its checksum, and that the number of datasets equals the
 * root's n_datasets. The first failure is returned (message on the handle). */
int h5io_verify(h5io *f);

/* ---- both ---- */

/* Message of the last failure on f ("" when none). Owned by the handle. */
const char *h5io_errmsg(const h5io *f);
/* Close (and, for a writer never committed, abandon: the temporary file is removed). Accepts NULL. */
void h5io_close(h5io *f);
/* The 64-bit FNV-1a checksum as stored in fnv1a64, of n elements of elem_size bytes (little-endian
 * bytes of each element, in order). Exposed for tests and other readers. */
uint64_t h5io_fnv1a64(const void *data, size_t n, size_t elem_size);

#endif
