# fig3.yaml: paper Fig. 3 (ACCEPTANCE E5, and the (a, b) exponent search of Eq. 2) at reduced scale, for a
# 2-core machine. Steady inclines at theta = 29 deg over the product N_c x k_n x Q (Hookean-JKR, mu_p = 0.5,
# polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the 1.8 d rough base. N_c^eff =
# N_c (N_c/k_n)^1/2 / Q^1/4 spans 0.146 (N_c = 50, k_n = 2e6, Q = 8.7) to 5.03 (N_c = 200, k_n = 2e5, Q = 2.5).
# Paper: v^s and h_c fall on master curves of N_c^eff with a = 1/2, b = 1/4 (the best R2_vs + R2_hc); no plug
# below N_c^eff ~ 0.6, a plug above (ACCEPTANCE E5: onset 0.6 +- 0.15).
# No point is excluded: the largest equilibrium overlap 4 N_c/k_n is 0.004 d (N_c = 200, k_n = 2e5), far
# inside the 0.1 x 0.8 d that dem refuses (dem incline --check passes every job).
# Shared jobs (one job in one database): fig2e/fig2f's (200, 2e6, 8.7), fig2d's (50|100|200, 2e5, 8.7).
#   build/sweep run campaigns/paper/fig3.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig3' ORDER BY Nc_eff"
#   build/sweep aggregate --db paper.db --campaign fig3 && build/sweep query --db paper.db --header "SELECT model, theta, a, b, r2_vs, r2_hc, a_lo, a_hi, b_lo, b_hi FROM exponent_search"
#   build/sweep query --db paper.db --header "SELECT * FROM plug_onset"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig3
description: Fig. 3, v^s and h_c against N_c^eff, N_c x k_n x Q at theta = 29 deg (E5), 10 x 10 x 16 box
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
  Nc: [50, 100, 200]
  kn: [2.0e5, 2.0e6]
  Q: [2.5, 8.7]
run:
  max_attempts: 3
  time_limit: 3h
