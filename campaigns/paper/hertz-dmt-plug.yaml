# hertz-dmt-plug.yaml: the Hertz-DMT exponent test (SI Fig. S5) inside the plug regime, at reduced scale, for a
# 2-core machine. Steady inclines at theta = 29 deg, 10 x 10 d periodic box, H = 16 d on the 1.8 d rough base
# (as hertz-dmt.yaml), model hertz_dmt, mu_p = 0.5, polydispersity 0.2.
# Why this file (2026-12-22): hertz-dmt.yaml's product (N_c = 100, 200, 400 x k_n = 6.4e6, 1.1e8 x Q = 2.5,
# 8.7) put one job of its first ten in a steady plug flow at this H: at k_n = 6.4e6 (m g/d^3/2) the layers
# arrest from N_c^eff = 1.24 (Hertz-DMT N_c^eff = N_c (N_c/k_n)^1/3 / Q^3/4) and flow with a plug that is not
# yet steady at 0.49; at 1.1e8 they flow without a plug, still accelerating, at 0.48 and with a steady plug at
# 1.23 (docs/results.md, SI Fig. S5). The exponent search needs 3 steady plug flows and got 1. So the levels
# here sit inside each stiffness's window: 0.7 and 0.9 at 6.4e6, 0.9, 1.5 and 2.0 at 1.1e8, with the 0.9 level
# reached by both stiffnesses at Q = 8.7 and at Q = 2.5 (a collapse test in k_n and in Q at one N_c^eff).
# N_c = (N_c^eff k_n^1/3 Q^3/4)^3/4 rounded to 0.1 (N_c^eff within 0.07% of the level). The largest
# equilibrium overlap (N_c/k_n)^2/3 is 8.4e-4 d (156.9 at 6.4e6). 11 jobs, none shared.
# Extended (2026-12-22, later): of the first 7, one was a steady plug flow (77.8, 6.4e6, 2.5: v^s 5.28, h_c
# 6.86); at Q = 8.7 both stiffnesses arrested at 0.7 and above, and (158.4, 1.1e8, 2.5) at 0.9 flowed fast with
# a thin plug that was not steady at t-max. Four more levels between flowing and arrested runs already in the
# database: 0.6 at (6.4e6, 8.7) (0.49 flowed with a plug, 0.70 arrested), 1.1 at (6.4e6, 2.5) (0.90 plug
# flow, 1.26 arrested), 0.7 at (1.1e8, 8.7) (0.48 flowed without a plug, 0.90 arrested), 1.05 at (1.1e8, 2.5)
# (0.90 unsteady thin plug, 1.23 steady plug).
# Expected (paper): one v^s and one h_c per level whatever (k_n, Q); exponent_search's best (a, b) near (1/3,
# 3/4). hertz-dmt.yaml's results say the stiffer material flows faster at equal N_c^eff, so expect the 0.9
# level to spread, and the search to move a.
#   build/sweep run campaigns/paper/hertz-dmt-plug.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'hertz-dmt-plug' ORDER BY Nc_eff, kn"
#   build/sweep aggregate --db paper.db && build/sweep query --db paper.db --header "SELECT model, theta, n, a, b, r2_vs, r2_hc, paper_in_region, status FROM exponent_search WHERE model = 'hertz_dmt'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d^3/2).
campaign: hertz-dmt-plug
description: Hertz-DMT exponent test inside the plug regime, N_c^eff 0.6-2.0 at both stiffnesses, theta = 29 deg, 10 x 10 x 16 box
scene: incline
model: hertz_dmt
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
  Nc: [130.0, 156.9, 77.8, 319.5, 158.4, 468.7, 581.6, 115.8, 90.5, 264.6, 177.9]
  kn: [6.4e6, 6.4e6, 6.4e6, 1.1e8, 1.1e8, 1.1e8, 1.1e8, 6.4e6, 6.4e6, 1.1e8, 1.1e8]
  Q: [8.7, 8.7, 2.5, 8.7, 2.5, 8.7, 8.7, 8.7, 2.5, 8.7, 2.5]
zip:
  - [Nc, kn, Q]
run:
  max_attempts: 3
  time_limit: 3h
