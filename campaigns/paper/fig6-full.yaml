# fig6-full.yaml: paper Fig. 6 (ACCEPTANCE E9, the compaction master curve) at the paper's scale, for a cluster.
# Superseded by fig6-rest-full.yaml (2026-12-22): cohesive piles ring above this file's 1e-8 rest criterion
# and never settle (fig6-rest.yaml says why).
# Poured piles (scene pile, theta = 0 by construction) "in the same periodic box as used above": 20 x 20 d on
# the 1.8 d rough base; the paper does not state the pile height, H = 20 d is our choice. A pile settles until
# the kinetic energy per grain stays below 1e-8 m g d (or t-max = 2000), then the profiles are averaged for
# t-avg = 50. Hookean-JKR, mu_p = 0.5, polydispersity 0.2; N_c = 0, 50, 100, 200, 400 x k_n = 2e5, 2e6 x
# Q = 0.94, 8.7 (N_c^eff from 0.146 to 18.2). Each pile gives phi(z) against C^eff(z) = N_c^eff/(sigma_zz d^2)
# and C(z) = N_c/(sigma_zz d^2) (points next to the base and the surface dropped, as in the paper).
# Paper: phi(C^eff) of all piles on one master curve; phi(C) not (inset). ACCEPTANCE E9: collapse within 0.01,
# non-collapse by more than 0.02. sweep aggregate measures it (pile_samples, pile_collapse, the E9 rows of
# paper_comparison; docs/analysis.md); the raw points are also in job_profiles (third query).
#   build/sweep run campaigns/paper/fig6-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep query --db paper-full.db --header "SELECT Nc, kn, Q, Nc_eff, phi_bulk FROM job_results WHERE campaign = 'fig6-full' ORDER BY Nc, kn, Q"
#   build/sweep aggregate --db paper-full.db && build/sweep query --db paper-full.db --header "SELECT * FROM pile_collapse"
#   build/sweep query --db paper-full.db --header "SELECT r.Nc, r.kn, r.Q, a.z, a.value AS phi, r.Nc_eff / b.value AS C_eff, r.Nc / b.value AS C FROM job_results r JOIN job_profiles a ON a.job_id = r.job_id AND a.quantity = 'phi' JOIN job_profiles b ON b.job_id = r.job_id AND b.quantity = 'sigma_zz' AND b.i = a.i WHERE r.campaign = 'fig6-full' AND b.value > 0 ORDER BY r.job_id, a.i"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig6-full
description: Fig. 6, poured piles at theta = 0, N_c x k_n x Q (E9), 20 x 20 x 20 box
scene: pile
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  Lx: 20
  Ly: 20
  H: 20
  t-avg: 50
  t-max: 2000
axes:
  Nc: [0, 50, 100, 200, 400]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 8.7]
run:
  max_attempts: 3
  time_limit: 2d
