# speed-accuracy/softer-2e7.yaml (issue 8; docs/speed-accuracy.md section 6): the "equivalent softer
# material" at k_n = 2e7. The paper's N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4 (hooke_jkr) is unchanged when
# N_c' = N_c (k_n'/k_n)^1/3 at fixed Q: (N_c, k_n) = (200, 2e7) maps to (43.09, 2e5), N_c^eff = 0.541, and the
# soft member takes a sqrt(100) = 10 times larger time step. A 5 x 5 d box, H = 12 d (the stiff run is
# 10 times the steps of the soft one: about 25 CPU minutes here), theta = 29; soft seeds 1-3 (the scatter),
# stiff seed 1. The k_n = 2e6 pair is in plug.yaml (rows 1-3 against 11-12).
#   build/sweep add campaigns/speed-accuracy/softer-2e7.yaml --db sa.db && build/sweep resume --db sa.db -j 2
# Units: length d, time (d/g)^1/2, force m g, k_n m g/d.
campaign: sa-softer-2e7
description: stiff (200, 2e7) against its N_c^eff-equivalent softer material (43.09, 2e5), theta 29, 5 x 5 x 12
scene: incline
model: hooke_jkr
params:
  Q: 8.7
  theta: 29
  Lx: 5
  Ly: 5
  H: 12
  window: 50
  steady-tol: 0.05
  t-avg: 200
  t-max: 1000
axes:
  Nc:   [43.09, 43.09, 43.09, 200]
  kn:   [2.0e5, 2.0e5, 2.0e5, 2.0e7]
  seed: [1,     2,     3,     1]
zip:
  - [Nc, kn, seed]
run:
  max_attempts: 2
  threads: 1
  time_limit: 4h
