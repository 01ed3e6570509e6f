/* flow.h: the geometry shared by the flow scenes (incline, ramp, pile) and the benchmark chute.
 *
 * Box: periodic in x and y (Lx, Ly), open at the top. Rough base (the paper's "packed bed of the same
 * grains of height 1.8d", built here; see flow.c bed_build): a floor of one jittered square layer of frozen
 * grains of diameter 1 d at z = 0.5 (spacing <= 1 d: no grain passes it), then grains of the same size law deposited one by one at the lowest landing point of
 * 24 random vertical drops, until the base holds the volume of a base_thickness layer at volume fraction
 * FLOW_PHI0. Base-base pairs are never listed. Flowing grains: a loose cubic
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
/* Height of the base surface: the mean, over a 0.2 d grid of (x, y) (coarser above 200 x 200 d), of the highest base sphere surface
 * above each point (the reference z of the measurements: h_c, the bulk window, the Bagnold fit). */
double flow_base_top(const struct sim *s);
/* Highest point of the base (largest z + r of a base grain): only mobile grains lie above it. */
double flow_base_peak(const struct sim *s);

#endif
