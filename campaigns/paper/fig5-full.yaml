# fig5-full.yaml: paper Fig. 5 (ACCEPTANCE E8, local rheology mu(I, C^eff) and phi(I, C^eff)) at the paper's
# scale, for a cluster. Steady inclines over theta = 22, 24, ..., 32 deg and N_c = 0, 50, 100, 200 at
# k_n = 2e5 m g/d, Q = 8.70 (Hookean-JKR, mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d periodic
# box; the paper's box is 20 x 20 x 40 d and its pile height is not stated: H = 20 d is our choice. The depth
# profiles of every steady flowing run are pooled (sweep aggregate, docs/analysis.md): local mu =
# tau_xz/sigma_zz, I and C^eff = N_c^eff/(sigma_zz d^2), dropping I < 0.01 and six 1-d samples by each
# boundary, binned by 0.02 in C^eff and 0.01 in I.
# Paper: mu(I -> 0, C^eff) ~ 0.44 + 1.31 C^eff, mu rising with C^eff at small I and the curves merging at high
# I; phi falling with C^eff. ACCEPTANCE E8: intercepts within 0.03, trends pass/fail. Runs that arrest
# (cohesive at low theta) or never become steady (cohesionless at the steepest angles) contribute nothing.
# The paper pooled every run (theta 20-34, N_c 0-200, k_n 2e5-2e7, Q 0.94-8.7): aggregate without --campaign
# pools every steady incline of the database, per model.
#   build/sweep run campaigns/paper/fig5-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db --campaign fig5-full       (or without --campaign: the whole database)
#   build/sweep query --db paper-full.db --header "SELECT c_bin, C_eff_mean, n, mu0, mu0_se, phi_mean, status FROM rheology_cbins WHERE model = 'hooke_jkr' ORDER BY c_bin"
#   build/sweep query --db paper-full.db --header "SELECT * FROM scaling_fits WHERE relation = 'mu0~C_eff'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig5-full
description: Fig. 5, local rheology from steady inclines, theta x N_c at k_n = 2e5 (E8), 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  Lx: 20
  Ly: 20
  H: 20
  window: 50
  steady-tol: 0.02
  t-avg: 500
  t-max: 3000
axes:
  theta: {range: [22, 32, 2]}
  Nc: [0, 50, 100, 200]
run:
  max_attempts: 3
  time_limit: 2d
