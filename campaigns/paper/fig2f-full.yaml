# fig2f-full.yaml: paper Fig. 2F (ACCEPTANCE E3, dissipation trend) at the paper's scale, for a cluster.
# Steady inclines at theta = 29 deg with N_c = 200, k_n = 2e6 m g/d over the paper's five quality factors Q
# (Hookean-JKR, mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d periodic box; the paper's box is
# 20 x 20 x 40 d and its pile height is not stated: H = 20 d is our choice. N_c^eff = 2.031, 1.807, 1.591,
# 1.414, 1.165 for Q = 0.94, 1.5, 2.5, 4, 8.7 (restitution e = 0.28, 0.47, 0.64, 0.76, 0.88).
# Paper: v^s increases and the plug thins (h_c decreases) as Q grows. ACCEPTANCE E3: monotonic (pass/fail).
#   build/sweep run campaigns/paper/fig2f-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig2f-full' ORDER BY Q"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig2f-full
description: Fig. 2F, Q sweep at N_c = 200, k_n = 2e6, theta = 29 deg (E3), 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  Nc: 200
  kn: 2.0e6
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
  Q: [0.94, 1.5, 2.5, 4, 8.7]
run:
  max_attempts: 3
  time_limit: 2d
