# The paper's 2-link arm read from models/two_link_planar.urdf (the serial-chain model) under PD +
# exact gravity compensation: the same closed loop as scenarios/compare-pd-gravity.yaml, whose robot
# is the closed-form two_link_planar (tested to agree to 1e-9 rad). tau_max is not given: it is the
# URDF's joint efforts (150, 35 N m), as the resolved scenario states.
name: urdf-two-link-pd-gravity
description: PD + exact gravity compensation on the 2-link arm read from a URDF
robot:
  type: urdf
  file: ../models/two_link_planar.urdf
trajectory:
  type: cosine
  offset_deg: [-90, -90]
  amplitude_deg: [52.5, 52.5]
  omega: [1.26, 1.26]        # rad/s
controller:
  type: pd_gravity
  Kp: [9000, 1500]           # wc^2 m_i
  Kd: [600, 100]             # 2 wc m_i: both poles at -wc
  filter: [300, 300]         # dirty-derivative bandwidth b = 10 wc, rad/s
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
