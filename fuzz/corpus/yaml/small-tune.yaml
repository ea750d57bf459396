# A small, fast tuning problem for the tests: the paper's arm started on its trajectory,
# 3 s simulated, one free gain (the shared Kp).
name: small-tune
robot: {type: two_link_planar, m: [10, 5], l: [1, 1], lc: [0.5, 0.5], I: [0.8333333333333334, 0.4166666666666667], g: 9.81}
trajectory: {type: cosine, offset_deg: [-90, -90], amplitude_deg: [52.5, 52.5], omega: [1.26, 1.26]}
controller:
  type: bounded_adaptive_ofb
  Kp: [240, 240]
  Kv: [10, 10]
  A: [10, 10]
  B: [10, 10]
  Gamma: [1.2, 3.36, 7.44, 19.33, 2.42]
  sigma: 6620
  xi: 0.04
limits: {tau_max: [150, 35]}
initial: {q_deg: [-90, -90]}
simulation: {mode: continuous, duration: 3, rtol: 1.0e-6, atol: 1.0e-8, settle_after: 1, settle_band: 0.001}
tuning:
  free:
    Kp: {shared: true, min: 1, max: 1000}
  optimizer: {evals: 24, samples: 8, starts: 2, local_evals: 8}
