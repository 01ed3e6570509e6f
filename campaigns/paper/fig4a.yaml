# fig4a.yaml: paper Fig. 4A (ACCEPTANCE E6, dynamic Mohr-Coulomb yield) at reduced scale, for a 2-core
# machine. Steady inclines over theta for four materials (N_c, k_n, Q) that flow with a plug at 29 deg
# (Hookean-JKR, mu_p = 0.5, polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the 1.8 d rough
# base. Each steady plug flow gives one yield point (sigma_zz, tau_xz) at the plug/shear interface; the
# points of one material over theta make its dynamic yield locus tau = tau_c^dyn + mu_s^dyn sigma.
# Materials: (N_c, k_n, Q) = (100, 2e5, 8.7), (200, 2e6, 8.7), (200, 2e6, 2.5), (138, 2e6, 0.94), N_c^eff =
# 1.302, 1.165, 1.591, 1.164 ((200, 2e6, 8.7) and (138, 2e6, 0.94) have equal N_c^eff: one locus expected).
# They are written as the product N_c x k_n x Q with the other 14 combinations excluded, because a zip of
# [Nc, kn, Q] is refused: sweep rejects a repeated value within an axis even when the axis is zipped.
# Paper: mu_s^dyn ~ 0.44 for every material, tau_c^dyn ~ 1.31 N_c^eff/d^2 (Eq. 3). ACCEPTANCE E6:
# mu +- 0.03, slope 1.31 +- 0.2. Four angles give four points per locus at most (an arrested or plug-less run
# gives none); fig4a-full.yaml has eight angles and ten materials.
#   build/sweep run campaigns/paper/fig4a.yaml --db paper.db
#   build/sweep aggregate --db paper.db --campaign fig4a
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, tau_c_dyn, tau_c_dyn_se, mu_s_dyn, mu_s_dyn_se, n_dyn, status_dyn FROM material_fits"
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, theta, sigma, tau, used, reason FROM dyn_locus ORDER BY Nc, kn, Q, theta"
#   build/sweep query --db paper.db --header "SELECT * FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig4a
description: Fig. 4A, dynamic yield loci over theta for four plug-flow materials (E6), 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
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
  Nc: [100, 138, 200]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 2.5, 8.7]
  theta: [26, 28, 30, 32]
exclude:                          # keep (100, 2e5, 8.7), (138, 2e6, 0.94), (200, 2e6, 2.5), (200, 2e6, 8.7)
  - {Nc: 100, kn: 2.0e6}
  - {Nc: 100, Q: [0.94, 2.5]}
  - {Nc: [138, 200], kn: 2.0e5}
  - {Nc: 138, Q: [2.5, 8.7]}
  - {Nc: 200, Q: 0.94}
run:
  max_attempts: 3
  time_limit: 3h
