# The paper's case study (Section 7) from the stated initial state q(0) = (-90, 30) deg, with gains
# tuned by armctl tune in sampled mode (controller at 1 kHz, zero-order hold) for |e_i| <= 0.001 rad
# after 6 s. Produced by
#   nice armctl tune scenarios/paper-tune.yaml --out runs/paper-tune-sampled --budget-s 300 --threads 2 \
#     --seed 1 --set simulation.mode=sampled
# (13773 trials, best trial 7337; see docs/reproduction.md). Also inside the envelope in continuous
# mode. Run with: armctl run scenarios/paper-tuned-sampled.yaml
name: paper-tuned-sampled
description: Aboud, Section 7, stated initial state, gains tuned by armctl tune at 1 kHz sampled (envelope 0.001 rad after 6 s)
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
  Gamma: [0.1796, 0.50288, 1.11352, 2.89306, 0.362193]
  sigma: 343.753
  xi: 1
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0]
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
