/* force.h: the contact force loop over the Verlet list (contact.h gives the laws and their order). */
#ifndef COHESIM_FORCE_H
#define COHESIM_FORCE_H
#include <stdint.h>
struct sim;
/* Zero and accumulate the contact forces and torques of every grain (frozen ones included, which gives the
 * base traction) for the current positions and velocities, updating the contact history. The model and
 * whether adhesion is on are chosen here once, outside the pair loop. */
void force_compute(struct sim *s);
/* sim_run's evaluation: the same, but the forces stay in their rows s->f8 (sim.h) for the integrator;
 * force_publish copies them into fx..tz and zeroes the rows (force_compute publishes). packed = 1 right
 * after the fused integrator step (sim.c, correct_drift), with nothing moved or renumbered since: it wrote
 * the packed positions s->xr of the mobile grains and zeroed their rows, so the pack pass (and with
 * threads its barrier) and their zeroing are skipped. */
void force_evaluate(struct sim *s, int packed);
void force_publish(struct sim *s);

/* The threaded evaluation in parts, for sim.c's fused loop (many steps in one parallel region; force.c,
 * force_run, describes the method). force_threads_begin (outside the region) sizes the spill buffers and
 * makes the row split of the current list; then, per step, every thread t calls force_thread_zero and
 * force_thread_pairs, a barrier, force_thread_spills, a barrier. The forces accumulate into the rows s->f8
 * (the integrator zeroed their mobile part and packed xr: packed = 1). When the near lists do not stand
 * (near_ok = 0) on the same list, each thread first calls force_thread_writeback. */
void force_threads_begin(struct sim *s, int nt);
/* Every thread's view (s->view) on the shared arrays: force_run does it; sim.c's fused loop, which gives the
 * threads t > 0 private views, does it again when it ends. */
void force_views_shared(struct sim *s);
void force_thread_zero(struct sim *s, int t, int nt, int packed);
void force_thread_pairs(struct sim *s, int t, int near_ok, double *max_overlap, int64_t *ncontacts);
void force_thread_spills(struct sim *s, int t, int nt);
/* force_thread_spills in two parts: into any range g0 <= i < g1 of mobile grains (sim.c's fused loop adds
 * them right before it integrates those grains, with no barrier between), and into thread t's share of the
 * frozen grains. */
void force_thread_spills_into(struct sim *s, int nt, int g0, int g1);
void force_thread_spills_frozen(struct sim *s, int t, int nt);
void force_thread_writeback(struct sim *s, int t);
/* The near-list state and the diagnostics around threaded evaluations (force.c, force_run). */
int force_near_stands(const struct sim *s, int nt);
void force_near_done(struct sim *s, int nt, int64_t near_builds);
void force_threads_diag(struct sim *s, int nt, const double *max_overlap, const int64_t *ncontacts);
#endif
