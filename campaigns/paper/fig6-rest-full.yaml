# fig6-rest-full.yaml: fig6-rest.yaml (poured piles settled to ke-rest = 1e-5 m g d per grain, the level
# ringing cohesive piles reach) at the paper's scale, for a cluster: fig6-full.yaml's 5 N_c x 2 k_n x 2 Q in a
# 20 x 20 x 20 box, t-max 2000. Supersedes fig6-full.yaml, whose C3 criterion (1e-8) cohesive piles do not
# reach (fig6-rest.yaml says why).
#   build/sweep run campaigns/paper/fig6-rest-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db && build/sweep query --db paper-full.db --header "SELECT * FROM pile_collapse"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2 (k_n in m g/d).
campaign: fig6-rest-full
description: Fig. 6, poured piles at theta = 0 settled to a KE cohesive piles reach, N_c x k_n x Q (E9), 20 x 20 x 20 box
scene: pile
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  Lx: 20
  Ly: 20
  H: 20
  t-avg: 50
  ke-rest: 1.0e-5
  t-max: 2000
axes:
  Nc: [0, 50, 100, 200, 400]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 8.7]
run:
  max_attempts: 3
  time_limit: 2d
