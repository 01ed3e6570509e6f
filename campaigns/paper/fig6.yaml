# fig6.yaml: paper Fig. 6 (ACCEPTANCE E9, the compaction master curve) at reduced scale, for a 2-core machine.
# Superseded for the cohesive piles by fig6-rest.yaml (2026-12-22): they ring above the 1e-8 criterion and never
# settle (fig6-rest.yaml says why); its four cohesive jobs are cancelled, its two cohesionless piles kept.
# Poured piles (scene pile, theta = 0 by construction): a pile of H = 16 d in a 10 x 10 d periodic box on the
# 1.8 d rough base settles until the kinetic energy per grain stays below 1e-8 m g d (or t-max), then the
# profiles are averaged for t-avg = 50. Hookean-JKR, Q = 8.70, mu_p = 0.5, polydispersity 0.2; N_c = 0, 100,
# 400 at k_n = 2e5 and 2e6 (N_c^eff = 0, 1.302, 10.42 and 0, 0.412, 3.294). Each pile gives phi(z) against
# C^eff(z) = N_c^eff/(sigma_zz d^2) and C(z) = N_c/(sigma_zz d^2) (points next to the base and the surface
# dropped, as in the paper). fig6-full.yaml adds N_c = 50, 200 and Q = 0.94 in a 20 x 20 box.
# Paper: phi(C^eff) of all piles on one master curve; phi(C) not (inset). ACCEPTANCE E9: collapse within 0.01,
# non-collapse by more than 0.02. sweep aggregate measures it (pile_samples, pile_collapse, the E9 rows of
# paper_comparison; docs/analysis.md); the raw points are also in job_profiles (third query).
#   build/sweep run campaigns/paper/fig6.yaml --db paper.db
#   build/sweep query --db paper.db --header "SELECT Nc, kn, Q, Nc_eff, phi_bulk FROM job_results WHERE campaign = 'fig6' ORDER BY Nc, kn"
#   build/sweep aggregate --db paper.db && build/sweep query --db paper.db --header "SELECT * FROM pile_collapse"
#   build/sweep query --db paper.db --header "SELECT r.Nc, r.kn, r.Q, a.z, a.value AS phi, r.Nc_eff / b.value AS C_eff, r.Nc / b.value AS C FROM job_results r JOIN job_profiles a ON a.job_id = r.job_id AND a.quantity = 'phi' JOIN job_profiles b ON b.job_id = r.job_id AND b.quantity = 'sigma_zz' AND b.i = a.i WHERE r.campaign = 'fig6' AND b.value > 0 ORDER BY r.job_id, a.i"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig6
description: Fig. 6, poured piles at theta = 0, N_c x k_n (E9), 10 x 10 x 16 box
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
  t-max: 1000
axes:
  Nc: [0, 100, 400]
  kn: [2.0e5, 2.0e6]
run:
  max_attempts: 3
  time_limit: 3h
