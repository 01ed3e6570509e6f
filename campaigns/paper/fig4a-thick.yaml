# fig4a-thick.yaml: paper Fig. 4A (ACCEPTANCE E6) at reduced scale, with a thicker pile. fig4a.yaml (H = 16 d)
# found narrow windows of steady plug flow: no material flowed at 26 deg, two came to rest at 28 deg, two
# still accelerated at 32 deg (docs/results.md, Fig. 4A). The yield points of one material then lie within
# about 2 m g/d^2 of each other in sigma_zz, and most loci have no usable slope. A Mohr-Coulomb plug gives
# why: the yield point lies at the depth where tau = tau_c + mu sigma, sigma_y = tau_c / (tan(theta) - mu),
# which grows without bound as theta falls towards atan(mu); a pile stops when sigma_y exceeds what its weight
# provides at the base, about phi (6/pi) H cos(theta), roughly H cos(theta) in m g/d^2. A pile twice as thick
# should keep flowing to lower angles, where sigma_y is larger: the lever arm a locus needs. So: the same four
# materials, H = 32 d in the same 10 x 10 d box, at 26, 27 and 28 deg (H = 16 d came to rest at 26 and 28).
# Their points join fig4a's (29-32 deg, H = 16 d) on one locus per material: at a given angle the yield point
# does not depend on H while the plug is thinner than the pile. Materials: (N_c, k_n, Q) = (100, 2e5, 8.7),
# (200, 2e6, 8.7), (200, 2e6, 2.5), (138, 2e6, 0.94), N_c^eff = 1.302, 1.165, 1.591, 1.164 (as fig4a.yaml).
# t-max 800: a thicker pile takes longer to reach steady flow.
# Paper: mu_s^dyn ~ 0.44 for every material, tau_c^dyn ~ 1.31 N_c^eff/d^2 (Eq. 3). ACCEPTANCE E6: mu +- 0.03,
# slope 1.31 +- 0.2. Written 2026-12-22 after fig4a's runs; not run yet.
#   build/sweep run campaigns/paper/fig4a-thick.yaml --db paper.db
#   build/sweep aggregate --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, theta, H, sigma, tau, used, reason FROM dyn_locus ORDER BY Nc, kn, Q, H, theta"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig4a-thick
description: Fig. 4A, dynamic yield loci over theta for four plug-flow materials (E6), 10 x 10 x 32 box
scene: incline
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  Lx: 10
  Ly: 10
  H: 32
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 800
axes:
  Nc: [100, 138, 200]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 2.5, 8.7]
  theta: [26, 27, 28]
exclude:                          # keep (100, 2e5, 8.7), (138, 2e6, 0.94), (200, 2e6, 2.5), (200, 2e6, 8.7)
  - {Nc: 100, kn: 2.0e6}
  - {Nc: 100, Q: [0.94, 2.5]}
  - {Nc: [138, 200], kn: 2.0e5}
  - {Nc: 138, Q: [2.5, 8.7]}
  - {Nc: 200, Q: 0.94}
run:
  max_attempts: 3
  time_limit: 6h
