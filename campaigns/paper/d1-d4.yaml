# d1-d4.yaml: ACCEPTANCE D1-D4 (the cohesionless chute of Silbert et al. 2001) at reduced scale, for a
# 2-core machine. Steady inclines at theta = 21, 22, 23, 24, 25 deg with Silbert's grains: monodisperse
# (polydispersity 0), k_n = 2e5 m g/d, gamma_n = 50 (Q = sqrt(k_n/m)/gamma_n = 8.944), k_t = 2/7 k_n, no
# tangential damping, mu_p = 0.5, dt = t_c/50 = 9.9e-5 (Silbert: 1e-4); 10 x 10 d periodic box, H = 20 d on
# the 1.8 d rough base of this repository (Silbert: 20 x 10 d, H about 40 d, a base of fixed grains).
# Why this file (2026-12-22): docs/results.md's ACCEPTANCE summary found D1, D2, D4 and D5 unmarked (the
# validation runs of docs/validation.md checked D3, D6 and D8 only).
# ACCEPTANCE: D1 a kinetic-energy plateau at 22 and 24 deg (windows of 100 within 2 %: window 100,
# steady-tol 0.02) and the base traction within 1 % (C5); D2 phi(z) flat in the bulk (sd < 0.01 over
# [base_top + 3, z_s - 3]), phi_bulk decreasing with theta (within 0.005), in [0.50, 0.61]; D3 Bagnold R^2
# >= 0.99; D4 I(z) within 15 % of its bulk mean. D5 (Silbert's digitised values) stays unmarked: no values.
# Cost (estimate-cost.sh): about 2,300 grains each; 0.7 core-hours at the earliest end, 1.4 if every job
# runs to t-max, at most 0.3 h a job.
#   build/sweep run campaigns/paper/d1-d4.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT theta, steady, v_s, phi_bulk FROM job_results WHERE campaign = 'd1-d4' ORDER BY theta"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: d1-d4
description: ACCEPTANCE D1-D4, Silbert's cohesionless monodisperse chute at theta = 21-25 deg, 10 x 10 x 20 box
scene: incline
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.944
  mu: 0.5
  polydispersity: 0
  Lx: 10
  Ly: 10
  H: 20
  window: 100
  steady-tol: 0.02
  t-avg: 200
  t-max: 1000
axes:
  theta: [21, 22, 23, 24, 25]
run:
  max_attempts: 3
  time_limit: 3h
