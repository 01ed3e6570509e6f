# demo.yaml: a real sweep that finishes in a few minutes on 2 cores (README's main command):
#   build/sweep run campaigns/demo.yaml --db demo.db
#   sqlite3 demo.db "SELECT Nc, theta, Nc_eff, v_s, h_c, phi_bulk, steady FROM job_results ORDER BY Nc, theta"
# Small-box steady inclines (8 x 8 d periodic box, pile of 8 d on a rough base) over the pull-off force
# N_c and the inclination theta, with the paper's Hookean-JKR law. The stiffness is softer than the paper's
# 2e5 (k_n = 2e4, so the time step is 3x longer) to keep each run near 15 s of CPU; the adhesion number that
# matters, N_c^eff = N_c (N_c/k_n)^1/2 / Q^1/4, spans 0 to about 1 here, the range where the paper's flows
# go from Bagnold-like to plug flow and arrest. Each run is collapsed at 45 deg for 5 (d/g)^1/2, lowered to
# theta, and run to t = 150 with steady-state detection on windows of 15; `steady` says whether it got there.
campaign: demo
description: small-box cohesive inclines over N_c and theta (hooke_jkr)
scene: incline
model: hooke_jkr
params:
  kn: 2.0e4
  Q: 8.7
  Lx: 8
  Ly: 8
  H: 8
  t-collapse: 5
  window: 15
  t-avg: 30
  t-max: 150
axes:
  Nc: [0, 10, 20, 40]
  theta: [23, 26]
run:
  max_attempts: 3
  time_limit: 15m
