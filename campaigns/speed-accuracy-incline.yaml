# speed-accuracy-incline.yaml: small incline dt check (issue 8; ACCEPTANCE B2 at test scale; docs/speed-accuracy.md).
#   build/sweep run campaigns/speed-accuracy-incline.yaml --db sa-incline.db -j 2
#   build/sweep query --db sa-incline.db --header "SELECT dt_factor, seed, v_s, phi_bulk, h_c, steady FROM job_results ORDER BY 1, 2"
# A cohesionless 5 x 5 d incline (H = 7: ~190 flowing grains on a 50-grain base) at theta = 24, started from
# the lattice at theta (no collapse stage), k_n = 2e5, Q = 8.7, mu_p = 0.5, p = 0.2 (defaults), steady when
# the last three 20-unit windows agree within 20% (a 5 x 5 box fluctuates by up to +-40% near theta_stop at
# 2%; docs/validation.md), then averaged for 100 (d/g)^1/2 with CG snapshots every 0.02. Time step
# t_c/25, t_c/50 (production) and t_c/100, seeds 1-3. About 4-5 CPU-minutes in all on this machine.
campaign: speed-accuracy-incline
description: cohesionless small-box incline at three time steps (B2 at test scale)
scene: incline
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.7
  Lx: 5
  Ly: 5
  H: 7
  theta: 24
  t-collapse: 0
  window: 20
  steady-tol: 0.2
  t-avg: 100
  sample-every: 0.02
  t-max: 400
axes:
  dt-factor: [25, 50, 100]
  seed: [1, 2, 3]
run:
  max_attempts: 1
