# c4.yaml: ACCEPTANCE C4 (steady chute force balance, 2% in the bulk), D3/D6 (Bagnold profile, R^2 >= 0.99)
# and C5 (base traction) on a cohesionless steady incline: theta = 25 deg, an 8 x 8 d box, H = 12 d (about
# 850 flowing grains), k_n = 2e5, Q = 8.7. The cohesive C4 case is the steady plug flow of e2.yaml.
# The balance is checked from result.h5 by c4check.sh:
#   build/sweep run campaigns/validation/c4.yaml --db validation.db
#   bash campaigns/validation/c4check.sh RUN_DIR/result.h5 25
# Units: length d, time (d/g)^1/2, force m g.
campaign: c4
description: cohesionless steady incline for C4, C5, D3 (theta 25, 8 x 8 x 12)
scene: incline
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.7
  theta: 25
  Lx: 8
  Ly: 8
  H: 12
  t-collapse: 2
  window: 20
  steady-tol: 0.05
  t-avg: 100
  t-max: 400
  sample-every: 0.05
axes:
  seed: [1]
run:
  max_attempts: 2
  time_limit: 2h
