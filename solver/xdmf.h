/* xdmf.h: grain snapshots for ParaView. Service module: an opaque handle on one XDMF index file.
 *
 * Each xdmf_snapshot call writes one HDF5 snapshot file (through h5io, so atomically and checksummed)
 *   layout "cohesim-snapshot", layout_version 1
 *   root attributes  time (f64, (d/g)^1/2), step (int64), n_grains (int64)
 *   /grains/position  n x 3 float64, d          (x, y, z rows)
 *   /grains/velocity  n x 3 float64, (g d)^1/2  (vx, vy, vz rows)
 *   /grains/radius    n     float64, d
 *   /grains/id        n     int64
 *   /grains/frozen    n     uint8 (1 = base grain), only when the frame gives it
 * and then rewrites (atomically) the XDMF 2 index listing every snapshot so far as a temporal collection
 * of Uniform grids with Polyvertex topology (one vertex per grain), Geometry XYZ, and node attributes
 * radius, velocity (Vector), id, frozen. Open the index (".xmf") in ParaView (its Xdmf2 and Xdmf3 readers
 * both read it: tests/solver/test_h5xdmf_paraview.sh), apply Glyph with Glyph Type Sphere, Scale Array
 * radius, Scale Factor 2 (the sphere source has radius 0.5), Glyph Mode "All Points" (the default samples
 * a subset), and colour by velocity.
 *
 * Snapshot names are relative to the index's directory (as XDMF resolves them): with index
 * "run/snapshots.xmf", name "snap/000012.h5" is written to "run/snap/000012.h5" (the directory must
 * exist). After a restart, the solver lists the snapshots written before (xdmf_add_existing, which reads
 * and verifies each one) before adding new ones, so the index stays complete.
 *
 * Errors: 0, or -1 with the reason in *cause (caller frees), naming the file. */
#ifndef COHESIM_XDMF_H
#define COHESIM_XDMF_H
#include <stddef.h>
#include <stdint.h>

typedef struct xdmf xdmf;

/* One frame; the arrays have n entries (structure of arrays, as in struct sim). frozen may be NULL. */
struct xdmf_frame {
    double time;                /* (d/g)^1/2 */
    int64_t step;               /* time step number */
    size_t n;                   /* grains, > 0 */
    const double *x, *y, *z;    /* d */
    const double *vx, *vy, *vz; /* (g d)^1/2 */
    const double *radius;       /* d */
    const int64_t *id;
    const uint8_t *frozen; /* optional */
};

/* Handle on index_path (e.g. "run/snapshots.xmf"); nothing is written until the first snapshot. */
xdmf *xdmf_create(const char *index_path);
/* Accepts NULL. Does not remove any file. */
void xdmf_destroy(xdmf *x);
/* Write snapshot file name (relative to the index's directory) from fr, then the index. */
int xdmf_snapshot(xdmf *x, const char *name, const struct xdmf_frame *fr, char **cause);
/* List an existing snapshot (opened and verified; time and size read from it), then rewrite the index. */
int xdmf_add_existing(xdmf *x, const char *name, char **cause);
/* Number of snapshots listed. */
size_t xdmf_count(const xdmf *x);

#endif
