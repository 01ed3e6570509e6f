/* force.h: the contact force loop over the Verlet list (contact.h gives the laws and their order). */
#ifndef COHESIM_FORCE_H
#define COHESIM_FORCE_H
struct sim;
/* Zero and accumulate the contact forces and torques of every grain (frozen ones included, which gives the
 * base traction) for the current positions and velocities, updating the contact history. The model and
 * whether adhesion is on are chosen here once, outside the pair loop. */
void force_compute(struct sim *s);
/* The same, right after the fused integrator step (sim.c, correct_drift), with nothing moved or renumbered
 * since: it wrote the packed positions s->xr of the mobile grains and zeroed their force and torque
 * arrays, so the pack pass (and with threads its barrier) and their zeroing are skipped. */
void force_compute_prepacked(struct sim *s);
#endif
