/* flow.h: the geometry shared by the flow scenes (incline, ramp, pile) and the benchmark chute.
 *
 * Box: periodic in x and y (Lx, Ly), open at the top. Rough base: frozen grains of the same size law in
 * layers on a square lattice of spacing 1 d, alternate layers shifted by half a spacing, positions
 * jittered by up to +-0.15 d, layer k centred at z = 0.5 + 0.65 k (base grains may overlap each other:
 * they are frozen and base-base pairs are never listed); as many layers as make the bed top (highest
 * centre + its radius, nominally) reach base_thickness (1.8 d: two layers). Flowing grains: a loose cubic
 * lattice of spacing 1.2 d_max above the base, n_flow = round(phi0 Lx Ly H / v_mean) grains with
 * phi0 = 0.6 and v_mean = pi/6 (1 + p^2) the mean grain volume, so H is the height the pile would have
 * at volume fraction 0.6. Diameters uniform in [1-p, 1+p]; initial velocities normal with r.m.s. 0.1 (g d)^1/2
 * per component, drawn from the run's seed. */
#ifndef COHESIM_FLOW_H
#define COHESIM_FLOW_H
struct sim;

#define FLOW_PHI0 0.6

/* Number of flowing grains for the parameters of s (see above). */
int flow_grain_count(const struct sim *s);
/* Add the flowing grains (first) and the base grains to an empty sim, periodic box set. */
void flow_build(struct sim *s);
/* Height of the base top (highest base centre + its radius). */
double flow_base_top(const struct sim *s);

#endif
