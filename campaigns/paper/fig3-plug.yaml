# fig3-plug.yaml: paper Fig. 3's exponent test (the (a, b) search of Eq. 2) inside the plug regime, at
# reduced scale, for a 2-core machine. Steady inclines at theta = 29 deg, 10 x 10 d periodic box, H = 16 d
# on the 1.8 d rough base (as fig3.yaml), Hookean-JKR, mu_p = 0.5, polydispersity 0.2.
# Why this file (2026-12-22): fig3.yaml's product (N_c = 50, 100, 200 x k_n = 2e5, 2e6 x Q = 2.5, 8.7) put 2
# of its 12 jobs in the plug regime at this H (docs/results.md, Fig. 3): below N_c^eff ~ 0.9 the layers flow
# without a plug, and from 1.78 they arrest. The exponent search fits power laws of v^s and h_c over steady
# plug flows, so it had nothing to fit. Here three levels of the paper's N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4,
# 1.0, 1.165 and 1.302, are each reached by four materials (k_n = 2e5 and 2e6, Q = 8.7 and 2.5, or Q = 0.94
# at k_n = 2e6), with N_c = (N_c^eff k_n^1/2 Q^1/4)^2/3 rounded to 0.1 (N_c^eff within 0.2% of the level). If
# the paper's exponents collapse the data, the four materials of a level give one v^s and one h_c; other
# exponents spread them, which is what the search measures.
# Shared jobs (one job in one database): (100, 2e5, 8.7) and (200, 2e6, 8.7) of fig2d, fig2f and fig3;
# (138, 2e6, 0.94) and (215.4, 2e6, 8.7) of e4-pairs (replica 0). 12 jobs, 8 of them new.
#   build/sweep run campaigns/paper/fig3-plug.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig3-plug' ORDER BY Nc_eff, Nc"
#   build/sweep aggregate --db paper.db && build/sweep query --db paper.db --header "SELECT model, theta, n, a, b, r2_vs, r2_hc, paper_in_region, status FROM exponent_search"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, k_n in m g/d.
campaign: fig3-plug
description: Fig. 3 exponent test, three N_c^eff levels in the plug regime, four materials each, theta = 29 deg, 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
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
  Nc: [83.9, 180.7, 68.1, 146.8, 92.9, 200, 75.4, 138, 100, 215.4, 81.2, 175]
  kn: [2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6]
  Q: [8.7, 8.7, 2.5, 2.5, 8.7, 8.7, 2.5, 0.94, 8.7, 8.7, 2.5, 2.5]
zip:
  - [Nc, kn, Q]
run:
  max_attempts: 3
  time_limit: 3h
