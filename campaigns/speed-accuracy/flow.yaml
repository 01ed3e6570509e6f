# speed-accuracy/flow.yaml (issue 8; docs/speed-accuracy.md section 5): what each numerical and modelling
# choice costs and changes on a COHESIONLESS dense flow, one choice at a time from a base case.
#   build/sweep add campaigns/speed-accuracy/flow.yaml --db sa.db && build/sweep resume --db sa.db -j 2
#   scripts/speed-accuracy.sh sa.db
# Base: hooke_jkr, N_c = 0, k_n = 2e5, Q = 8.7, theta = 27, 8 x 8 d box, H = 12 d, base 1.8 d,
# dt = t_c/50, skin 0.1, windows of 50, steady-tol 0.05 (in the zip), t-avg 200, t-max 1000. Each row of the zip changes
# one thing from the base:
#   rows 1-5   seeds 1 to 5 of the base (the seed scatter)
#   rows 6-9   dt = t_c/10, t_c/20, t_c/100, t_c/200 (t_c/200: the converged reference)
#   rows 10-11 L_x = L_y = 5, 12
#   rows 12-13 H = 8, 16
#   rows 14-15 base thickness 1.2, 3.0 d
#   rows 16-17 skin 0.05, 0.3 d (the list is exact at any skin: only rounding order and cost change)
#   row  18    the base with steady-tol 0.001: never "steady", it runs to t-max, and its time series is the
#              long reference of the window / tolerance / t-avg study
# Units: length d, time (d/g)^1/2, force m g, k_n m g/d.
campaign: sa-flow
description: speed against error on a cohesionless dense flow (theta 27, H 12), one choice at a time
scene: incline
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.7
  theta: 27
  window: 50
  t-avg: 200
  t-max: 1000
axes:
  seed:           [1,   2,   3,   4,   5,   1,   1,   1,   1,   1,   1,   1,   1,   1,   1,   1,    1, 1]
  dt-factor:      [50,  50,  50,  50,  50,  10,  20,  100, 200, 50,  50,  50,  50,  50,  50,  50,   50, 50]
  Lx:             [8,   8,   8,   8,   8,   8,   8,   8,   8,   5,   12,  8,   8,   8,   8,   8,    8, 8]
  Ly:             [8,   8,   8,   8,   8,   8,   8,   8,   8,   5,   12,  8,   8,   8,   8,   8,    8, 8]
  H:              [12,  12,  12,  12,  12,  12,  12,  12,  12,  12,  12,  8,   16,  12,  12,  12,   12, 12]
  base-thickness: [1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8, 1.2, 3.0, 1.8,  1.8, 1.8]
  skin:           [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.05, 0.3, 0.1]
  steady-tol:     [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.001]
zip:
  - [seed, dt-factor, Lx, Ly, H, base-thickness, skin, steady-tol]
run:
  max_attempts: 2
  threads: 1
  time_limit: 4h
