# d7-full.yaml: ACCEPTANCE D7 at the paper's box (20 x 20 d, H = 20 d, t-max 3000, steady-tol 0.02; the
# settings of fig2d-full.yaml, whose N_c = 0 job it shares): the cohesionless incline at theta = 29 deg at
# k_n = 2e5 and 2e6 (Q = 8.7) and at Q = 4 (k_n = 2e5). For a cluster (the SLURM backend). 3 jobs, 1 shared.
# ACCEPTANCE D7: v^s within 10 %, phi_bulk within 0.01.
#   build/sweep run campaigns/paper/d7-full.yaml --db paper-full.db --backend slurm --time 2-00:00:00
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: d7-full
description: ACCEPTANCE D7, cohesionless incline at theta = 29 deg over k_n (2e5, 2e6) and Q (8.7, 4), 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  Nc: 0
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  Lx: 20
  Ly: 20
  H: 20
  window: 50
  steady-tol: 0.02
  t-avg: 500
  t-max: 3000
axes:
  kn: [2.0e5, 2.0e6, 2.0e5]
  Q: [8.7, 8.7, 4]
zip:
  - [kn, Q]
run:
  max_attempts: 3
  time_limit: 2d
