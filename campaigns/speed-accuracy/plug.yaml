# speed-accuracy/plug.yaml (issue 8; docs/speed-accuracy.md section 5): what each numerical and modelling
# choice costs and changes on a COHESIVE PLUG FLOW, one choice at a time from a base case, plus the stiff
# member of the "equivalent softer material" pair.
#   build/sweep add campaigns/speed-accuracy/plug.yaml --db sa.db && build/sweep resume --db sa.db -j 2
#   scripts/speed-accuracy.sh sa.db           (tables and plots of docs/speed-accuracy.md)
# Base: hooke_jkr, N_c = 92.83, k_n = 2e5, Q = 8.7 (N_c^eff = 1.165, a plug: fig2d gives h_c 6.3 at N_c 100),
# theta = 29, 8 x 8 d box, H = 16 d, base 1.8 d, dt = t_c/50, skin 0.1, windows of 50, steady-tol 0.05 (in the zip),
# t-avg 200, t-max 1000. Each row of the zip changes one thing from the base:
#   rows 1-3   seeds 1, 2, 3 of the base (the seed scatter; also the SOFT member of the pair)
#   rows 4-6   dt = t_c/10, t_c/20, t_c/100
#   row  7     L_x = L_y = 5 (the 10 and 20 d boxes: campaigns/validation/finite-size-plug.yaml, N_c 100)
#   rows 8-9   H = 12, 20
#   row  10    base thickness 3.0 d
#   rows 11-12 the STIFF member (N_c, k_n) = (200, 2e6): N_c' = N_c (k_n'/k_n)^1/3 = 92.83 at k_n' = 2e5
#              keeps N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4 (the paper's eq. for hooke_jkr), seeds 1 and 2
#   row  13    the base with steady-tol 0.001: never "steady", it runs to t-max, and its time series is the
#              long reference of the window / tolerance / t-avg study
#   rows 14-15 seeds 4 and 5 of the base (added when seeds 1-3 scattered by 7% in v^s)
# The averaging window, the steady tolerance and t-avg are studied after the fact on the time series of the
# long reference (row 13; scripts/speed-accuracy.sh); the skin is varied in flow.yaml.
# Units: length d, time (d/g)^1/2, force m g, k_n m g/d.
campaign: sa-plug
description: speed against error on a cohesive plug flow (theta 29, N_c^eff 1.165), one choice at a time
scene: incline
model: hooke_jkr
params:
  Q: 8.7
  theta: 29
  window: 50
  t-avg: 200
  t-max: 1000
axes:
  Nc:             [92.83, 92.83, 92.83, 92.83, 92.83, 92.83, 92.83, 92.83, 92.83, 92.83, 200,   200, 92.83, 92.83, 92.83]
  kn:             [2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e5, 2.0e6, 2.0e6, 2.0e5, 2.0e5, 2.0e5]
  seed:           [1,     2,     3,     1,     1,     1,     1,     1,     1,     1,     1,     2, 1, 4, 5]
  dt-factor:      [50,    50,    50,    10,    20,    100,   50,    50,    50,    50,    50,    50, 50, 50, 50]
  Lx:             [8,     8,     8,     8,     8,     8,     5,     8,     8,     8,     8,     8, 8, 8, 8]
  Ly:             [8,     8,     8,     8,     8,     8,     5,     8,     8,     8,     8,     8, 8, 8, 8]
  H:              [16,    16,    16,    16,    16,    16,    16,    12,    20,    16,    16,    16, 16, 16, 16]
  base-thickness: [1.8,   1.8,   1.8,   1.8,   1.8,   1.8,   1.8,   1.8,   1.8,   3.0,   1.8,   1.8, 1.8, 1.8, 1.8]
  steady-tol:     [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.001, 0.05, 0.05]
zip:
  - [Nc, kn, seed, dt-factor, Lx, Ly, H, base-thickness, steady-tol]
run:
  max_attempts: 2
  threads: 1
  time_limit: 4h
