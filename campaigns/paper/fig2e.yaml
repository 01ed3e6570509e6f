# fig2e.yaml: paper Fig. 2E (ACCEPTANCE E3, stiffness trend) at reduced scale, for a 2-core machine.
# Steady inclines at theta = 29 deg with N_c = 200, Q = 8.70 over the stiffness k_n (Hookean-JKR, mu_p = 0.5,
# polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the 1.8 d rough base (the paper's
# seven stiffnesses in a 20 x 20 box: fig2e-full.yaml). N_c^eff = 3.683, 1.165, 0.368 for k_n = 2e5, 2e6, 2e7.
# Paper: v^s increases and the plug thins (h_c decreases) as k_n grows; no plug at k_n = 2e7 (N_c^eff below
# the 0.6 onset). ACCEPTANCE E3: monotonic (pass/fail). The k_n = 2e5 job is fig2d's N_c = 200 job, and
# k_n = 2e6 is fig2f's Q = 8.7 job (same parameters: one job in one database).
# The time step is t_c/50 of the lightest pair, so a k_n = 2e7 job takes 10 times the steps of a 2e5 one.
#   build/sweep run campaigns/paper/fig2e.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT kn, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig2e' ORDER BY kn"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig2e
description: Fig. 2E, k_n sweep at N_c = 200, Q = 8.7, theta = 29 deg (E3), 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  Nc: 200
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
  kn: [2.0e5, 2.0e6, 2.0e7]
run:
  max_attempts: 3
  time_limit: 3h
