# fig4b.yaml: paper Fig. 4B (ACCEPTANCE E7, static Mohr-Coulomb yield) at reduced scale, for a 2-core machine.
# Flow-start ramps (scene ramp): a pile of height H in a 10 x 10 d periodic box settles at theta = 15 deg, climbs
# quickly to theta-fast (0.5 deg steps held 2 (d/g)^1/2 each), then rises in dtheta = 0.5 deg steps, each held
# at least t-step = 20 (d/g)^1/2 and longer while the pile still creeps (up to 10 extensions), until the kinetic
# energy per grain passes ke-threshold = 0.1 m g d (the paper: "a threshold of kinetic energy O(10^-1)", units
# not stated). The base stresses at theta_start, (sigma, tau) = M g (cos, sin) theta_start / A, are one point
# of the static locus.
#
# Reductions against the paper's protocol (fig4b-full.yaml keeps it: 0.2 deg steps from 15 deg, five heights),
# so that every job ends within one sitting of a 2-core machine (a job interrupted by the end of a session
# resumes from its checkpoint, but a machine that is wiped between sessions loses it):
# - The quick climb ends 5 deg below the onset that the paper's own static locus predicts, tan theta =
#   mu + 0.07 N_c/(1.1 H cos theta) (M/A = 1.10 H; mu = 0.38 at N_c = 0, 0.48 otherwise): 20.8 deg (N_c = 0),
#   42.3 / 33.9 (N_c = 50, H = 10 / 20), 42.3 / 36.7 (N_c = 100, H = 20 / 30), 48.1 / 42.3 (N_c = 200,
#   H = 30 / 40). Our own N_c = 0 onset is higher (mu_s^stat 0.466, docs/validation.md D8). A pile that flows
#   during the quick climb gives no point (flow_started_fast = 1, theta_start NaN), never a biased one.
#   The quick climb is a loading history of its own: on the small test pile of tests/solver/test_flow.c
#   (ramp-fast) it moved theta_start from 31 to 33 deg (one 2 deg step). The piles cannot simply settle at
#   the higher angle: a pile poured at 37 deg with N_c = 50, H = 10 did not come to rest but accelerated
#   (KE 130 m g d per grain at t = 200): settling at an angle is arrest of a flow, a dynamic yield, so it
#   needs an angle below the dynamic stopping angle.
# - 0.5 deg steps instead of 0.2: theta_start is the first angle of a hold where the flow starts, so it is
#   biased high by at most one step; 0.5 deg moves tan theta by at most 0.012 at 45 deg, within E7's
#   mu +- 0.04.
# - The heights are chosen on the linear (thick-pile) part of the paper's loci, two per N_c: 10 and 20 d for
#   N_c = 0 and 50, 20 and 30 d for N_c = 100, 30 and 40 d for N_c = 200 (thinner piles of N_c = 100 and 200
#   would need angles above 60 deg: the paper's "tails"). N_c = 200 runs at k_n = 2e5 only (its 3,500- and
#   4,600-grain piles at k_n = 2e6 would take 2-3 h each); the paper's claim that the loci of two k_n
#   coincide is tested at N_c = 50 and 100.
# - Piles are prepared by settling (`prepare: settle`, the default), not by stopping a steady flow as the
#   paper does. `prepare: flow` (theta-flow, t-flow, dtheta-down) is the paper's protocol; at N_c = 0 it
#   moves mu_s^stat from 0.466 to 0.384-0.416 depending on how slowly the flow is stopped
#   (docs/validation.md, D8-flow). Not used here: a cohesive pile needs a theta-flow above its own stopping
#   angle, which has not been measured.
# Run on 2026-12-22 (seven jobs): N_c = 0 started at 25 / 27 deg (k_n = 2e5, H = 10 / 20) and 26.5 / 25.5 deg
# (k_n = 2e6), pooled mu_s^stat 0.503 +- 0.037 (docs/results.md);
# every cohesive pile held until t-max, at the last angle of its time series (result.h5 /timeseries/theta;
# dem records it as theta_end since): 57.5 deg (N_c = 50, H = 10), 51.5 (N_c = 50, H = 20), 58 (N_c = 100,
# H = 20), against the paper's predicted 42.3, 33.9 and 42.3. Poured and settled cohesive piles are far
# stronger than the paper's (left by a stopped flow), so t-max = 1000 is too short for them and the points
# are missing: the next version of this file should prepare the piles as the paper does (prepare: flow).
# Hookean-JKR, Q = 8.70, mu_p = 0.5, polydispersity 0.2; 14 jobs.
# Paper: mu_s^stat ~ 0.38 (N_c = 0), ~ 0.48 (N_c > 0) on the linear thick-pile part; tau_c^stat ~ 0.07 N_c/d^2
# (Eq. 4) whatever k_n and Q (the loci of two k_n coincide). ACCEPTANCE E7: mu +- 0.04, 0.07 +- 0.015, loci
# within 10 %.
#   build/sweep run campaigns/paper/fig4b.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, H, theta_start, base_sigma, base_tau FROM job_results WHERE campaign = 'fig4b' ORDER BY Nc, kn, H"
#   build/sweep aggregate --db paper.db --campaign fig4b
#   build/sweep query --db paper.db --header "SELECT Nc, n_points, n_stat, tau_c_stat, mu_s_stat, status_stat FROM static_fits"
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, H, sigma, tau, used_pooled, reason_pooled FROM stat_locus ORDER BY Nc, kn, H"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, angles deg (k_n in m g/d).
campaign: fig4b
description: Fig. 4B, static yield loci from flow-start ramps (quick climb to 5 deg below the paper's onset), N_c x k_n x H (E7), 10 x 10 box
scene: ramp
model: hooke_jkr
params:
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  theta: 15
  dtheta: 0.5
  t-step: 20
  ke-threshold: 0.1
  Lx: 10
  Ly: 10
  t-max: 1000
axes:
  Nc: [0, 0, 50, 50, 100, 100, 200, 200]
  H: [10, 20, 10, 20, 20, 30, 30, 40]
  theta-fast: [16, 16, 37, 29, 37, 32, 43, 37]
  kn: [2.0e5, 2.0e6]
zip:
  - [Nc, H, theta-fast]
exclude:
  - {Nc: 200, kn: 2.0e6}
run:
  max_attempts: 3
  time_limit: 3h
