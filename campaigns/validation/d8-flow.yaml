# d8-flow.yaml: ACCEPTANCE D8 with the paper's own preparation (paper, Fig. 4B protocol: "We initially bring
# a steady flow of a given pile thickness H to a halt by gradually lowering the inclination angle. We then
# gradually increase the inclination by a step of 0.2 deg ... until the flow starts"). The same pile as d8.yaml
# (N_c = 0, H = 20 d, 8 x 8 d periodic box) flows at theta-flow = 26 deg for t-flow = 100 (d/g)^1/2, is
# lowered by 0.5 deg every t-step = 20 until it is at rest (theta_stop), then raised by 0.2 deg steps, each
# held at least 20 and until the kinetic energy is at rest again, until the kinetic energy per grain passes
# 0.1 m g d (theta_start). Paper: mu_s^stat = tan(theta_start) ~ 0.38 (theta_start ~ 20.8 deg), ACCEPTANCE
# tolerance +-0.03 in mu. d8.yaml is the settled (dense) pile; compare the two. --theta is not used here.
# Two preparations (zipped): the scene defaults (theta-flow 26, dtheta-down 0.5) and a slower one closer to
# the stop (theta-flow 22, dtheta-down 0.2). Measured (docs/validation.md, D8-flow): theta_stop 19.0 / 19.6,
# theta_start 22.6 / 21.0 deg, mu_s^stat 0.416 / 0.384; 2922 / 1631 s of wall time on the shared machine.
#   build/sweep run campaigns/validation/d8-flow.yaml --db validation.db
#   build/sweep query --db validation.db --header "SELECT j.theta_flow, j.dtheta_down, r.theta_start, r.base_sigma,
#     r.base_tau FROM job_results r JOIN jobs j ON j.id = r.job_id WHERE r.campaign = 'd8-flow'"
# theta_stop and ke_flow are in each run's summary.yaml (and the result_scalars table).
# Units: length d, time (d/g)^1/2, force m g.
campaign: d8-flow
description: flow-start ramp from a flow stopped by lowering theta, N_c = 0, H = 20, 8 x 8 box (ACCEPTANCE D8)
scene: ramp
model: hooke_jkr
params:
  Nc: 0
  kn: 2.0e5
  Q: 8.7
  prepare: flow
  t-flow: 100
  dtheta: 0.2
  t-step: 20
  Lx: 8
  Ly: 8
  H: 20
  window: 10
  steady-tol: 0.05
  t-max: 3000
axes:
  theta-flow: [26, 22]
  dtheta-down: [0.5, 0.2]
  seed: [1]
zip:
  - [theta-flow, dtheta-down]
run:
  max_attempts: 2
  time_limit: 3h
