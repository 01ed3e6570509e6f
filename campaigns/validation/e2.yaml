# e2.yaml: ACCEPTANCE E2 / paper Fig. 2D at reduced size. N_c sweep at theta = 29 deg with the paper's
# Hookean-JKR law, k_n = 2e5 m g/d, Q = 8.70; an 8 x 8 d periodic box (the paper's is 20 x 20, see the
# finite-size check in docs/validation.md) and piles of H = 12 d and 24 d on the 1.8 d rough base (about 850
# and 1700 flowing grains: a few core-minutes per job). A cohesive pile arrests when the yield stress
# reaches deeper than the pile (h_stop grows with N_c): H = 12 shows it at N_c = 100, H = 24 is the paper's case.
# ACCEPTANCE E2 adds N_c = 150. Expected (paper): Bagnold profiles without plug for N_c <= 50, a plug at N_c = 100, arrest at N_c = 200,
# v^s decreasing with N_c.
#   build/sweep run campaigns/validation/e2.yaml --db validation.db -j 1
#   build/sweep query --db validation.db --header "SELECT H, Nc, steady, arrested, v_s, h_c, phi_bulk FROM job_results WHERE campaign = 'e2' ORDER BY H, Nc"
# Units: length d, time (d/g)^1/2, force m g.
campaign: e2
description: N_c sweep at theta = 29 deg (ACCEPTANCE E2, paper Fig. 2D), 8 x 8 box, H = 12 and 24
scene: incline
model: hooke_jkr
params:
  kn: 2.0e5
  Q: 8.7
  theta: 29
  Lx: 8
  Ly: 8
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 400
axes:
  H: [12, 24]
  Nc: [0, 10, 25, 50, 100, 150, 200]
run:
  max_attempts: 2
  time_limit: 2h
