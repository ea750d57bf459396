# The paper's case study (Section 7), exactly as printed: Table I arm, qd = -90 + 52.5 (1 - cos 1.26 t)
# deg on both joints, the printed gains, torque limits +-150 / +-35 N m, q(0) = (-90, 30) deg.
name: paper
description: Aboud, Section 7, printed gains and stated initial state
robot:
  type: two_link_planar
  m: [10, 5]                 # kg
  l: [1, 1]                  # m
  lc: [0.5, 0.5]             # m (docs/paper-notes.md)
  I: [0.8333333333333334, 0.4166666666666667]   # kg m^2: 10/12, 5/12
  g: 9.81
trajectory:
  type: cosine
  offset_deg: [-90, -90]
  amplitude_deg: [52.5, 52.5]
  omega: [1.26, 1.26]        # rad/s
controller:
  type: bounded_adaptive_ofb
  Kp: [240, 240]
  Kv: [10, 10]
  A: [10, 10]
  B: [10, 10]
  Gamma: [1.2, 3.36, 7.44, 19.33, 2.42]
  sigma: 6620
  xi: 0.04
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0]
limits:
  tau_max: [150, 35]         # N m
initial:
  q_deg: [-90, 30]
  qdot: [0, 0]
simulation:
  mode: continuous
  duration: 20
  integrator: dopri5
  rtol: 1.0e-8
  atol: 1.0e-10
  settle_after: 6
  settle_band: 0.001
