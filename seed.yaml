campaign: test-campaign-files-seed
scene: incline
model: hooke_jkr
params: {kn: 3.0e5, Q: 7.1, Lx: 5, Ly: 5, H: 3, t-max: 1}
axes:
  Nc: [0, 1]
