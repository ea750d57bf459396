# small-tune.yaml as a digital loop (1 kHz) whose simulated arm is not the controller's model: a
# 1 kg point payload at the tip of link 2 from t = 1 s and unmodelled viscous friction. The tuning
# tests check that every trial, robust variations included, runs on this plant.
name: small-tune-payload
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
simulation: {mode: sampled, rate_hz: 1000, duration: 3, settle_after: 1, settle_band: 0.001}
plant:
  engine: armctl
  payload: {mass: 1, com: [1, 0, 0], link: 1, t_attach: 1}
  friction: {viscous: [2, 0.5]}
tuning:
  free:
    Kp: {shared: true, min: 1, max: 1000}
  optimizer: {evals: 12, samples: 6, starts: 1, local_evals: 5}
