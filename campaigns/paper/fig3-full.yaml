# fig3-full.yaml: paper Fig. 3 (ACCEPTANCE E5, and the (a, b) exponent search of Eq. 2) at the paper's
# scale, for a cluster. Steady inclines at theta = 29 deg over the product N_c x k_n x Q (Hookean-JKR,
# mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d periodic box; the paper's box is 20 x 20 x 40 d and
# its pile height is not stated: H = 20 d is our choice. N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4 spans 0.046
# (N_c = 50, k_n = 2e7, Q = 8.7) to 11.8 (N_c = 300, k_n = 2e5, Q = 0.94); the 8 points at N_c^eff >= 3.68 are
# expected to arrest at 29 deg (the paper's N_c = 200 at k_n = 2e5, N_c^eff = 3.68, does), which ends a job
# early (after a window or two and t-avg).
# Paper: v^s and h_c fall on master curves of N_c^eff with a = 1/2, b = 1/4 (the best R2_vs + R2_hc); no plug
# below N_c^eff ~ 0.6, a plug above (ACCEPTANCE E5: onset 0.6 +- 0.15).
# No point is excluded: the largest equilibrium overlap 4 N_c/k_n is 0.006 d (N_c = 300, k_n = 2e5), far
# inside the 0.1 x 0.8 d that dem refuses (dem incline --check passes every job).
# Cost: the 15 k_n = 2e7 jobs take 10 times the steps of the 2e5 ones (up to ~3 days each on one core,
# README.md): they pass the 2-day limit once and resume from their checkpoints.
#   build/sweep run campaigns/paper/fig3-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'fig3-full' ORDER BY Nc_eff"
#   build/sweep aggregate --db paper-full.db --campaign fig3-full && build/sweep query --db paper-full.db --header "SELECT model, theta, a, b, r2_vs, r2_hc, a_lo, a_hi, b_lo, b_hi FROM exponent_search"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: fig3-full
description: Fig. 3, v^s and h_c against N_c^eff, N_c x k_n x Q at theta = 29 deg (E5), 20 x 20 x 20 box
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
  Nc: [50, 100, 150, 200, 300]
  kn: [2.0e5, 2.0e6, 2.0e7]
  Q: [0.94, 2.5, 8.7]
run:
  max_attempts: 4
  time_limit: 2d
