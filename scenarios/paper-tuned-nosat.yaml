# The paper's case study (Section 7) from the stated initial state q(0) = (-90, 30) deg, with gains
# tuned by armctl tune with allow_saturation: false: |e_i| <= 0.001 rad after 6 s AND the commanded
# torque within +-150 / +-35 N m at every logged instant, so the saturation (16) never acts. Produced by
#   nice armctl tune scenarios/paper-tune.yaml --out runs/paper-tune-nosat --budget-s 180 --threads 2 \
#     --seed 1 --set tuning.allow_saturation=false --set controller.<key>=<value of paper-tuned-robust.yaml>
# (1199 trials, best trial 321; see docs/reproduction.md). Run with: armctl run scenarios/paper-tuned-nosat.yaml
name: paper-tuned-nosat
description: Aboud, Section 7, stated initial state, gains tuned by armctl tune without saturation (envelope 0.001 rad after 6 s)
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
  Kp: [1908.83, 5.0758]
  Kv: [178.144, 48.619]
  A: [124.719, 157.691]
  B: [0.60599, 67.4158]
  Gamma: [0.262293, 0.73442, 1.62622, 4.2251, 0.528958]
  sigma: 10319.9
  xi: 0.00694298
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
