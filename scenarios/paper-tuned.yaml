# The paper's case study (Section 7) with gains found by armctl tune from the stated initial state
# q(0) = (-90, 30) deg: Table I arm, the paper's trajectory and torque limits, its controller
# (bounded_adaptive_ofb, closed-loop update law). Produced by
#   nice armctl tune scenarios/paper-tune.yaml --out runs/paper-tune --budget-s 600 --threads 2 --seed 1
# (2054 trials, best trial 1977; see docs/reproduction.md). Run with: armctl run scenarios/paper-tuned.yaml
name: paper-tuned
description: Aboud, Section 7, stated initial state, gains tuned by armctl tune (envelope 0.001 rad after 6 s)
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
  Kp: [1882.92, 7.06837]
  Kv: [66.7316, 38.4702]
  A: [196.003, 158.291]
  B: [0.68321, 91.7608]
  Gamma: [0.252677, 0.707495, 1.5666, 4.0702, 0.509565]
  sigma: 4613.54
  xi: 0.00338621
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0]
limits:
  tau_max: [150, 35]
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
