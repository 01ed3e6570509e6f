/* cg.h: depth-resolved (z-only) coarse-graining of DEM snapshots, time-averaged.
 *
 * Service module with an opaque handle (struct cg). It knows nothing of the engine: the engine hands it
 * plain arrays (grain heights, masses, volumes, velocities; contact pairs with their forces) once per
 * snapshot, closes the snapshot, and at the end asks for the averaged profile (struct cg_profile, a visible
 * structure of arrays). The full definitions, with the sign conventions, are in docs/coarse-graining.md;
 * the contract is summarised here.
 *
 * Geometry and units. The box is periodic in x and y with area A = Lx*Ly; only heights z enter, so no
 * minimum image is needed (z is not periodic: pass the grains' true heights). Units: d, m (mean grain
 * mass), sqrt(d/g), m g.
 *
 * Grid. Nodes z_k = z0 + k*dz, k = 0..nz-1; cell k is (z_k - dz/2, z_k + dz/2]; faces e_f = z0 + (f-1/2)dz,
 * f = 0..nz. Every profile value at node k is the AVERAGE OVER CELL k of the kernel-smoothed field, not its
 * point value. With this choice every kernel conserves mass exactly on the grid (sum_k rho_k dz = sum m/A
 * when the grid covers the kernel supports) and the slab kernel is the plain binning of REFERENCE 9.2.
 * For smooth kernels the cell average adds a variance dz^2/12 to the kernel (c_eff^2 = c^2 + dz^2/12):
 * take dz <= c/2.
 *
 * Kernels w(u) (u = z - z_i), with cumulative Phi(u) = int_{-inf}^u w and Psi(u) = int_{-inf}^u Phi:
 *   CG_GAUSS: exp(-u^2/2c^2) / (sqrt(2 pi) c erf(3/sqrt 2)) for |u| <= 3c, 0 outside (truncated at 3c and
 *             renormalised); Phi closed form with erf, Psi with erf and exp.
 *   CG_LUCY:  (5/4c)(1 + 3r)(1 - r)^3, r = |u|/c < 1 (support c); Phi, Psi polynomials.
 *   CG_SLAB:  no smoothing: the grain is a point, the profile is the plain cell binning (slab thickness dz;
 *             config.width is ignored). The volume fraction alone uses the exact sphere-slab intersection
 *             (spherical caps, radius from the grain volume), because base layering is sharp.
 *
 * Fields (per snapshot, then summed over snapshots; <.> = time average over closed snapshots):
 *   rho  = <sum_i m_i W_k(z_i)>/A            W_k = cell average of w(z - z_i) over cell k
 *   phi  = <sum_i V_i W_k(z_i)>/A            (slab kernel: exact cap volumes)
 *   V_a  = <j_a>/<rho>, j_a = sum m v_a W/A  (mass-weighted, time-and-space averaged velocity)
 *   sigma^k_az = <sum m v_a v_z W>/A - rho V_a V_z : fluctuations about the time-averaged V, the choice the
 *             time-averaged momentum balance needs (d/dz sigma_zz = rho g_z with <rho V V> split this way).
 *   sigma^c_az = <sum_pairs f_ij,a [Phi(z - z_j) - Phi(z - z_i)]>/A (method of planes), cell-averaged:
 *             the force transmitted across horizontal planes, f_ij the force ON i FROM j.
 *   Sign: compressive positive (sigma_zz > 0 in a resting pile); tau_xz = -sigma_xz is positive for a
 *   flow pushed downslope by g = (sin theta, 0, -cos theta).
 *   m_above = <sum_i m_i (1 - Phibar_k(z_i))>/A: mass per area above z, smoothed with the same kernel, so
 *             a static column has sigma^c_zz = g m_above exactly; a steady chute sigma_zz = cos(theta) m_above.
 *
 * Cost: a grain costs O(support/dz) kernel evaluations, a contact pair twice that (one per end), with no
 * allocation (scratch is sized at create). cg_add_net_forces is an exact alternative to the pair route
 * that costs O(grains * support) instead of O(pairs * support); see there.
 *
 * Errors: functions return CG_OK (0) or a CG_E* code; the message is kept on the handle (cg_errmsg).
 * cg_create reports through char **cause (caller frees). Non-finite inputs are rejected, never averaged.
 *
 * Threads: a handle is not thread-safe (scratch buffers live on it); use it from one thread.
 *
 * Determinism and restart: accumulation order is the call order; cg_state_export/import copy the whole
 * accumulator as doubles, so save + import + continue gives bit-identical averages to an uninterrupted run.
 */
#ifndef COHESIM_CG_H
#define COHESIM_CG_H
#include <stddef.h>

enum cg_kernel { CG_GAUSS = 0, CG_LUCY = 1, CG_SLAB = 2 };

enum cg_status {
    CG_OK = 0,
    CG_EINVAL = 1, /* a bad argument (NULL array, non-finite value, n mismatch) */
    CG_EEMPTY = 2, /* no closed snapshot to average */
    CG_EOPEN = 3,  /* a snapshot is open (data added, cg_end_snapshot not called yet) */
    CG_ESTATE = 4  /* a state buffer of the wrong size, version or configuration */
};

/* Flags for cg_add_grains. */
#define CG_BASE 1u /* these are frozen base grains: counted only when config.include_base is set */

struct cg_config {
    double z0;          /* height of node 0 (d) */
    double dz;          /* node spacing = cell thickness (d), > 0 */
    int nz;             /* number of nodes, >= 3 */
    enum cg_kernel kernel;
    double width;       /* c: Gaussian standard deviation / Lucy support radius (d); ignored for CG_SLAB */
    double area;        /* A = Lx*Ly (d^2), > 0 */
    double rho_p;       /* grain material density (m/d^3), 6/pi for the mean grain of mass 1 */
    double d;           /* grain diameter used in I and C^eff (d), normally 1 */
    int include_base;   /* 1: grains added with CG_BASE count in rho, phi, V, m_above; 0: they are ignored */
};

/* cg_config_default: Gaussian c = 0.5, dz = 0.1, z0 = 0, nz = 0 (must be set), A = 400, rho_p = 6/pi,
 * d = 1, include_base = 0. */
void cg_config_default(struct cg_config *cfg);

struct cg;

/* cg_create: validate cfg and allocate the accumulator (all sums zero). On a bad configuration returns NULL
 * and sets *cause (if cause != NULL) to a message naming the field (caller frees). */
struct cg *cg_create(const struct cg_config *cfg, char **cause);
void cg_destroy(struct cg *cg); /* accepts NULL */
/* cg_config_of: the configuration the handle was created with. */
const struct cg_config *cg_config_of(const struct cg *cg);
/* cg_errmsg: message of the last failed call on this handle ("" if none); owned by the handle. */
const char *cg_errmsg(const struct cg *cg);

/* cg_add_grains: add n grains to the open snapshot (opens one if none is open). z, m, vol are required;
 * vx, vy, vz may be NULL (zero velocity, e.g. base grains). flags: 0 for flowing grains, CG_BASE for base
 * grains (then ignored unless cfg.include_base). All values must be finite and m, vol >= 0, else CG_EINVAL
 * and nothing of this call is added (the arrays are checked before accumulating). Grains whose kernel
 * support leaves the grid keep their in-grid part; the missing mass is counted (cg_lost_fraction). */
int cg_add_grains(struct cg *cg, size_t n, const double *z, const double *m, const double *vol, const double *vx,
                  const double *vy, const double *vz, unsigned flags);

/* cg_add_contact: one contact pair: heights zi, zj of the two centres and f[3] = force ON i FROM j
 * (elastic + viscous + adhesive + tangential: everything the contact transmits). Pass every pair once,
 * including pairs with frozen base grains (j = the base grain). */
int cg_add_contact(struct cg *cg, double zi, double zj, const double f[3]);
/* cg_add_contacts: n pairs; zi[n], zj[n], f[3n] interleaved (fx, fy, fz per pair). Checked first, as
 * cg_add_grains. */
int cg_add_contacts(struct cg *cg, size_t n, const double *zi, const double *zj, const double *f);

/* cg_add_net_forces: the same contact stress from the net contact force on each grain,
 *   sigma^c_az(z) = -(1/A) sum_i F_i,a Phi(z - z_i),   F_i = sum_j f_ij (contact forces only, no gravity),
 * which equals the pair formula exactly when EVERY grain that takes part in a contact is passed, frozen base
 * grains included (Newton's third law makes the pair sums telescope). Cost O(n * support). F is [3n]
 * interleaved. Use either this or the pair route within one snapshot, not both for the same contacts. */
int cg_add_net_forces(struct cg *cg, size_t n, const double *z, const double *F);

/* cg_end_snapshot: close the open snapshot (it now counts in the average). A call with nothing open closes
 * an empty snapshot (it still counts: an empty box has zero density). */
void cg_end_snapshot(struct cg *cg);
/* cg_reset: forget every snapshot (start a new averaging window); the configuration stays. */
void cg_reset(struct cg *cg);
/* cg_snapshots: number of closed snapshots in the average. */
long cg_snapshots(const struct cg *cg);
/* cg_lost_fraction: mass of counted grains outside the grid over total counted mass (0 when the grid
 * covers every support); a value above ~1e-12 means the grid is too short for C1-type integrals. */
double cg_lost_fraction(const struct cg *cg);

/* The averaged profile: a visible structure of arrays, nz values each (units in brackets).
 * Undefined values are NaN: V and rms where rho = 0; mu, I, C_eff where sigma_zz <= 0; gamma_dot where
 * V is undefined (see cg_shear_rate). measure.h skips NaN nodes. */
struct cg_profile {
    size_t nz;
    double *z;                          /* node heights [d] */
    double *rho, *phi;                  /* density [m/d^3], volume fraction [1] */
    double *vx, *vy, *vz;               /* mass-weighted mean velocity [(g d)^1/2] */
    double *m_above;                    /* mass per area above z, smoothed [m/d^2] */
    double *sxz_c, *syz_c, *szz_c;      /* contact stress sigma^c_az [m g/d^2] */
    double *sxz_k, *syz_k, *szz_k;      /* kinetic stress sigma^k_az [m g/d^2] */
    double *szz;                        /* total sigma_zz = contact + kinetic */
    double *syz;                        /* total sigma_yz (should vanish) */
    double *tau_c, *tau_k, *tau;        /* tau_xz = -sigma_xz: contact, kinetic, total */
    double *gdot;                       /* shear rate dV_x/dz [(g/d)^1/2], centred differences */
    double *mu;                         /* tau / sigma_zz (totals) */
    double *inertial;                   /* I = |gdot| d / sqrt(sigma_zz / rho_p) */
    double *c_eff;                      /* C^eff = Nc_eff / (sigma_zz d^2) */
    double *vrms_x, *vrms_y, *vrms_z;   /* r.m.s. velocity fluctuation sqrt(sigma^k_aa / rho) */
    long snapshots;                     /* snapshots averaged */
    double nc_eff;                      /* the Nc_eff used for c_eff [m g] */
};

/* Field table, for self-describing output (HDF5 writers loop over it). */
struct cg_field {
    const char *name;  /* dataset name, e.g. "v_x", "sigma_zz" */
    const char *unit;  /* e.g. "(g d)^1/2" */
    const char *what;  /* one-line description */
    size_t offset;     /* offsetof(struct cg_profile, member) of the double * member */
};
/* cg_fields: the table (static storage) and its length. */
const struct cg_field *cg_fields(size_t *n);
/* cg_field_data: the array of field i in profile p. */
double *cg_field_data(const struct cg_profile *p, const struct cg_field *f);

/* cg_profile_create: a profile with room for nz nodes (one allocation); cg_profile_destroy accepts NULL. */
struct cg_profile *cg_profile_create(size_t nz);
void cg_profile_destroy(struct cg_profile *p);

/* cg_get_profile: fill p (created with the handle's nz) from the average of the closed snapshots; nc_eff is
 * the effective adhesion used for C^eff (0 for cohesionless). CG_EOPEN if a snapshot is open, CG_EEMPTY if
 * none is closed, CG_EINVAL if p has another size. The accumulator is unchanged (averaging can go on). */
int cg_get_profile(struct cg *cg, double nc_eff, struct cg_profile *p);

/* cg_shear_rate: gdot[k] = dv/dz by centred differences (v[k+1] - v[k-1]) / (2 dz); one-sided first order
 * at the grid ends or where a neighbour is NaN; NaN where v[k] is NaN or both neighbours are. Exposed for
 * tests and for profiles built elsewhere. */
void cg_shear_rate(size_t n, double dz, const double *v, double *gdot);

/* State for exact checkpoint/restart: a flat array of doubles holding a header (format version and the
 * whole configuration) and every sum. cg_state_size: its length. cg_state_export: write it into buf[n]
 * (CG_ESTATE if n differs, CG_EOPEN if a snapshot is open: close it first). cg_state_import: replace this
 * handle's sums by buf; CG_ESTATE, with the offending field in the message, if the size, version or
 * configuration differ (bit for bit). */
size_t cg_state_size(const struct cg *cg);
int cg_state_export(struct cg *cg, double *buf, size_t n);
int cg_state_import(struct cg *cg, const double *buf, size_t n);

#endif
