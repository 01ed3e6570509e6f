/* scene_flow.h: the flow scenes (incline, ramp, pile) as resumable state machines.
 *
 * Time is counted in samples: every n_sample = round(sample_every/dt) steps (global step multiples) the
 * scene takes a sample (kinetic energy, base traction, and in averaging stages a coarse-graining snapshot)
 * and advances its stage logic. Everything the logic needs lives in struct flow (scalars in `st`, arrays
 * beside it), so a checkpoint taken at ANY step (checkpoint.c) restores the run bit for bit.
 *
 * incline: COLLAPSE at theta0 for t-collapse, then SEEK at theta: windows of `window` time units; steady
 *   when the window means of the kinetic energy of the last 3 windows agree within steady-tol and the
 *   base traction of the last window balances gravity within steady-tol in x and z (ACCEPTANCE F1, C5);
 *   arrested when the window-mean mass-averaged downslope velocity is below 1e-3 (g d)^1/2 and the
 *   window-mean KE per grain below 1e-3 m g d (a cohesive pile at rest keeps ringing at ~1e-4 for long). Then AVERAGE for t-avg (CG snapshots
 *   every sample) and DONE. If t-max comes first: steady = 0 and the profiles are those of the last
 *   complete window (reported, flagged unsteady).
 * ramp: the pile is first brought to rest, in one of two ways (--prepare):
 *   settle (default): SETTLE at theta until KE per grain < 1e-3 ke-threshold (the rest level) for 4
 *     consecutive samples (a freshly placed pile: dense);
 *   flow (the paper's protocol, "we initially bring a steady flow of a given pile thickness H to a halt by
 *     gradually lowering the inclination angle"): FLOW at theta-flow for t-flow (ke_flow: the mean KE per
 *     grain over its second half; above ke-threshold when the pile did flow), then LOWER: theta decreased
 *     by dtheta-down, each angle held t-step, until the pile is at rest by the SETTLE criterion at any sample
 *     (also already at the end of FLOW): theta_stop = that angle, settled = 1. A lowering step that would
 *     take theta below 0 ends the run instead (DONE, stop_failed = 1, settled = 0, no theta_stop); --theta
 *     is not used.
 *   Then HOLD steps of dtheta up from the rest angle: each held at least t-step; flow starts (theta_start)
 *   when KE per grain exceeds ke-threshold at any sample of a hold; a hold that ends with the pile still
 *   moving (KE per grain above the rest level) is extended by t-step, at most 10 times. base_sigma =
 *   M g cos(theta_start)/A and base_tau = M g sin(theta_start)/A (M the mass of the pile: exact for the
 *   static pile at the angle where it yields), with the measured base traction of the last static hold
 *   beside them. t-max may end any stage (timed_out = 1).
 * pile: SETTLE at theta = 0 until KE per grain < --ke-rest (1e-8 m g d, ACCEPTANCE C3) for 4 samples,
 *   then AVERAGE for t-avg and DONE. */
#ifndef COHESIM_SCENE_FLOW_H
#define COHESIM_SCENE_FLOW_H
#include <signal.h>
#include <stdint.h>

#include "params.h"

struct sim;
struct cg;
struct cg_profile;
struct xdmf;
struct results;

/* Columns of the window table (per window: means of KE per grain, base balance x, z, mass-averaged
 * downslope velocity) and of the sample series (t, theta, KE per grain, base balance x, z, velocity). */
#define FLOW_WIN_COLS 4
#define FLOW_TS_COLS 6

/* Values are stored in checkpoints (schema/checkpoint-h5.md): new stages are appended, never renumbered. */
enum flow_stage {
    ST_COLLAPSE, ST_SEEK, ST_AVERAGE, ST_SETTLE, ST_HOLD, ST_DONE, ST_FLOW, ST_LOWER
};

/* Scalar state, all saved in the checkpoint (table in scene_flow.c). */
struct flow_scalars {
    int64_t stage;          /* enum flow_stage */
    int64_t stage_samples;  /* samples taken in this stage */
    int64_t n_sample;       /* steps per sample */
    int64_t win_samples;    /* samples in the current window */
    double win_ke, win_bx, win_bz, win_u; /* sums over the current window */
    double theta_now;       /* current inclination (deg) */
    int64_t steady, arrested, settled, flow_started, rest_run, extensions;
    double theta_start, base_sigma_meas, base_tau_meas;
    double hold_bx, hold_bz; int64_t hold_n; /* base traction sums over the current hold */
    double mass;            /* mass of the mobile grains */
    double cg_z0, cg_dz; int64_t cg_nz; /* CG grid (fixed when the first accumulator is made) */
    int64_t timed_out;      /* t-max reached before the scene finished */
    double base_top;        /* z of the base top */
    int64_t done;
    double wall_s;          /* wall time of all invocations so far (s) */
    int64_t snapshots;      /* ParaView snapshots written (snap/NNNNNN.h5) */
    /* ramp, --prepare flow */
    double theta_stop;      /* angle at which the lowered flow came to rest (deg; NaN until then) */
    double ke_flow;         /* mean KE per grain over the second half of FLOW (m g d; NaN until then) */
    int64_t stop_failed;    /* 1: theta could not be lowered further (below 0) and the pile still moved */
};

struct flow {
    struct sim *s;
    struct flow_scalars st;
    /* window means, FLOW_WIN_COLS per window */
    int64_t nwin, wincap;
    double *win;
    /* time series per sample, FLOW_TS_COLS per sample */
    int64_t nts, tscap;
    double *ts;
    struct cg *cg;      /* averaging accumulator (AVERAGE stage, or the current window in SEEK) */
    struct cg *cg_last; /* incline: the last complete window's accumulator (profiles if never steady) */
    struct xdmf *xdmf;  /* snapshot index (--snapshot-every > 0), opened by flow_snapshots_open */
    volatile sig_atomic_t *stop; /* when non-NULL and set (by a signal handler): stop at the next chunk */
};

/* Effective adhesion of the run's material (paper Eq. 2; REFERENCE 5): Hookean-JKR (and hysteretic DMT)
 * N_c (N_c/(k_n d))^1/2 / Q^1/4, Hertz-DMT N_c (N_c/(k_n d^3/2))^1/3 / Q^3/4; 0 without adhesion. */
double flow_nc_eff(const struct params *p);
/* Build a new flow scene for p (geometry of flow.h). NULL with *cause and *rc on failure. */
struct flow *flow_create(const struct params *p, int *rc, char **cause);
void flow_destroy(struct flow *f);
/* Create the CG accumulators for the geometry of f (used by flow_create and on resume). */
int flow_cg_setup(struct flow *f, char **cause);
/* Run until done, t-max, a stop request, or the next checkpoint time (then returns 1 so the caller writes
 * a checkpoint and calls again). Returns 0 when done or at t-max, 1 for a checkpoint, EXIT_STOPPED after
 * a stop request, EXIT_UNSTABLE with f->s->error. */
int flow_advance(struct flow *f, double checkpoint_due_time, double wall_deadline);
/* Scalar results of the finished (or timed-out) scene into res, profiles kept for result.h5. */
int flow_results(struct flow *f, struct results *res, struct cg_profile **profile, char **cause);
/* Open RUN_DIR/snapshots.xmf and list the snapshots already written (after a resume). No-op when
 * --snapshot-every is 0. */
int flow_snapshots_open(struct flow *f, const char *dir, char **cause);
/* Scalar-state table for checkpoints: visit name, pointer, is_double, optional. optional = 1: added after
 * checkpoint layout version 2 was fixed (theta_stop, ke_flow, stop_failed: --prepare flow); a checkpoint
 * without it is read with the value a settle-prepared ramp has (checkpoint_read), so older runs resume. */
typedef void (*flow_scalar_fn)(void *ctx, const char *name, void *ptr, int is_double, int optional);
void flow_visit_scalars(struct flow *f, flow_scalar_fn fn, void *ctx);

#endif
