# fig2e-full.yaml: paper Fig. 2E (ACCEPTANCE E3, stiffness trend) at the paper's scale, for a cluster.
# Steady inclines at theta = 29 deg with N_c = 200, Q = 8.70 over seven stiffnesses k_n (Hookean-JKR,
# mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d periodic box; the paper's box is 20 x 20 x 40 d
# and its pile height is not stated: H = 20 d is our choice. N_c^eff = 3.683, 2.329, 1.647, 1.165, 0.737,
# 0.521, 0.368 for k_n = 2e5, 5e5, 1e6, 2e6, 5e6, 1e7, 2e7.
# Paper: v^s increases and the plug thins (h_c decreases) as k_n grows; the plug disappears at high k_n
# (below N_c^eff = 0.6: k_n >= 1e7). ACCEPTANCE E3: monotonic (pass/fail).
# Cost: dt = t_c/50 scales as k_n^-1/2; a k_n = 2e7 job may need up to ~3 days on one core (README.md), so
# it passes the 2-day limit once and resumes from its checkpoint: max_attempts leaves room for that.
#   build/sweep run campaigns/paper/fig2e-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT kn, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig2e-full' ORDER BY kn"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig2e-full
description: Fig. 2E, k_n sweep at N_c = 200, Q = 8.7, theta = 29 deg (E3), 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  Nc: 200
  Q: 8.7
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
  kn: [2.0e5, 5.0e5, 1.0e6, 2.0e6, 5.0e6, 1.0e7, 2.0e7]
run:
  max_attempts: 4
  time_limit: 2d
