# fig2d-full.yaml: paper Fig. 2D (ACCEPTANCE E2) at the paper's scale, for a cluster. Steady inclines at
# theta = 29 deg over the pull-off force N_c, with the paper's Hookean-JKR law, k_n = 2e5 m g/d, Q = 8.70,
# mu_p = 0.5, polydispersity 0.2, in the paper's 20 x 20 d periodic box on the 1.8 d rough base. The paper
# gives the box as 20 x 20 x 40 d (L_z = 40 d is the box height) but does not state the pile height H: H = 20 d
# here is our choice. Steady when the last three 50-unit windows agree within 2 %, then averaged for 500.
# N_c^eff = 0, 0.041, 0.163, 0.460, 1.302, 2.392, 3.683.
# Paper: Bagnold profiles without a plug for N_c <= 50, v^s falling as N_c grows; a plug above N_c = 50
# (N_c = 100: a plug with a denser phi in it, Fig. 2A-C) that grows with N_c; arrest for N_c >= 200.
# ACCEPTANCE E2: qualitative, v^s monotonic.
#   build/sweep run campaigns/paper/fig2d-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Nc, Nc_eff, steady, arrested, v_s, h_c, phi_bulk FROM job_results WHERE campaign = 'fig2d-full' ORDER BY Nc"
# Units: length d, time (d/g)^1/2, force m g.
campaign: fig2d-full
description: Fig. 2D, N_c sweep at theta = 29 deg (E2), hooke_jkr k_n = 2e5 Q = 8.7, 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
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
  Nc: [0, 10, 25, 50, 100, 150, 200]
run:
  max_attempts: 3
  time_limit: 2d
