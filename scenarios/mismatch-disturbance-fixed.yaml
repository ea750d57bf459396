# Model mismatch on the paper's tuned digital design (paper-tuned-sampled.yaml, controller at
# 1 kHz): the controller keeps its nominal model (robot), the simulated arm (plant) changes at
# t = 8 s, after the 6 s settling window. A constant external torque of 10 % of tau_max (15 and 3.5 N m) acts on the joints from t = 8 s.
# Adaptation OFF: Gamma = 0 and theta_hat fixed at the nominal arm's theta (Table I).
# armctl reproduce runs it and docs/reproduction.md reports the error before, the peak after,
# the re-convergence time and the estimates. Run with: armctl run scenarios/mismatch-disturbance-fixed.yaml
name: mismatch-disturbance-fixed
description: paper-tuned-sampled with disturbance mismatch at t = 8 s, adaptation off (Gamma = 0)
robot:
  type: two_link_planar
  m: [10, 5]
  l: [1, 1]
  lc: [0.5, 0.5]
  I: [0.8333333333333334, 0.4166666666666667]
  g: 9.81
trajectory:
  type: cosine
  offset_deg: [-90, -90]
  amplitude_deg: [52.5, 52.5]
  omega: [1.26, 1.26]
controller:
  type: bounded_adaptive_ofb
  Kp: [122.316, 55.5205]
  Kv: [500, 60.5377]
  A: [145.214, 73.8243]
  B: [200, 38.1864]
  Gamma: [0, 0, 0, 0, 0]
  sigma: 343.753
  xi: 1
  update_law: closed_loop
  theta_hat0: [1.6666666666666667, 2.5, 8.333333333333334, 10, 2.5]
limits:
  tau_max: [150, 35]
initial:
  q_deg: [-90, 30]
  qdot: [0, 0]
simulation:
  mode: sampled
  duration: 20
  integrator: dopri5
  rtol: 1.0e-8
  atol: 1.0e-10
  settle_after: 6
  settle_band: 0.001
plant:
  engine: armctl
  disturbance:
    type: step
    amplitude: [15, 3.5]
    t_start: 8
