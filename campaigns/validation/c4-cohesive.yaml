# c4-cohesive.yaml: ACCEPTANCE C4 (steady chute force balance, 2% in the bulk) for a cohesive case: the
# steady E2 layer theta = 29 deg, N_c = 50 (N_c^eff = 0.46), k_n = 2e5, Q = 8.7, 8 x 8 x 12, with a tighter
# steady-state test (2% over 50-unit windows) and a longer average (300) than e2.yaml, whose run of the same
# layer (steady-tol 0.05, t-avg 150) was not steady enough for 2% in tau_xz (base balance x 1.013).
#   build/sweep run campaigns/validation/c4-cohesive.yaml --db validation.db
#   bash campaigns/validation/c4check.sh RUN_DIR/result.h5 29
# Units: length d, time (d/g)^1/2, force m g.
campaign: c4-cohesive
description: cohesive steady incline for C4 (theta 29, N_c 50, 8 x 8 x 12, steady-tol 0.02, t-avg 300)
scene: incline
model: hooke_jkr
params:
  Nc: 50
  kn: 2.0e5
  Q: 8.7
  theta: 29
  Lx: 8
  Ly: 8
  H: 12
  window: 50
  steady-tol: 0.02
  t-avg: 300
  t-max: 1200
  sample-every: 0.05
axes:
  seed: [1]
run:
  max_attempts: 2
  time_limit: 3h
