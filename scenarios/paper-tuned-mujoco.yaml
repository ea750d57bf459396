# The paper's tuned digital design (paper-tuned-sampled.yaml) with MuJoCo playing the robot:
# the plant is models/two_link_planar.xml (the same arm, Table I) integrated by MuJoCo's RK4 at
# 10 substeps per 1 kHz control period; the controller reads MuJoCo's joint positions only. The
# run should match paper-tuned-sampled.yaml run with the same substeps on our own dynamics (a
# cross-engine check; tests/simulation/plant_mujoco_test.cpp states the tolerance).
# Run with: armctl run scenarios/paper-tuned-mujoco.yaml
name: paper-tuned-mujoco
description: paper-tuned-sampled with MuJoCo 2.2 as the simulated arm (models/two_link_planar.xml, RK4, 10 substeps)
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
plant:
  engine: mujoco
  model: ../models/two_link_planar.xml
  timestep: 0.0001
