# fig2f.yaml: paper Fig. 2F (ACCEPTANCE E3, dissipation trend) at reduced scale, for a 2-core machine.
# Steady inclines at theta = 29 deg with N_c = 200, k_n = 2e6 m g/d over the quality factor Q (Hookean-JKR,
# mu_p = 0.5, polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the 1.8 d rough base (all
# five Q in a 20 x 20 box: fig2f-full.yaml). N_c^eff = 2.031, 1.591, 1.165 for Q = 0.94, 2.5, 8.7
# (restitution e = 0.28, 0.64, 0.88).
# Paper: v^s increases and the plug thins (h_c decreases) as Q grows. ACCEPTANCE E3: monotonic (pass/fail).
# The Q = 8.7 job is fig2e's k_n = 2e6 job (same parameters: one job in one database).
#   build/sweep run campaigns/paper/fig2f.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig2f' ORDER BY Q"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig2f
description: Fig. 2F, Q sweep at N_c = 200, k_n = 2e6, theta = 29 deg (E3), 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  Nc: 200
  kn: 2.0e6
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
  Q: [0.94, 2.5, 8.7]
run:
  max_attempts: 3
  time_limit: 3h
