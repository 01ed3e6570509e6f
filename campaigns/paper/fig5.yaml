# fig5.yaml: paper Fig. 5 (ACCEPTANCE E8, local rheology mu(I, C^eff) and phi(I, C^eff)) at reduced scale, for
# a 2-core machine. Steady inclines over theta = 24, 27, 30 deg and N_c = 0, 50, 100, 200 at k_n = 2e5 m g/d,
# Q = 8.70 (Hookean-JKR, mu_p = 0.5, polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the 1.8 d
# rough base. The depth profiles of every steady flowing run are pooled (sweep aggregate, docs/analysis.md):
# local mu = tau_xz/sigma_zz, I and C^eff = N_c^eff/(sigma_zz d^2), dropping I < 0.01 and six 1-d samples by
# each boundary, binned by 0.02 in C^eff and 0.01 in I. A 16 d pile keeps only a few samples per run once
# 12 d are dropped at the edges; fig5-full.yaml has 20 d piles and six angles.
# Paper: mu(I -> 0, C^eff) ~ 0.44 + 1.31 C^eff, mu rising with C^eff at small I and the curves merging at high
# I; phi falling with C^eff. ACCEPTANCE E8: intercepts within 0.03, trends pass/fail. Runs that arrest
# (cohesive at low theta) or never become steady contribute nothing.
# The paper pooled every run (theta 20-34, N_c 0-200, k_n 2e5-2e7, Q 0.94-8.7): aggregate without --campaign
# pools every steady incline of the database (fig2d/e/f, fig3, fig4a, e4-pairs as well), per model.
#   build/sweep run campaigns/paper/fig5.yaml --db paper.db
#   build/sweep aggregate --db paper.db --campaign fig5       (or without --campaign: the whole database)
#   build/sweep query --db paper.db --header "SELECT c_bin, C_eff_mean, n, mu0, mu0_se, phi_mean, status FROM rheology_cbins WHERE model = 'hooke_jkr' ORDER BY c_bin"
#   build/sweep query --db paper.db --header "SELECT c_bin, I_mean, mu_mean, mu_se, phi_mean, phi_se FROM rheology_bins WHERE model = 'hooke_jkr' ORDER BY c_bin, i_bin"
#   build/sweep query --db paper.db --header "SELECT * FROM scaling_fits WHERE relation = 'mu0~C_eff'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig5
description: Fig. 5, local rheology from steady inclines, theta x N_c at k_n = 2e5 (E8), 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  Lx: 10
  Ly: 10
  H: 16
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 600
axes:
  theta: [24, 27, 30]
  Nc: [0, 50, 100, 200]
run:
  max_attempts: 3
  time_limit: 3h
