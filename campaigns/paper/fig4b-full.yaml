# fig4b-full.yaml: paper Fig. 4B (ACCEPTANCE E7, static Mohr-Coulomb yield) at the paper's scale, for a cluster.
# Flow-start ramps (scene ramp): a pile of height H in the paper's 20 x 20 d periodic box settles at
# theta = 15 deg, then theta rises in 0.2 deg steps, each held at least t-step = 20 (d/g)^1/2 and longer while
# the pile still creeps (up to 10 extensions), until the kinetic energy per grain passes ke-threshold =
# 0.1 m g d (the paper: "a threshold of kinetic energy O(10^-1)", units not stated). The base stresses at
# theta_start, (sigma, tau) = M g (cos, sin) theta_start / A, are one point of the static locus; the heights
# H = 10, 15, 20, 30, 40 d (ACCEPTANCE E7: H ~ 10-40 d) give five points per material. Hookean-JKR,
# mu_p = 0.5, polydispersity 0.2; N_c = 0, 50, 100, 200, each with three materials: (k_n, Q) = (2e5, 8.7),
# (2e6, 8.7) (the two k_n) and (2e5, 0.94) (the second Q; (2e6, 0.94) is excluded: the paper compares two
# Q at one k_n).
# Protocol difference: the paper prepares each pile by stopping a steady flow (lowering theta); these jobs
# pour the pile and let it settle at the start angle (`prepare: settle`, the default). `prepare: flow` (with
# theta-flow, t-flow, dtheta-down) is the paper's protocol; at N_c = 0 it moves mu_s^stat from 0.466 to
# 0.384-0.416 depending on how slowly the flow is stopped (docs/validation.md, D8-flow). It is not used here
# yet: a cohesive pile needs a theta-flow above its own stopping angle, which has not been measured.
# Paper: mu_s^stat ~ 0.38 (N_c = 0), ~ 0.48 (N_c > 0) on the linear thick-pile part; tau_c^stat ~ 0.07 N_c/d^2
# (Eq. 4) whatever k_n and Q (the loci coincide). ACCEPTANCE E7: mu +- 0.04, 0.07 +- 0.015, loci within 10 %.
# With M/A = 1.10 H the paper's locus predicts theta_start = 20.8 deg (N_c = 0) and, for H = 10, 15, 20, 30,
# 40: 42, 37, 34, 31, 30 deg (N_c = 50); 61, 48, 42, 37, 34 (100); none below 90, 75, 61, 48, 42 (200).
# t-max = 8000 lets a ramp climb from 15 to 90 deg (7500 units of holds) with room for settling.
#   build/sweep run campaigns/paper/fig4b-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db --campaign fig4b-full
#   build/sweep query --db paper-full.db --header "SELECT Nc, n_points, n_stat, tau_c_stat, mu_s_stat, status_stat FROM static_fits"
#   build/sweep query --db paper-full.db --header "SELECT * FROM scaling_fits WHERE relation = 'tau_c_stat~Nc'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, angles deg (k_n in m g/d).
campaign: fig4b-full
description: Fig. 4B, static yield loci from flow-start ramps, N_c x (k_n, Q) x H (E7), 20 x 20 box
scene: ramp
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  theta: 15
  dtheta: 0.2
  t-step: 20
  ke-threshold: 0.1
  Lx: 20
  Ly: 20
  t-max: 8000
axes:
  Nc: [0, 50, 100, 200]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 8.7]
  H: [10, 15, 20, 30, 40]
exclude:
  - {kn: 2.0e6, Q: 0.94}
run:
  max_attempts: 4
  time_limit: 2d
