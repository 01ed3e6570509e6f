# demo.yaml: a real sweep that finishes in a few minutes on 2 cores (README's main command):
#   build/sweep run campaigns/demo.yaml --db demo.db
#   sqlite3 demo.db "SELECT Nc, theta, Nc_eff, v_s, h_c, phi_bulk, steady, arrested FROM job_results ORDER BY Nc, theta"
# Small-box inclines (5 x 5 d periodic box, a pile of 8 d on the rough base; about 220 grains) over the
# pull-off force N_c and the inclination theta, with the paper's Hookean-JKR law and its stiffness
# k_n = 2e5 m g/d and Q = 8.7. N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4 spans 0 to 0.04 (a thin pile is far more
# cohesive than N_c^eff says: near the surface C = N_c/(sigma_zz d^2) is large). Each run collapses at
# 45 deg for 2 (d/g)^1/2, is lowered to theta, and runs with steady-state detection on windows of 10
# (d/g)^1/2 until t = 150; such a small box fluctuates by several per cent from window to window, hence
# steady-tol 0.1 (the default 0.02 is for the paper's 20 x 20 boxes). Thin cohesive piles stop (arrested: 1)
# where the paper's 40 d deep flows still move: that is the h_stop of a thin layer, not a bug. theta = 25 and
# 27 deg: on the deposited rough base a cohesionless 7 d layer in this box arrested at 24 deg (test_flow).
campaign: demo
description: small-box cohesive inclines over N_c and theta (hooke_jkr, k_n = 2e5, Q = 8.7)
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
  Lx: 5
  Ly: 5
  H: 8
  t-collapse: 2
  window: 10
  steady-tol: 0.1
  t-avg: 20
  t-max: 150
axes:
  Nc: [0, 2, 5, 10]
  theta: [25, 27]
run:
  max_attempts: 3
  time_limit: 15m
