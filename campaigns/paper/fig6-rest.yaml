# fig6-rest.yaml: paper Fig. 6 (ACCEPTANCE E9, the compaction master curve) at reduced scale, for a 2-core
# machine: fig6.yaml's poured piles (H = 16 d in a 10 x 10 d periodic box on the 1.8 d rough base, Hookean-JKR,
# Q = 8.70, mu_p = 0.5, polydispersity 0.2; N_c = 0, 100, 400 at k_n = 2e5 and 2e6: N_c^eff = 0, 1.302, 10.42
# and 0, 0.412, 3.294), settled until the kinetic energy per grain stays below ke-rest = 1e-5 m g d for 4
# samples instead of C3's 1e-8, then averaged for t-avg = 50.
# Why this file (2026-12-22): in fig6.yaml the cohesive piles never settle. The N_c = 100, k_n = 2e5 pile rang
# at 3e-7 to 5e-6 m g d per grain from t = 250 to t = 911 (its checkpoint's series; a whole-pile horizontal
# sway of mean v_x ~1e-4 decaying by 0.7 per 50 time units under it) and would have reached t-max = 1000 with
# nothing averaged (phi NaN); the small piles of docs/speed-accuracy.md (hard cases) behave alike. The
# contacts have no tangential dashpot, so bonded grains keep vibrating. 1e-5 m g d per grain (an rms speed of
# 4.5e-3 (g d)^1/2) is ten times below the ramp's own rest level (1e-3 ke-threshold = 1e-4) and far below any
# flow; a pile ringing at it is static in structure, which is what phi(C^eff) needs. The cohesionless piles
# of fig6.yaml settled to 1e-8 by t = 87-105; here they rerun (ke-rest is part of a job's identity).
# fig6.yaml's four cohesive jobs are cancelled; its two cohesionless piles stay in the database.
# Paper: phi(C^eff) of all piles on one master curve; phi(C) not (inset). ACCEPTANCE E9: collapse within 0.01,
# non-collapse by more than 0.02. sweep aggregate measures it (pile_samples, pile_collapse, the E9 rows of
# paper_comparison; docs/analysis.md).
#   build/sweep run campaigns/paper/fig6-rest.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, phi_bulk, sim_time FROM job_results WHERE campaign = 'fig6-rest' ORDER BY Nc, kn"
#   build/sweep aggregate --db paper.db && build/sweep query --db paper.db --header "SELECT * FROM pile_collapse"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig6-rest
description: Fig. 6, poured piles at theta = 0 settled to a KE cohesive piles reach, N_c x k_n (E9), 10 x 10 x 16 box
scene: pile
model: hooke_jkr
params:
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  Lx: 10
  Ly: 10
  H: 16
  t-avg: 50
  ke-rest: 1.0e-5
  t-max: 1000
axes:
  Nc: [0, 100, 400]
  kn: [2.0e5, 2.0e6]
run:
  max_attempts: 3
  time_limit: 3h
