# fig3-plug-full.yaml: fig3-plug.yaml (the exponent test inside the plug regime: three levels of the paper's
# N_c^eff, 1.0, 1.165 and 1.302, four materials each) at the paper's scale, for a cluster: 20 x 20 d box,
# H = 20 d, t-max 3000, steady-tol 0.02, t-avg 500 (as fig3-full.yaml). The plug regime of this H is not
# measured: H = 20 arrests later than H = 16 (docs/validation.md, E2: N_c = 150 flows with a plug at H = 24),
# so these levels should lie inside it; fig3-full.yaml spans the whole range.
# Shared jobs (one job in one database): (100, 2e5, 8.7) and (200, 2e6, 8.7) of fig3-full and fig2d-full;
# (138, 2e6, 0.94) and (215.4, 2e6, 8.7) of e4-pairs-full (replica 0).
#   build/sweep run campaigns/paper/fig3-plug-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db && build/sweep query --db paper-full.db --header "SELECT model, theta, n, a, b, r2_vs, r2_hc, paper_in_region, status FROM exponent_search"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, k_n in m g/d.
campaign: fig3-plug-full
description: Fig. 3 exponent test, three N_c^eff levels in the plug regime, four materials each, theta = 29 deg, 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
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
  Nc: [83.9, 180.7, 68.1, 146.8, 92.9, 200, 75.4, 138, 100, 215.4, 81.2, 175]
  kn: [2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6, 2e5, 2e6]
  Q: [8.7, 8.7, 2.5, 2.5, 8.7, 8.7, 2.5, 0.94, 8.7, 8.7, 2.5, 2.5]
zip:
  - [Nc, kn, Q]
run:
  max_attempts: 4
  time_limit: 2d
