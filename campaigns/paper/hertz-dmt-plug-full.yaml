# hertz-dmt-plug-full.yaml: hertz-dmt-plug.yaml (the Hertz-DMT exponent test inside the plug regime: N_c^eff
# 0.7 and 0.9 at k_n = 6.4e6, 0.9, 1.5 and 2.0 at 1.1e8 m g/d^3/2, the 0.9 level at Q = 8.7 and 2.5 for both)
# at the paper's scale, for a cluster: 20 x 20 d box, H = 20 d, t-max 3000, steady-tol 0.02, t-avg 500 (as
# hertz-dmt-full.yaml). The plug regime of this H is not measured: H = 20 arrests later than H = 16
# (docs/validation.md, E2), so the levels may sit lower in it than at H = 16; hertz-dmt-full.yaml spans the
# whole range.
#   build/sweep run campaigns/paper/hertz-dmt-plug-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db && build/sweep query --db paper-full.db --header "SELECT model, theta, n, a, b, r2_vs, r2_hc, paper_in_region, status FROM exponent_search WHERE model = 'hertz_dmt'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d^3/2).
campaign: hertz-dmt-plug-full
description: Hertz-DMT exponent test inside the plug regime, N_c^eff 0.6-2.0 at both stiffnesses, theta = 29 deg, 20 x 20 x 20 box
scene: incline
model: hertz_dmt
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
  Nc: [130.0, 156.9, 77.8, 319.5, 158.4, 468.7, 581.6, 115.8, 90.5, 264.6, 177.9]
  kn: [6.4e6, 6.4e6, 6.4e6, 1.1e8, 1.1e8, 1.1e8, 1.1e8, 6.4e6, 6.4e6, 1.1e8, 1.1e8]
  Q: [8.7, 8.7, 2.5, 8.7, 2.5, 8.7, 8.7, 8.7, 2.5, 8.7, 2.5]
zip:
  - [Nc, kn, Q]
run:
  max_attempts: 4
  time_limit: 2d
