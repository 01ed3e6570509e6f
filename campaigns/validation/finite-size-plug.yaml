# finite-size-plug.yaml: which box is enough for a plug flow (issue 4): v^s and h_c of the reduced Fig. 2D
# plug case (theta = 29 deg, N_c = 100, k_n = 2e5, Q = 8.7, H = 16: fig2d.yaml's N_c = 100 job, h_c ~ 6 d) in
# the reduced 10 x 10 box (seeds 1, 2; fig2d.yaml's own job is a third sample, its seed derived from its
# identity) and in the paper's 20 x 20 box (seed 1), so a size effect is called one only beyond the seed
# scatter at L = 10. Same windows, tolerance and durations as fig2d.yaml.
#   build/sweep run campaigns/validation/finite-size-plug.yaml --db validation.db -j 1
#   build/sweep query --db validation.db --header "SELECT Lx, seed, steady, arrested, v_s, h_c, phi_bulk, wall_s FROM job_results r JOIN jobs j ON j.id = r.job_id WHERE campaign = 'finite-size-plug' ORDER BY Lx, seed"
# Units: length d, time (d/g)^1/2, force m g.
campaign: finite-size-plug
description: box-size check on a plug flow, L = 10 (2 seeds) and 20, theta 29, N_c 100, H 16
scene: incline
model: hooke_jkr
params:
  Nc: 100
  kn: 2.0e5
  Q: 8.7
  mu: 0.5
  polydispersity: 0.2
  theta: 29
  H: 16
  window: 50
  steady-tol: 0.05
  t-avg: 150
  t-max: 600
axes:
  Lx: [20, 10]
  Ly: [20, 10]
  seed: [1, 2]
zip:
  - [Lx, Ly]
exclude:
  - {Lx: [20], seed: [2]}
run:
  max_attempts: 2
  time_limit: 6h
