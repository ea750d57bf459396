name: hostile-base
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
simulation: {mode: sampled, duration: 0.05, log_dt: 0.01, settle_after: 0.01, settle_band: 0.001, max_steps: 200000, rate_hz: 2.0e6, substeps: 1000}
tuning:
  free:
    Kp: {shared: true, min: 1, max: 1000}
  optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}
