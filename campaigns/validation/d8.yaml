# d8.yaml: ACCEPTANCE D8, static yield friction for N_c = 0 from the flow-start ramp (paper Fig. 4B
# protocol): a pile of H = 20 d in an 8 x 8 d periodic box settles at theta = 18 deg, then theta rises by
# 0.2 deg steps, each held at least 20 (d/g)^1/2 and until the kinetic energy is steady, until the kinetic
# energy per grain passes 0.1 m g d. Paper: mu_s^stat = tan(theta_start) ~ 0.38 (theta_start ~ 20.8 deg),
# ACCEPTANCE tolerance +-0.03 in mu. More seeds (axis seed) give the seed scatter.
#   build/sweep run campaigns/validation/d8.yaml --db validation.db
#   build/sweep query --db validation.db --header "SELECT seed, theta_start, base_sigma, base_tau FROM job_results WHERE campaign = 'd8'"
# Units: length d, time (d/g)^1/2, force m g.
campaign: d8
description: flow-start ramp, N_c = 0, H = 20, 8 x 8 box (ACCEPTANCE D8)
scene: ramp
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.7
  theta: 18
  dtheta: 0.2
  Lx: 8
  Ly: 8
  H: 20
  window: 10
  steady-tol: 0.05
  t-max: 3000
axes:
  seed: [1]
run:
  max_attempts: 2
  time_limit: 3h
