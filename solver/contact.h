/* contact.h: the contact laws (stateless functions of one pair) and the per-contact history layout.
 *
 * Sign convention: n is the unit vector from grain j to grain i, delta = R_i + R_j - |r_i - r_j| > 0 the
 * overlap, v_n = (v_i - v_j) . n the normal relative velocity (> 0: separating), m_eff = m_i m_j/(m_i+m_j)
 * (m_i alone when j is a frozen base grain). The normal force on i is N n with N > 0 repulsive.
 *
 * Normal laws (the model is chosen once per run; force.c specialises the pair loop per model):
 *   hooke_jkr       N = k_n delta - 2 sqrt(k_n N_c delta) - gamma_n m_eff v_n
 *                   (REFERENCE.md 2.1: the paper prints the adhesive term as sqrt(4 k_n N_c) delta, which is
 *                   dimensionally wrong; this delta^1/2 form gives both stated facts: minimum -N_c at
 *                   delta = N_c/k_n and equilibrium overlap delta_eq = 4 N_c/k_n.)
 *   hertz_dmt       N = k_n delta^3/2 - N_c - gamma_n m_eff sqrt(delta/d) v_n
 *                   (constant DMT attraction while in contact; the paper's SI with the dashpot form was not
 *                   available: we use the sqrt(delta) dashpot of Hertzian codes. MODELLING CHOICE.)
 *   hooke_dmt_hyst  N = k_n delta - gamma_n m_eff v_n - (N_c if v_n > 0 else 0)
 *                   (attraction only while the contact is detaching, i.e. unloading; REFERENCE 2.4 reading.
 *                   MODELLING CHOICE: stateless in the sign of v_n, no history word.)
 *   gamma_n = sqrt(k_n/m)/Q with m = 1 (mean grain mass), for every model.
 *
 * Tangential (all models): linear spring on the accumulated tangential displacement s of the contact,
 *   k_t = 2/7 k_n (hooke_*) or 2/7 k_n sqrt(delta/d) (hertz_dmt, Mindlin-like scaling; MODELLING CHOICE),
 *   no tangential dashpot. Order of evaluation each step, for a pair in contact:
 *     1. rotate the stored s into the current tangent plane (remove its n-component, rescale to keep |s|);
 *     2. s += v_t dt, with v_t the tangential relative velocity of the contact points,
 *        v_t = v_rel - v_n n - (R_i w_i + R_j w_j) x n;
 *     3. F_t = -k_t s; if |F_t| > mu_p |N_el + N_vis| (adhesion excluded from the Coulomb bound, as the
 *        paper states; magnitude, not clamp: MODELLING CHOICE as in REFERENCE 2.2), scale F_t onto the
 *        bound and set s = -F_t/k_t (sliding);
 *     4. force on i: N n + F_t, on j the opposite; torque on i: -R_i n x F_t, on j: -R_j n x F_t.
 *   A pair that is not in contact has s = 0 (history reset when the contact opens).
 *
 * History layout: one struct contact_hist per neighbour-list entry (parallel arrays with the list),
 *   { double sx, sy, sz }   accumulated tangential displacement (d), global frame.
 * It is carried across neighbour-list rebuilds by matching (i, j) pairs (neigh.c), and saved whole in the
 * checkpoint, so restarts are exact. */
#ifndef COHESIM_CONTACT_H
#define COHESIM_CONTACT_H
#include <math.h>

struct contact_hist {
    double sx, sy, sz;
};

/* Per-run constants of the contact law, derived once from the parameters (contact_setup). */
struct contact_params {
    int model;
    double kn, kt_ratio; /* k_t = kt_ratio * k_n (times sqrt(delta) for Hertz) */
    double Nc;
    double gamma_n;      /* damping rate, (g/d)^1/2 */
    double mu;
    double sqrt_knNc;    /* sqrt(k_n N_c), hooke_jkr */
};

void contact_setup(struct contact_params *cp, int model, double kn, double Nc, double Q, double mu);

/* The non-viscous normal force N(delta) (repulsive positive) for a static overlap delta: used by tests
 * (ACCEPTANCE A1, A12) and by the potential-energy bookkeeping. Zero for delta <= 0. */
double contact_normal_static(const struct contact_params *cp, double delta);
/* Potential energy stored in a contact of overlap delta (conservative part), m g d. */
double contact_energy(const struct contact_params *cp, double delta);
/* Equilibrium overlap of a resting pair under no load (0 when N_c = 0 or undefined for the model). */
double contact_delta_eq(const struct contact_params *cp);
/* Binary collision time t_c of a pair of effective mass m_eff (cohesionless, undamped-spring estimate for
 * Hooke: pi/sqrt(k_n/m_eff - gamma_n^2/4); Hertz: 3.2145 (m_eff/k_n)^2/5 v^-1/5 at v = (g d)^1/2). */
double contact_time(const struct contact_params *cp, double meff);
/* Largest time step accepted for the stiffest pair (m_eff,min). For the pair oscillator
 * d'' = -w^2 d - g d' (w^2 = k/m_eff, g = gamma_n) integrated by velocity Verlet with the predicted-velocity
 * dashpot (sim.h), the amplification matrix reaches the eigenvalue -1 at w^2 dt^2/4 + g dt = 1, i.e.
 * dt_max = (2/w)(sqrt(1+z^2) - z) with z = g/w (derived and measured by tests/solver/test_stability.c).
 * A grain with several contacts is stiffer than one pair (a 1D chain already has w_max = sqrt 2 w), so the
 * value returned is CONTACT_DT_SAFETY times that bound. For Hertz, k is the tangent stiffness at
 * delta_max (the overlap limit). */
#define CONTACT_DT_SAFETY 0.7
double contact_dt_stable(const struct contact_params *cp, double meff_min, double delta_max);

#endif
