# speed-accuracy-softer.yaml (issue 8): the "equivalent softer material". The paper's N_c^eff =
# N_c (N_c/k_n)^1/2 / Q^1/4 is unchanged when N_c' = N_c (k_n'/k_n)^1/3 at fixed Q, so a stiff cohesive
# grain (N_c, k_n) should flow like a softer one (N_c', k_n') that allows a sqrt(k_n/k_n') times larger
# time step. Pair: (N_c, k_n) = (200, 2e6) against (92.83, 2e5) (N_c^eff = 1.165 both), theta = 29 deg,
# Q = 8.7, an 8 x 8 x 24 box (the E2 H = 24 set-up). Compare v^s, h_c, phi_bulk and the profiles, and the
# wall time (speed gained).
#   build/sweep run campaigns/speed-accuracy-softer.yaml --db validation.db
# Units: length d, time (d/g)^1/2, force m g.
campaign: softer
description: stiff (200, 2e6) against its N_c^eff-equivalent softer material (92.83, 2e5), theta 29, 8 x 8 x 24
scene: incline
model: hooke_jkr
params:
  Q: 8.7
  theta: 29
  Lx: 8
  Ly: 8
  H: 24
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 400
axes:
  Nc: [92.83, 200]
  kn: [2.0e5, 2.0e6]
zip:
  - [Nc, kn]
run:
  max_attempts: 2
  time_limit: 3h
