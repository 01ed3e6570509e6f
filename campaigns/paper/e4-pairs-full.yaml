# e4-pairs-full.yaml: ACCEPTANCE E4 (the paper's central claim; SI Fig. S4) at the paper's scale, for a cluster.
# Steady inclines at theta = 29 deg for two pairs of materials with equal N_c^eff (N_c proportional to
# k_n^1/3 Q^1/6; Hookean-JKR, mu_p = 0.5, polydispersity 0.2) in the paper's 20 x 20 d periodic box (the paper's
# box is 20 x 20 x 40 d and its pile height is not stated: H = 20 d is our choice), two replicas each (seeds
# derived from the job identity) for the run-to-run scatter:
#   (N_c, k_n, Q) = (100, 2e5, 8.7) and (215.4, 2e6, 8.7): N_c^eff = 1.302;
#                   (200, 2e6, 8.7) and (138.0, 2e6, 0.94): N_c^eff = 1.165.
# They are written as the product N_c x k_n x Q with the other 12 combinations excluded, because a zip of
# [Nc, kn, Q] is refused: sweep rejects a repeated value within an axis even when the axis is zipped.
# Paper: the same v^s and h_c, and overlapping v_x(z), phi(z) and r.m.s. velocity profiles, within a pair.
# ACCEPTANCE E4: v^s within 10 %, h_c within max(2 d, 15 %), phi(z) within 0.02.
#   build/sweep run campaigns/paper/e4-pairs-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Nc, kn, Q, replica, Nc_eff, steady, v_s, h_c, phi_bulk FROM job_results WHERE campaign = 'e4-pairs-full' ORDER BY round(Nc_eff, 3), Nc, replica"
#   build/sweep query --db paper-full.db "SELECT r.Nc, r.kn, r.Q, r.replica, p.quantity, p.z, p.value FROM job_profiles p JOIN job_results r USING (job_id) WHERE r.campaign = 'e4-pairs-full' AND p.quantity IN ('v_x', 'phi', 'v_rms_x') ORDER BY r.job_id, p.quantity, p.i"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: e4-pairs-full
description: E4, equal-N_c^eff pairs at theta = 29 deg, two replicas, 20 x 20 x 20 box
scene: incline
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  Lx: 20
  Ly: 20
  H: 20
  window: 50
  steady-tol: 0.02
  t-avg: 500
  t-max: 3000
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
  time_limit: 2d
