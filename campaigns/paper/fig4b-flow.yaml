# fig4b-flow.yaml: paper Fig. 4B (ACCEPTANCE E7, static Mohr-Coulomb yield) at reduced scale, with the paper's
# preparation of the piles: each pile is poured and flows at theta-flow for t-flow = 100 (d/g)^1/2, theta is
# lowered in dtheta-down = 0.5 deg steps held t-step = 20 until the pile is at rest (dem ramp --prepare flow),
# then raised: quickly (0.5 deg holds of 2) up to theta-fast, then in dtheta = 0.5 deg steps held at least
# t-step = 20 and longer while the pile creeps, until the kinetic energy per grain passes ke-threshold = 0.1
# m g d. The base stresses at theta_start, (sigma, tau) = M g (cos, sin) theta_start / A, are one point of the
# static locus. fig4b.yaml is the same set with settled piles (prepare: settle); `sweep aggregate` never fits
# the two preparations together (docs/analysis.md, settle_preparation).
#
# Why this file (2026-12-22):
# - Settled piles (fig4b.yaml) start far above the paper's loci: mu_s^stat 0.503 +- 0.037 at N_c = 0 against
#   0.38, and the cohesive piles held beyond 51-58 deg, 9-24 deg above the paper's onset (docs/results.md,
#   Fig. 4B). At N_c = 0 the paper's preparation gives 0.384-0.416 (docs/validation.md, D8-flow).
# - theta-flow, per (N_c, k_n, H): about 4 deg above the dynamic stopping angle predicted from the steady
#   H = 16 runs of fig2d and fig5 (N_c = 50 stops between 24 and 27 deg, N_c = 100 between 27 and 29, N_c =
#   200 arrests at 30), with tan theta_stop = 0.42 + tau_c/(0.58 H cos theta) and tau_c 0.48, 0.92, 1.8 for
#   N_c = 50, 100, 200 at k_n = 2e5 (at k_n = 2e6 the N_c^eff of N_c / 2.15). A pilot run (N_c = 50, H = 10,
#   k_n = 2e5, theta-flow 31; not in a database) flowed at a kinetic energy of 7.5 m g d per grain, stopped
#   at 25.0 deg after the lowering (the stopping angle predicted: 27; ke_flow 5.9), and then, raised in
#   0.5 deg steps from 25 deg without a quick climb, was still at rest when t-max = 1500 came, at 54.5 deg
#   (theta_end; KE about 1e-6 m g d per grain), against the paper's predicted onset of 42.3 deg. There the
#   base carried tau/sigma = 9.02/6.56, so tau_c^stat >= 9.02 - 0.48 x 6.56 = 5.9 m g/d^2 = 0.12 N_c (the
#   paper: 0.07 N_c). The flow-prepared cohesive pile is also far stronger than the paper's, so the quick
#   climb to 5 deg below the paper's onset (as in fig4b.yaml) loses nothing. 1765 s of wall time, 1.34e7
#   particle-steps per second on a core shared by three processes. Reproduce: build/dem ramp --out R --Nc 50
#   --H 10 --Lx 10 --Ly 10 --dtheta 0.5 --t-step 20 --t-max 1500 --prepare flow --theta-flow 31.
# - t-max 2000: the slow climb then covers about 30 deg above theta-fast.
# - The heights are those of fig4b.yaml at k_n = 2e5; at k_n = 2e6 only H <= 20 (N_c = 0, 50 at H = 10 and
#   20, N_c = 100 at H = 20): a 3,300-grain pile at k_n = 2e6 and t-max 2000 would take about 5 h on one
#   core. The pooled (N_c) fit of the paper combines the k_n.
# Hookean-JKR, Q = 8.70, mu_p = 0.5, polydispersity 0.2; 13 jobs.
# Paper: mu_s^stat ~ 0.38 (N_c = 0), ~ 0.48 (N_c > 0) on the linear thick-pile part; tau_c^stat ~ 0.07 N_c/d^2
# (Eq. 4) whatever k_n and Q. ACCEPTANCE E7: mu +- 0.04, 0.07 +- 0.015, loci within 10 %.
#   build/sweep run campaigns/paper/fig4b-flow.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, H, theta_start, base_sigma, base_tau FROM job_results WHERE campaign = 'fig4b-flow' ORDER BY Nc, kn, H"
#   build/sweep aggregate --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, n_points, n_stat, tau_c_stat, mu_s_stat, status_stat FROM static_fits"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, angles deg (k_n in m g/d).
campaign: fig4b-flow
description: Fig. 4B, static yield loci from flow-start ramps on piles left by a stopped flow (the paper's protocol), N_c x k_n x H (E7), 10 x 10 box
scene: ramp
model: hooke_jkr
params:
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  theta: 15
  prepare: flow
  t-flow: 100
  dtheta-down: 0.5
  dtheta: 0.5
  t-step: 20
  ke-threshold: 0.1
  Lx: 10
  Ly: 10
  t-max: 2000
axes:
  Nc:         [0,   0,   50,  50,  100, 100, 200, 200, 0,   0,   50,  50,  100]
  kn:         [2e5, 2e5, 2e5, 2e5, 2e5, 2e5, 2e5, 2e5, 2e6, 2e6, 2e6, 2e6, 2e6]
  H:          [10,  20,  10,  20,  20,  30,  30,  40,  10,  20,  10,  20,  20]
  theta-flow: [24,  23,  31,  29,  31,  30,  33,  31,  24,  23,  29,  27,  29]
  theta-fast: [16,  16,  37,  29,  37,  32,  43,  37,  16,  16,  37,  29,  37]
zip:
  - [Nc, kn, H, theta-flow, theta-fast]
run:
  max_attempts: 3
  time_limit: 6h
