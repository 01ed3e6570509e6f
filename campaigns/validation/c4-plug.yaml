# c4-plug.yaml: ACCEPTANCE C4 (steady-chute force balance, 2% in the bulk) on a cohesive plug flow (issue 4):
# the reduced Fig. 2D N_c = 100 layer (theta = 29 deg, k_n = 2e5, Q = 8.7, 10 x 10 x 16 d; fig2d.yaml gave
# steady at t ~ 260, h_c = 6.3), averaged for 400 (d/g)^1/2 (ACCEPTANCE C4 asks for >= 200; the cohesive
# plug's stresses fluctuate with long correlation: 150 units left deviations of ~1-2.7% of either sign),
# CG snapshots every 0.05.
#   build/sweep run campaigns/validation/c4-plug.yaml --db validation.db -j 1
#   campaigns/validation/c4check.sh RUN_DIR/result.h5 29      (RUN_DIR: job_results.run_dir)
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2.
campaign: c4-plug
description: C4 force balance on the reduced Fig. 2D plug flow (N_c 100, H 16), t-avg 400
scene: incline
model: hooke_jkr
params:
  Nc: 100
  kn: 2.0e5
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  Lx: 10
  Ly: 10
  H: 16
  window: 50
  steady-tol: 0.05
  t-avg: 400
  sample-every: 0.05
  t-max: 1200
run:
  max_attempts: 2
  time_limit: 6h
