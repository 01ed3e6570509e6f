# hertz-dmt.yaml: the Hertz-DMT collapse (paper's SI Fig. S5, "the Hertz-DMT collapse (b = 3/4, a = 1/3)") at
# reduced scale, for a 2-core machine. Steady inclines at theta = 29 deg with model hertz_dmt (N = k_n
# delta^3/2 - N_c - gamma_n m_eff (delta/d)^1/2 v_n, gamma_n = (k_n/m)^1/2/Q: solver/contact.h; the SI's dashpot
# is not available, so this Q is our definition) over N_c x k_n x Q, mu_p = 0.5, polydispersity 0.2, 10 x 10 d
# periodic box, pile of H = 16 d on the 1.8 d rough base.
# Exponents: b = 3/4, a = 1/3, i.e. N_c^eff = N_c (N_c/(k_n d^3/2))^1/3 / Q^3/4. These values come from the
# issue text ("the Hertz-DMT collapse (b = 3/4, a = 1/3)"); the paper's Discussion states the same formula, and
# its SI (Eq. 4, Fig. S5) is not available here. N_c^eff spans 0.19 (N_c = 100, k_n = 1.1e8, Q = 8.7) to 7.98
# (400, 6.4e6, 2.5).
# Stiffness (k_n in m g/d^3/2): 6.4e6 and 1.1e8 give dem's collision time (3.2145 (m_eff/k_n)^2/5 at impact
# speed (g d)^1/2, lightest pair) within 1.1 % of hooke_jkr's at k_n = 2e5 and 2e6 m g/d, so the time steps and
# costs match fig3's (hertz-dmt-full.yaml adds 2.0e9, the match of 2e7). The largest equilibrium overlap
# (N_c/k_n)^2/3 is 0.0016 d (N_c = 400, k_n = 6.4e6): dem incline --check passes every job.
# Expected: v^s and h_c collapse on master curves of this N_c^eff, and exponent_search's best (a, b) is near
# (1/3, 3/4) (r2_sum_paper and paper_in_region report the paper's point).
#   build/sweep run campaigns/paper/hertz-dmt.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, steady, arrested, v_s, h_c FROM job_results WHERE campaign = 'hertz-dmt' ORDER BY Nc_eff"
#   build/sweep aggregate --db paper.db --campaign hertz-dmt && build/sweep query --db paper.db --header "SELECT model, theta, n, a, b, r2_sum, r2_sum_paper, paper_in_region FROM exponent_search"
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d^3/2).
campaign: hertz-dmt
description: Hertz-DMT N_c^eff collapse (a = 1/3, b = 3/4), N_c x k_n x Q at theta = 29 deg, 10 x 10 x 16 box
scene: incline
model: hertz_dmt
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
  Nc: [100, 200, 400]
  kn: [6.4e6, 1.1e8]
  Q: [2.5, 8.7]
run:
  max_attempts: 3
  time_limit: 3h
