# d1-d4-full.yaml: ACCEPTANCE D1-D4 at Silbert's scale: the grains, theta = 21-25 deg and settings of
# d1-d4.yaml in a 20 x 10 d box with H = 40 d (Silbert et al. 2001; about 9,200 grains), t-max 3000. For a
# cluster (the SLURM backend).
#   build/sweep run campaigns/paper/d1-d4-full.yaml --db paper-full.db --backend slurm --time 2-00:00:00
# Units: length d, time (d/g)^1/2, force m g (k_n in m g/d).
campaign: d1-d4-full
description: ACCEPTANCE D1-D4, Silbert's cohesionless monodisperse chute at theta = 21-25 deg, Silbert's 20 x 10 box, H = 40
scene: incline
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.944
  mu: 0.5
  polydispersity: 0
  Lx: 20
  Ly: 10
  H: 40
  window: 100
  steady-tol: 0.02
  t-avg: 500
  t-max: 3000
axes:
  theta: [21, 22, 23, 24, 25]
run:
  max_attempts: 3
  time_limit: 2d
