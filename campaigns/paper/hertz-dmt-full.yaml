# hertz-dmt-full.yaml: the Hertz-DMT collapse (paper's SI Fig. S5, "the Hertz-DMT collapse (b = 3/4, a = 1/3)")
# at the paper's scale, for a cluster. Steady inclines at theta = 29 deg with model hertz_dmt (N = k_n
# delta^3/2 - N_c - gamma_n m_eff (delta/d)^1/2 v_n, gamma_n = (k_n/m)^1/2/Q: solver/contact.h; the SI's dashpot
# is not available, so this Q is our definition) over N_c x k_n x Q, mu_p = 0.5, polydispersity 0.2, in the
# paper's 20 x 20 d periodic box; the paper's box is 20 x 20 x 40 d and its pile height is not stated: H = 20 d
# is our choice.
# Exponents: b = 3/4, a = 1/3, i.e. N_c^eff = N_c (N_c/(k_n d^3/2))^1/3 / Q^3/4. These values come from the
# issue text ("the Hertz-DMT collapse (b = 3/4, a = 1/3)"); the paper's Discussion states the same formula, and
# its SI (Eq. 4, Fig. S5) is not available here. N_c^eff spans 0.03 (N_c = 50, k_n = 2e9, Q = 8.7) to 41.9
# (800, 6.4e6, 0.94); the 10 points above 6 are expected to arrest (which ends a job early).
# Stiffness (k_n in m g/d^3/2): 6.4e6, 1.1e8, 2.0e9 give dem's collision time (3.2145 (m_eff/k_n)^2/5 at impact
# speed (g d)^1/2, lightest pair) within 1.1 % of hooke_jkr's at k_n = 2e5, 2e6, 2e7 m g/d, so the time steps and
# costs match fig3-full's. The largest equilibrium overlap (N_c/k_n)^2/3 is 0.0025 d (N_c = 800, k_n = 6.4e6):
# dem incline --check passes every job.
# Expected: v^s and h_c collapse on master curves of this N_c^eff, and exponent_search's best (a, b) is near
# (1/3, 3/4) (r2_sum_paper and paper_in_region report the paper's point).
#   build/sweep run campaigns/paper/hertz-dmt-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'hertz-dmt-full' ORDER BY Nc_eff"
#   build/sweep aggregate --db paper-full.db --campaign hertz-dmt-full && build/sweep query --db paper-full.db --header "SELECT model, theta, n, a, b, r2_sum, r2_sum_paper, paper_in_region FROM exponent_search"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d^3/2).
campaign: hertz-dmt-full
description: Hertz-DMT N_c^eff collapse (a = 1/3, b = 3/4), N_c x k_n x Q at theta = 29 deg, 20 x 20 x 20 box
scene: incline
model: hertz_dmt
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
  Nc: [50, 100, 200, 400, 800]
  kn: [6.4e6, 1.1e8, 2.0e9]
  Q: [0.94, 2.5, 8.7]
run:
  max_attempts: 4
  time_limit: 2d
