# d7.yaml: ACCEPTANCE D7 (the cohesionless flow is insensitive to stiffness and inelasticity) at reduced
# scale, for a 2-core machine: fig2d's N_c = 0 incline (theta = 29 deg, Hookean-JKR, mu_p = 0.5,
# polydispersity 0.2, 10 x 10 d periodic box, H = 16 d on the 1.8 d rough base) at k_n = 2e5 and Q = 8.7
# (fig2d's own job, shared), at k_n = 2e6 (Q = 8.7) and at Q = 4 (k_n = 2e5). 3 jobs, 1 shared.
# Why this file (2026-12-22): docs/results.md's ACCEPTANCE summary found D7 unmarked; the paper contrasts the
# cohesive sensitivity to k_n and Q with this cohesionless insensitivity for "sufficiently rigid" grains.
# Paper / ACCEPTANCE D7: nearly identical v^s and phi_bulk: v^s within 10 %, phi_bulk within 0.01.
# Cost: the k_n = 2e6 job takes about 3.2 times the 2e5 one (dt ~ k_n^-1/2): about 40 min on one core.
#   build/sweep run campaigns/paper/d7.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT kn, Q, steady, v_s, phi_bulk FROM job_results WHERE campaign = 'd7' ORDER BY kn, Q"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: d7
description: ACCEPTANCE D7, cohesionless incline at theta = 29 deg over k_n (2e5, 2e6) and Q (8.7, 4), 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  Nc: 0
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  Lx: 10
  Ly: 10
  H: 16
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 600
axes:
  kn: [2.0e5, 2.0e6, 2.0e5]
  Q: [8.7, 8.7, 4]
zip:
  - [kn, Q]
run:
  max_attempts: 3
  time_limit: 3h
