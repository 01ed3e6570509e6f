# fig4b-flow-full.yaml: paper Fig. 4B (ACCEPTANCE E7, static Mohr-Coulomb yield) at the paper's scale, for a
# cluster, with the paper's preparation (fig4b-flow.yaml is the reduced version; fig4b-full.yaml the same set
# with settled piles). Each pile of height H in the paper's 20 x 20 d periodic box is poured, flows at
# theta-flow for t-flow = 100 (d/g)^1/2, theta is lowered in 0.2 deg steps held t-step = 20 until the pile is
# at rest (dem ramp --prepare flow), then raised in 0.2 deg steps held at least 20 and longer while the pile
# creeps, until the kinetic energy per grain passes 0.1 m g d. The base stresses at theta_start are one point
# of the static locus; H = 10, 15, 20, 30, 40 d give five per material.
# theta-flow per N_c (24, 31, 33, 36 deg for N_c = 0, 50, 100, 200): above the dynamic stopping angle of the
# thinnest pile, estimated from the reduced H = 16 runs (fig2d, fig5: N_c = 50 stops between 24 and 27 deg,
# N_c = 100 between 27 and 29, N_c = 200 arrests at 30) and from one pilot (fig4b-flow.yaml's header). A pile
# that does not flow at theta-flow is only settled there (the result's ke_flow says how fast it flowed).
# Materials: N_c = 0, 50, 100, 200, each with (k_n, Q) = (2e5, 8.7), (2e6, 8.7) and (2e5, 0.94); (2e6, 0.94)
# is excluded (the paper compares two Q at one k_n). Hookean-JKR, mu_p = 0.5, polydispersity 0.2.
# Paper: mu_s^stat ~ 0.38 (N_c = 0), ~ 0.48 (N_c > 0) on the linear thick-pile part; tau_c^stat ~ 0.07 N_c/d^2
# (Eq. 4) whatever k_n and Q. ACCEPTANCE E7: mu +- 0.04, 0.07 +- 0.015, loci within 10 %.
# t-max = 8000 lets a ramp climb from its stopping angle to 90 deg with room for the preparation.
#   build/sweep run campaigns/paper/fig4b-flow-full.yaml --db paper-full.db --backend slurm --partition P --time 2-00:00:00
#   build/sweep aggregate --db paper-full.db --campaign fig4b-flow-full
#   build/sweep query --db paper-full.db --header "SELECT Nc, n_points, n_stat, tau_c_stat, mu_s_stat, status_stat FROM static_fits"
# Units: length d, time (d/g)^1/2, force m g, stress m g/d^2, angles deg (k_n in m g/d).
campaign: fig4b-flow-full
description: Fig. 4B, static yield loci from flow-start ramps on piles left by a stopped flow (the paper's protocol), N_c x (k_n, Q) x H (E7), 20 x 20 box
scene: ramp
model: hooke_jkr
params:
  mu: 0.5
  polydispersity: 0.2
  theta: 15
  prepare: flow
  t-flow: 100
  dtheta-down: 0.2
  dtheta: 0.2
  t-step: 20
  ke-threshold: 0.1
  Lx: 20
  Ly: 20
  t-max: 8000
axes:
  Nc: [0, 50, 100, 200]
  theta-flow: [24, 31, 33, 36]
  kn: [2.0e5, 2.0e6]
  Q: [0.94, 8.7]
  H: [10, 15, 20, 30, 40]
zip:
  - [Nc, theta-flow]
exclude:
  - {kn: 2.0e6, Q: 0.94}
run:
  max_attempts: 4
  time_limit: 2d
