# fig4b.yaml: paper Fig. 4B (ACCEPTANCE E7, static Mohr-Coulomb yield) at reduced scale, for a 2-core machine.
# Flow-start ramps (scene ramp): a pile of height H in a 10 x 10 d periodic box settles at theta = 15 deg, then
# theta rises in 0.2 deg steps, each held at least t-step = 20 (d/g)^1/2 and longer while the pile still creeps
# (up to 10 extensions), until the kinetic energy per grain passes ke-threshold = 0.1 m g d (the paper:
# "a threshold of kinetic energy O(10^-1)", units not stated). The base stresses at theta_start,
# (sigma, tau) = M g (cos, sin) theta_start / A, are one point of the static locus; H = 10 and 20 d give two
# points per material (fig4b-full.yaml: five heights, and a second Q). Hookean-JKR, Q = 8.70, mu_p = 0.5,
# polydispersity 0.2; N_c = 0, 50, 100, 200, each at k_n = 2e5 and 2e6.
# Protocol difference: the paper prepares each pile by stopping a steady flow (lowering theta); these jobs
# pour the pile and let it settle at the start angle (`prepare: settle`, the default). `prepare: flow` (with
# theta-flow, t-flow, dtheta-down) is the paper's protocol; at N_c = 0 it moves mu_s^stat from 0.466 to
# 0.384-0.416 depending on how slowly the flow is stopped (docs/validation.md, D8-flow). It is not used here
# yet: a cohesive pile needs a theta-flow above its own stopping angle, which has not been measured.
# Paper: mu_s^stat ~ 0.38 (N_c = 0), ~ 0.48 (N_c > 0) on the linear thick-pile part; tau_c^stat ~ 0.07 N_c/d^2
# (Eq. 4) whatever k_n and Q (the loci of two k_n coincide). ACCEPTANCE E7: mu +- 0.04, 0.07 +- 0.015, loci
# within 10 %. With M/A = 1.10 H, the paper's locus predicts theta_start = 20.8 deg (N_c = 0), and for H = 10 / 20:
# 42 / 34 deg (N_c = 50), 61 / 42 deg (100), none below 90 / 61 deg (200). t-max = 4000 reaches about 54 deg
# (15 deg + 0.2 deg per 20 units, less the settling and any extended holds), so expect flow_started = 0
# (no point) for (N_c = 100, H = 10) and N_c = 200: two heights are a thin-pile check, not the linear part.
#   build/sweep run campaigns/paper/fig4b.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, H, theta_start, base_sigma, base_tau FROM job_results WHERE campaign = 'fig4b' ORDER BY Nc, kn, H"
#   build/sweep aggregate --db paper.db --campaign fig4b
#   build/sweep query --db paper.db --header "SELECT Nc, n_points, n_stat, tau_c_stat, mu_s_stat, status_stat FROM static_fits"
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, H, sigma, tau, used_pooled, reason_pooled FROM stat_locus ORDER BY Nc, kn, H"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, angles deg (k_n in m g/d).
campaign: fig4b
description: Fig. 4B, static yield loci from flow-start ramps, N_c x k_n x H (E7), 10 x 10 box
scene: ramp
model: hooke_jkr
params:
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  theta: 15
  dtheta: 0.2
  t-step: 20
  ke-threshold: 0.1
  Lx: 10
  Ly: 10
  t-max: 4000
axes:
  Nc: [0, 50, 100, 200]
  kn: [2.0e5, 2.0e6]
  H: [10, 20]
run:
  max_attempts: 4
  time_limit: 3h
