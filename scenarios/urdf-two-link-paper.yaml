# The paper's case study (scenarios/paper.yaml) with the arm read from models/two_link_planar.urdf:
# the controller adapts the URDF arm's base parameters, 6 of them (a URDF lets each centre of mass sit
# anywhere in the plane, so m1*cz1 and m2*cz2 are base parameters too; the paper's theta2 = l1 theta5
# is not a separate one), in the order of `armctl model models/two_link_planar.urdf`; Gamma = 1 each
# (not tuned).
name: urdf-two-link-paper
description: the paper's gains on the 2-link arm read from a URDF, adapting its base parameters
robot:
  type: urdf
  file: ../models/two_link_planar.urdf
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
  Gamma: [1, 1, 1, 1, 1, 1]
  sigma: 6620
  xi: 0.04
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0, 0]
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
