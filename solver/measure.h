/* measure.h: scalar measurements on averaged depth profiles (free surface, surface velocity, plug and yield
 * point, Bagnold fit) and a steadiness test on window averages.
 *
 * Pure functions over plain arrays (no state, no allocation kept): z[n] ascending on a uniform or
 * non-uniform grid, the profile arrays as produced by cg.h (NaN = undefined node, skipped or bridged as
 * stated per function). Units d, sqrt(d/g), m g. The definitions are fixed here and in
 * docs/coarse-graining.md; every threshold is a field of struct measure_opts so its sensitivity can be
 * reported (REFERENCE 6: the yield criterion is not defined by the paper).
 *
 * Errors: functions return MEASURE_OK (0) or a MEASURE_E* code, never NaN results on failure (the outputs
 * are then zeroed, flags 0); if cause != NULL a message is put there (caller frees). measure_strerror gives
 * the code's name.
 */
#ifndef COHESIM_MEASURE_H
#define COHESIM_MEASURE_H
#include <stddef.h>

struct cg_profile;

enum measure_status {
    MEASURE_OK = 0,
    MEASURE_EINVAL = 1,   /* bad arguments (n < 3, NULL arrays, z not increasing, bad options) */
    MEASURE_ENOSURF = 2,  /* no free surface: phi nowhere positive above the base */
    MEASURE_ETHIN = 3,    /* the bulk window [z_base + excl_base, z_s - excl_surf] holds no node */
    MEASURE_EFLAT = 4,    /* degenerate data: flat profile (no variance to fit, no shear at all) */
    MEASURE_EFEW = 5      /* fewer than 3 usable (finite) points in the fit window */
};
const char *measure_strerror(int code);

struct measure_opts {
    double z_base;     /* top of the rough base (d): heights below are not flow */
    double excl_base;  /* bulk window starts excl_base above z_base (default 3 d) */
    double excl_surf;  /* and ends excl_surf below z_s (default 3 d) */
    double plug_frac;  /* yield threshold on gdot, relative to the maximum in the flowing layer (0.05) */
    double plug_abs;   /* absolute floor on the threshold, (g/d)^1/2 (default 0: relative only) */
    double plug_hmin;  /* plugs thinner than this are "no plug", h_c = 0 (default 1 d: the kernel fringe) */
    double plug_skip;  /* the scan for the yield point starts plug_skip below z_s (default 0.5 d): the
                        * half-density fringe is not trusted to carry the plug's shear rate */
};
/* measure_opts_default: z_base 0, excl_base 3, excl_surf 3, plug_frac 0.05, plug_abs 0, plug_hmin 1,
 * plug_skip 0.5. */
void measure_opts_default(struct measure_opts *o);
/* measure_opts_flow: the defaults as an incline or ramp run applies them to its final profile: z_base the
 * top of the rough base, and for thin layers bulk-window margins of at most a fifth of the nominal pile
 * height H (solver/scene_flow.c; sweep's aggregation measures stored profiles again with the same). */
void measure_opts_flow(struct measure_opts *o, double base_top, double H);

/* measure_interp: linear interpolation of f at height zq. If one bracketing node is NaN the other is used;
 * MEASURE_EINVAL if zq is outside [z[0], z[n-1]] or both brackets are NaN. */
int measure_interp(size_t n, const double *z, const double *f, double zq, double *out);

/* Free surface and bulk density.
 *   phi_bulk: mean of the node values phi_k over the bulk window z_base + excl_base <= z_k <= z_s - excl_surf;
 *   z_s: the height where phi falls to phi_bulk/2: scanning down from the top, the first node with
 *        phi_k >= phi_bulk/2 and the node above it, linear interpolation between them;
 *   v_s: V_x interpolated at z_s (vx may be NULL: v_s = 0).
 * The two depend on each other: start from phi_ref = max phi above z_base, iterate (z_s, phi_bulk) until z_s
 * moves by < 1e-12 d (at most 50 rounds; converged = 0 if not). */
struct measure_surface {
    double z_s, phi_bulk, v_s;
    int n_bulk;        /* nodes in the bulk window */
    int iterations;
    int converged;
};
int measure_surface(size_t n, const double *z, const double *phi, const double *vx, const struct measure_opts *o,
                    struct measure_surface *out, char **cause);

/* Plug and yield point, given z_s. Let z_top = z_s - plug_skip (the fringe above is not trusted).
 *   gdot_max: the largest finite gdot over z_base + excl_base <= z <= z_top (the flowing layer without the
 *             base boundary layer and the fringe; the whole layer above z_base if that window is empty);
 *             threshold gdot_th = max(plug_frac * gdot_max, plug_abs).
 *   z_y: scanning down from z_top (gdot interpolated at z_top, then the nodes below),
 *        the first height where gdot exceeds gdot_th, located by linear interpolation between that node
 *        and the one above it (or z_top). NaN nodes are skipped.
 *   h_c = z_s - z_y; if h_c < plug_hmin: no plug, h_c = 0 (has_plug = 0); z_y and the stresses are still
 *        reported at the computed z_y (the top of the sheared layer, close to z_s).
 *   tau_y, sigma_y: tau_xz and sigma_zz interpolated at z_y.
 * If gdot never exceeds gdot_th above z_base (or gdot_max <= 0) the layer does not shear: MEASURE_EFLAT. */
struct measure_plug {
    int has_plug;
    double h_c, z_y, tau_y, sigma_y;
    double gdot_max, gdot_th;
};
int measure_plug(size_t n, const double *z, const double *gdot, const double *tau, const double *szz, double z_s,
                 const struct measure_opts *o, struct measure_plug *out, char **cause);

/* Bagnold fit v(z) = A [H^3/2 - (H - zeta)_+^3/2], zeta = z - z_b, over the finite points with
 * z_lo <= z <= z_hi. For fixed H the least-squares A is linear; H minimises the residual: a scan of 400
 * values, H in [0.5, 20] x the highest zeta, then golden-section refinement around the best (tolerance
 * 1e-10 relative). R^2 = 1 - SS_res/SS_tot. at_bound = 1 when the best H lies at the scan's upper end (the
 * profile is nearer linear than Bagnold). MEASURE_EFLAT if SS_tot <= 1e-24 sum v^2 (or all v = 0),
 * MEASURE_EFEW with < 3 points. I_fit = 3A / (2 sqrt(phi cos theta)) (REFERENCE 8) is left to the caller. */
struct measure_bagnold {
    double A, H, r2;
    int n_points;
    int at_bound;
};
int measure_bagnold(size_t n, const double *z, const double *vx, double z_b, double z_lo, double z_hi,
                    struct measure_bagnold *out, char **cause);

/* measure_steady: 1 if the last k values of x[0..n-1] (window averages, e.g. kinetic energy per window)
 * agree within rtol: (max - min) <= rtol |mean| over those k; 0 if not (or n < k); negative on bad input
 * (k < 2, rtol < 0, a non-finite value among the last k). *spread (if not NULL) gets (max - min)/|mean|
 * (0 when all are 0, INFINITY when the mean is 0 but they differ). */
int measure_steady(size_t n, const double *x, size_t k, double rtol, double *spread);

/* All of the above on a cg profile: surface (phi, v_x), plug (gamma_dot, tau_xz, sigma_zz), Bagnold fit on
 * the bulk window [z_base + excl_base, z_s - excl_surf] with z_b = z_base. The first failure's code is
 * returned; later steps that need its result are not run (their flags stay 0). A failed Bagnold fit does
 * not hide the surface and plug results: bagnold_status holds its own code. */
struct measure_all {
    struct measure_surface surf;
    struct measure_plug plug;
    struct measure_bagnold bag;
    int bagnold_status;
};
int measure_profile(const struct cg_profile *p, const struct measure_opts *o, struct measure_all *out,
                    char **cause);

#endif
