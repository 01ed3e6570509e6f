# finite-size.yaml: which box is enough (issue 4): v^s and h_c of the same incline in L x L boxes,
# L = 8, 10, 20 (the paper's is 20), theta = 29 deg, N_c = 50 (a steady flow without plug, E2) and the
# seed-to-seed scatter at L = 8 (three seeds), so a size effect is called one only beyond the scatter.
# (The e2.yaml job at N_c = 50, H = 12 is a fourth L = 8 sample: its seed is derived from its identity.)
#   build/sweep run campaigns/validation/finite-size.yaml --db validation.db
#   build/sweep query --db validation.db --header "SELECT Lx, seed, steady, v_s, h_c, phi_bulk, wall_s FROM job_results j JOIN jobs USING(hash) WHERE campaign = 'finite-size'"
# Units: length d, time (d/g)^1/2, force m g.
campaign: finite-size
description: box-size check L = 8, 10, 20 at theta 29, N_c 50, H 12 (plus seeds at L = 8)
scene: incline
model: hooke_jkr
params:
  Nc: 50
  kn: 2.0e5
  Q: 8.7
  theta: 29
  H: 12
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 400
axes:
  Lx: [8, 10, 20]
  Ly: [8, 10, 20]
  seed: [1, 2, 3]
zip:
  - [Lx, Ly]
exclude:
  - {Lx: [10, 20], seed: [2, 3]}
run:
  max_attempts: 2
  time_limit: 3h
