# The paper's case study (Section 7) from the stated initial state q(0) = (-90, 30) deg, with gains
# tuned by armctl tune to stay inside |e_i| <= 0.001 rad after 6 s on the worst of the nominal arm and
# 4 arms with m1, m2, lc1, lc2, I1, I2 each scaled by a seeded U(0.9, 1.1). Produced by
#   nice armctl tune scenarios/paper-tune.yaml --out runs/paper-tune-robust --budget-s 600 --threads 2 \
#     --seed 1 --robust 4 --set controller.<key>=<value of scenarios/paper-tuned.yaml> (all free keys)
# (497 trials, best trial 295; see docs/reproduction.md). Run with: armctl run scenarios/paper-tuned-robust.yaml
name: paper-tuned-robust
description: Aboud, Section 7, stated initial state, gains tuned by armctl tune --robust 4 (envelope 0.001 rad after 6 s)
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
  Kp: [140.482, 9.7591]
  Kv: [235.961, 100]
  A: [17.4288, 55.635]
  B: [3.69657, 10.904]
  Gamma: [0.47077, 1.31816, 2.91878, 7.58331, 0.949386]
  sigma: 10238.5
  xi: 0.119646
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
