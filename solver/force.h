/* force.h: the contact force loop over the Verlet list (contact.h gives the laws and their order). */
#ifndef COHESIM_FORCE_H
#define COHESIM_FORCE_H
struct sim;
/* Zero and accumulate the contact forces and torques of every grain (frozen ones included, which gives the
 * base traction) for the current positions and velocities, updating the contact history. The model and
 * whether adhesion is on are chosen here once, outside the pair loop. */
void force_compute(struct sim *s);
/* The same, when the packed positions s->xr of the mobile grains are already current (the integrator
 * wrote them, sim.c) and nothing else moved or renumbered grains since the last force_compute: the pack
 * pass (and with threads its barrier) is skipped. */
void force_compute_prepacked(struct sim *s);
#endif
