# fig4a-full.yaml: paper Fig. 4A (ACCEPTANCE E6, dynamic Mohr-Coulomb yield) at the paper's scale, for a
# cluster. Steady inclines over theta = 26..33 deg (the range of ACCEPTANCE E6) for ten materials (N_c, k_n, Q)
# that flow with a plug at 29 deg (Hookean-JKR, mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d
# periodic box; the paper's box is 20 x 20 x 40 d and its pile height is not stated: H = 20 d is our choice.
# Each steady plug flow gives one yield point (sigma_zz, tau_xz) at the plug/shear interface; the points of
# one material over theta make its dynamic yield locus tau = tau_c^dyn + mu_s^dyn sigma.
# Materials (N_c^eff): (75, 2e5, 8.7) 0.846, (100, 2e5, 8.7) 1.302, (150, 2e5, 8.7) 2.392, (200, 2e5, 8.7)
# 3.683 (arrested at 29 deg, flows steeper), (200, 2e6, 8.7) 1.165, (200, 2e6, 2.5) 1.591, (200, 2e6, 0.94)
# 2.031, (138, 2e6, 0.94) 1.164, (300, 2e6, 8.7) 2.139, (300, 2e7, 0.94) 1.180. The paper fitted every
# material of its Fig. 3; these ten span N_c^eff 0.85-3.7 with all three k_n and Q. They are written as the
# product N_c x k_n x Q with the other 44 combinations excluded, because a zip of [Nc, kn, Q] is refused:
# sweep rejects a repeated value within an axis even when the axis is zipped.
# Paper: mu_s^dyn ~ 0.44 for every material, tau_c^dyn ~ 1.31 N_c^eff/d^2 (Eq. 3). ACCEPTANCE E6:
# mu +- 0.03, slope 1.31 +- 0.2. Cost: the eight k_n = 2e7 jobs (up to ~3 days each) are a third of it (README.md).
#   build/sweep run campaigns/paper/fig4a-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db --campaign fig4a-full
#   build/sweep query --db paper-full.db --header "SELECT Nc, kn, Q, Nc_eff, tau_c_dyn, tau_c_dyn_se, mu_s_dyn, mu_s_dyn_se, n_dyn, status_dyn FROM material_fits"
#   build/sweep query --db paper-full.db --header "SELECT * FROM scaling_fits WHERE relation = 'tau_c_dyn~Nc_eff'"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig4a-full
description: Fig. 4A, dynamic yield loci over theta = 26..33 for ten plug-flow materials (E6), 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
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
  Nc: [75, 100, 138, 150, 200, 300]
  kn: [2.0e5, 2.0e6, 2.0e7]
  Q: [0.94, 2.5, 8.7]
  theta: {range: [26, 33, 1]}
exclude:                          # keep the ten materials listed above
  - {Nc: [75, 100, 150], kn: [2.0e6, 2.0e7]}
  - {Nc: [75, 100, 150], Q: [0.94, 2.5]}
  - {Nc: 138, kn: [2.0e5, 2.0e7]}
  - {Nc: 138, Q: [2.5, 8.7]}
  - {Nc: 200, kn: 2.0e7}
  - {Nc: 200, kn: 2.0e5, Q: [0.94, 2.5]}
  - {Nc: 300, kn: 2.0e5}
  - {Nc: 300, kn: 2.0e6, Q: [0.94, 2.5]}
  - {Nc: 300, kn: 2.0e7, Q: [2.5, 8.7]}
run:
  max_attempts: 4
  time_limit: 2d
