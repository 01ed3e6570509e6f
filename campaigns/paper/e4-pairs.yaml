# e4-pairs.yaml: ACCEPTANCE E4 (the paper's central claim; SI Fig. S4) at reduced scale, for a 2-core machine.
# Steady inclines at theta = 29 deg for two pairs of materials with equal N_c^eff (N_c proportional to
# k_n^1/3 Q^1/6; Hookean-JKR, mu_p = 0.5, polydispersity 0.2), 10 x 10 d periodic box, pile of H = 16 d on the
# 1.8 d rough base, two replicas each (seeds derived from the job identity) for the run-to-run scatter:
#   (N_c, k_n, Q) = (100, 2e5, 8.7) and (215.4, 2e6, 8.7): N_c^eff = 1.302;
#                   (200, 2e6, 8.7) and (138.0, 2e6, 0.94): N_c^eff = 1.165.
# They are written as the product N_c x k_n x Q with the other 12 combinations excluded, because a zip of
# [Nc, kn, Q] is refused: sweep rejects a repeated value within an axis even when the axis is zipped.
# Paper: the same v^s and h_c, and overlapping v_x(z), phi(z) and r.m.s. velocity profiles, within a pair.
# ACCEPTANCE E4: v^s within 10 %, h_c within max(2 d, 15 %), phi(z) within 0.02. Replica 0 of
# (100, 2e5, 8.7) and (200, 2e6, 8.7) is the same job as fig2d's N_c = 100 and fig2e's k_n = 2e6.
#   build/sweep run campaigns/paper/e4-pairs.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, replica, Nc_eff, steady, v_s, h_c, phi_bulk FROM job_results WHERE campaign = 'e4-pairs' ORDER BY round(Nc_eff, 3), Nc, replica"
#   build/sweep query --db paper.db "SELECT r.Nc, r.kn, r.Q, r.replica, p.quantity, p.z, p.value FROM job_profiles p JOIN job_results r USING (job_id) WHERE r.campaign = 'e4-pairs' AND p.quantity IN ('v_x', 'phi', 'v_rms_x') ORDER BY r.job_id, p.quantity, p.i"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: e4-pairs
description: E4, equal-N_c^eff pairs at theta = 29 deg, two replicas, 10 x 10 x 16 box
scene: incline
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  Lx: 10
  Ly: 10
  H: 16
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 600
axes:
  Nc: [100, 138.0, 200, 215.4]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 8.7]
exclude:                          # keep (100, 2e5, 8.7), (215.4, 2e6, 8.7), (200, 2e6, 8.7), (138.0, 2e6, 0.94)
  - {Nc: 100, kn: 2.0e6}
  - {Nc: 100, Q: 0.94}
  - {Nc: [138.0, 200, 215.4], kn: 2.0e5}
  - {Nc: 138.0, Q: 8.7}
  - {Nc: [200, 215.4], Q: 0.94}
replicas: 2
run:
  max_attempts: 3
  time_limit: 3h
