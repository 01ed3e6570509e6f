/* sim.h: the one owning simulation context (struct sim) and its life cycle.
 *
 * Hot particle data is a visible structure of arrays (kernels index it in inner loops). Grains
 * [0, nm) are mobile, [nm, n) are frozen base grains (never integrated, zero velocity). Built in
 * dependency order: parameters -> grains (sim_add_grain) -> sim_prepare (time step, cells, neighbour list,
 * first forces) -> steps; destroyed in reverse by sim_destroy.
 *
 * Integrator: velocity Verlet with a predicted-velocity dashpot. Per step, for every mobile grain
 *   x += dt v + dt^2/2 a_old ;  v_pred = v + dt a_old   (forces are evaluated with v_pred)
 *   a_new = F(x, v_pred)/m + g ;  v = v_pred + dt/2 (a_new - a_old)
 * which is exactly velocity Verlet when forces do not depend on velocity (so energy is conserved to
 * O(dt^2) at Q = inf), and evaluates the dashpot and tangential slip with a full-step velocity instead of
 * the half-step one (REFERENCE 3.4: ~10x more accurate restitution at low Q). Spin likewise, with the
 * moment of inertia of a solid sphere, I = 2/5 m R^2.
 * Units: d, (d/g)^1/2, m g; m = 1 is the mean grain mass. */
#ifndef COHESIM_SIM_H
#define COHESIM_SIM_H
#include <stdint.h>

#include "contact.h"
#include "neigh.h"
#include "params.h"
#include "rng.h"

/* Fewest mobile grains for which the force loop and the integrator use --threads (below, one thread). */
#define SIM_PARALLEL_MIN 256
#define SIM_THREADS_MAX 64
/* Margin of the near list (struct sim, near_skin), d: the speed is flat from 0.005 to 0.02 on the standard
 * chute (docs/performance.md, session 5). */
#define SIM_NEAR_SKIN 0.01

/* Where a pair loop reads the grains: packed x, y, z, R (4 per grain) and the velocities and spins. */
struct grain_view {
    double *xr, *vx, *vy, *vz, *wx, *wy, *wz;
};

struct sim {
    struct params p;
    struct contact_params cp;

    /* grains (structure of arrays, capacity cap; the double arrays share one block, grain_block: sim.c's
     * grow) */
    int n, nm, cap;
    void *grain_block;
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
    double *fx, *fy, *fz, *tx, *ty, *tz;       /* contact forces and torques of this step, as published
                                                  * (force_publish: between sim_run calls and at its checks;
                                                  * inside sim_run they accumulate in f8) */
    double *ofx, *ofy, *ofz, *otx, *oty, *otz; /* those of the previous step (a_old) */
    double *r, *m, *invm, *invI;
    int64_t *id;
    double *ext; /* optional external force, 3 per grain (NULL: none); tests and scenes set it */

    /* box: periodic in x and y when periodic != 0 (lengths Lx, Ly), open in z */
    int periodic;
    double Lx, Ly;
    double g[3]; /* gravity vector (sin theta, 0, -cos theta) for inclines, 0 for collisions */

    int sort_every; /* spatially re-sort the mobile grains every this many list builds (0: never; grain
                       indices then change, ids do not) */
    double dt, time;
    int64_t step;
    struct rng rng;
    struct neigh nb;

    /* per-step diagnostics (force loop) */
    double max_overlap;     /* largest delta / (2 min(R_i, R_j)) of the step */
    int64_t ncontacts;      /* pairs with delta > 0 */
    double ke_last;         /* kinetic energy (translational + rotational) after the step */
    double ke_check;        /* KE at the last blow-up check */
    double u_check;         /* contact potential energy at the last blow-up check */

    /* optional record of the pair forces of one step (sim_record_pairs before sim_step) */
    int record;
    int64_t nrec, reccap;
    int32_t *rec_i, *rec_j;
    double *rec_f;  /* 3 per pair: force on i from j */
    double *rec_dz; /* z_i - z_j */

    double *xr; /* packed x, y, z, R per grain (force.c, refreshed every force evaluation) */
    int xr_cap;
    /* view[t]: the packed positions, velocities and spins thread t's pair loop reads (force.c). The shared
     * arrays (xr, vx..wz) for every thread, except inside sim.c's fused loop: there every thread t > 0 works
     * on a private copy of its grains (view_mem[t]), so that no other core ever reads the lines it writes at
     * every step, and publishes to the lower threads' views only the grains their rows reach
     * (docs/performance.md, session 14). */
    struct grain_view view[SIM_THREADS_MAX];
    double *view_mem[SIM_THREADS_MAX];
    int view_cap[SIM_THREADS_MAX];
    /* the forces being accumulated, one 64-byte row per grain (fx, fy, fz, tx, ty, tz, 0, 0; force.c): the
     * pair loops add into these rows (on threads, spills through tbuf), and sim_run's integrator reads them,
     * keeps them as the old forces (ofx..otz) and zeroes them; force_publish copies them into fx..tz when
     * those are wanted (the checks, the end of sim_run, force_compute). Zero between evaluations. */
    double *f8;
    int f8_cap;
    /* per-thread spill buffers (threads > 1, force.c): tbuf[t] holds cap rows laid out as f8's */
    int tbuf_n, tbuf_cap;
    double **tbuf;
    /* rows of each thread's share of the pair loop (force.c, row_splits): split_row[t] <= i <
     * split_row[t + 1], computed for split_nt threads from the list of build number split_build */
    int split_nt;
    int64_t split_build;
    int split_row[SIM_THREADS_MAX + 1];
    int split_frozen;   /* the thread that writes the frozen grains directly, or -1: every thread spills them */
    int split_band[SIM_THREADS_MAX]; /* thread t writes the grains split_row[t + 1] <= j < split_band[t] to its spill */

    /* The near list (force.c): the pair search of every step scans, instead of the whole Verlet list, the
     * entries that were closer than R_i + R_j + near_skin (or had a live spring) when it was built, one list
     * per thread of near_n[t] entries in list order: list index near_k, grain i near_i, packed j and image
     * near_e, live flag near_live (the list's own nb.live is stale meanwhile). No grain has moved more than
     * near_skin/2 since (displacements from nx0..nz0, the positions at that build, tested by the integrator:
     * near_moved), so no other pair can be in contact: the contacts, their order and every force are those
     * of the whole list, bit for bit. Rebuilt at the next force evaluation after a grain moved that far,
     * after a list build (near_of_build != nb.builds), a change of thread count, or any evaluation the
     * integrator did not prepare. A near_skin of 1e9 makes it the whole list, never rebuilt (tests). */
    double near_skin;
    double *nx0, *ny0, *nz0;
    int near_moved, near_nt;
    int64_t near_of_build, near_builds; /* near_builds: near lists built so far (a diagnostic) */
    int32_t *near_k[SIM_THREADS_MAX], *near_i[SIM_THREADS_MAX];
    uint32_t *near_e[SIM_THREADS_MAX];
    uint8_t *near_live[SIM_THREADS_MAX];
    int64_t near_n[SIM_THREADS_MAX], near_cap[SIM_THREADS_MAX];

    char *error; /* message of the last failure (sim_step returned EXIT_UNSTABLE) */
};

struct sim *sim_create(const struct params *p);
/* The shared arrays as a view (struct grain_view). */
struct grain_view sim_shared_view(const struct sim *s);
void sim_destroy(struct sim *s);
/* Make room for n grains (arrays of capacity >= n; contents of new slots zero). */
void sim_reserve(struct sim *s, int n);
/* Append a grain (mobile grains must all be added before frozen ones). Returns its index. */
int sim_add_grain(struct sim *s, double x, double y, double z, double d, int frozen);
/* Mass of a grain of diameter d for polydispersity p: m = d^3/(1+p^2), so a uniform diameter law on
 * [1-p, 1+p] has mean mass 1 (E[d^3] = 1 + p^2). */
double sim_mass_of_diameter(double d, double polydispersity);
/* Choose dt (from dt-factor or the explicit --dt, refusing unstable ones with EXIT_BADINPUT and a message
 * in *cause), build cells and the neighbour list, and evaluate the first forces. */
int sim_prepare(struct sim *s, char **cause);
/* Advance nsteps steps. Returns 0, or EXIT_UNSTABLE with s->error naming the cause and the step. */
int sim_run(struct sim *s, int64_t nsteps);
/* Kinetic energy (translational + rotational) of the mobile grains, m g d. */
double sim_kinetic_energy(const struct sim *s);
/* Potential energy stored in the contacts (conservative part of the normal law only), m g d. */
double sim_contact_energy(const struct sim *s);
/* Collision time of the lightest pair of the run. */
double sim_tc_min(const struct sim *s);
/* The threads of one parallel region: --threads, but 1 below SIM_PARALLEL_MIN mobile grains (the regions
 * would cost more than they save), at most SIM_THREADS_MAX. */
int sim_threads(const struct sim *s);
/* Arrange for the next step to record every contact force (rec_* arrays). */
void sim_record_pairs(struct sim *s, int on);
/* Set gravity for an inclination theta (degrees): g = (sin theta, 0, -cos theta). */
void sim_set_theta(struct sim *s, double theta_deg);
/* Wrap mobile positions into the periodic box and rebuild the neighbour list (history kept). */
void sim_rebuild(struct sim *s);
/* Spatially sort the mobile grains now, as sim_rebuild does every sort_every builds (grain indices change,
 * ids do not); after the first build the list is rebuilt with the history kept. */
void sim_sort(struct sim *s);

#endif
