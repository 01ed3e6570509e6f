# e2.yaml: ACCEPTANCE E2 / paper Fig. 2D at reduced size. N_c sweep at theta = 29 deg with the paper's
# Hookean-JKR law, k_n = 2e5 m g/d, Q = 8.70; an 8 x 8 d periodic box (the paper's is 20 x 20, see the
# finite-size check in docs/validation.md) and a pile of H = 12 d on the 1.8 d rough base (about 850
# flowing grains: a few core-minutes per job).
# ACCEPTANCE E2 adds N_c = 150. Expected (paper): Bagnold profiles without plug for N_c <= 50, a plug at N_c = 100, arrest at N_c = 200,
# v^s decreasing with N_c.
#   build/sweep run campaigns/validation/e2.yaml --db validation.db -j 1
#   build/sweep query --db validation.db --header "SELECT Nc, steady, arrested, v_s, h_c, has_plug FROM job_results WHERE campaign = 'e2' ORDER BY Nc"
# Units: length d, time (d/g)^1/2, force m g.
campaign: e2
description: N_c sweep at theta = 29 deg (ACCEPTANCE E2, paper Fig. 2D), 8 x 8 x 12 box
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
  theta: 29
  Lx: 8
  Ly: 8
  H: 12
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 400
axes:
  Nc: [0, 10, 25, 50, 100, 150, 200]
run:
  max_attempts: 2
  time_limit: 2h
