# fig2d.yaml: paper Fig. 2D (ACCEPTANCE E2) at reduced scale, for a 2-core machine. Steady inclines at
# theta = 29 deg over the pull-off force N_c, with the paper's Hookean-JKR law, k_n = 2e5 m g/d, Q = 8.70,
# mu_p = 0.5, polydispersity 0.2, in a 10 x 10 d periodic box with a pile of H = 16 d on the 1.8 d rough
# base (the paper's box is 20 x 20: fig2d-full.yaml). N_c^eff = 0, 0.041, 0.163, 0.460, 1.302, 2.392, 3.683.
# Paper: Bagnold profiles without a plug for N_c <= 50, v^s falling as N_c grows; a plug above N_c = 50
# (N_c = 100: a plug with a denser phi in it, Fig. 2A-C) that grows with N_c; arrest for N_c >= 200.
# ACCEPTANCE E2: qualitative, v^s monotonic. (campaigns/validation/e2.yaml is a smaller, 8 x 8 x 12 check.)
# Shared jobs (one job in one database): N_c = 50, 100, 200 are fig3's (N_c, 2e5, 8.7), N_c = 200 fig2e's
# k_n = 2e5, N_c = 100 replica 0 of e4-pairs.
#   build/sweep run campaigns/paper/fig2d.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, Nc_eff, steady, arrested, v_s, h_c, phi_bulk FROM job_results WHERE campaign = 'fig2d' ORDER BY Nc"
#   build/sweep query --db paper.db "SELECT r.Nc, p.z, p.value FROM job_profiles p JOIN job_results r USING (job_id) WHERE r.campaign = 'fig2d' AND p.quantity = 'v_x' ORDER BY r.Nc, p.i"
# Units: length d, time (d/g)^1/2, force m g.
campaign: fig2d
description: Fig. 2D, N_c sweep at theta = 29 deg (E2), hooke_jkr k_n = 2e5 Q = 8.7, 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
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
  Nc: [0, 10, 25, 50, 100, 150, 200]
run:
  max_attempts: 3
  time_limit: 3h
