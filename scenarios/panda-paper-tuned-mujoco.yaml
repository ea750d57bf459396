# The tuned Panda design (panda-paper-tuned.yaml: bounded_adaptive_ofb, 1 kHz sampled loop, 16-bit
# encoder, torque clipped at the URDF efforts) with MuJoCo 2.2 as the simulated robot: the plant is
# models/panda.urdf read by MuJoCo's own URDF importer (mj_loadXML) and integrated by MuJoCo's RK4
# at 10 substeps per 1 kHz control period; the controller reads MuJoCo's joint positions only.
# MuJoCo's import of this file: the fixed flange joint is fused into link 7 (massless, so nothing
# changes), the full inertia tensors are kept (rotated to principal axes), no damping, friction or
# armature (the URDF has none), no geoms (so no contacts); the joint limits are imported and stay
# inactive on this run (it stays inside every range; docs/simulation.md). Cross-engine agreement
# with panda-paper-tuned.yaml at the same substeps: tests/simulation/plant_mujoco_panda_test.cpp.
# Run with: armctl run scenarios/panda-paper-tuned-mujoco.yaml
name: panda-paper-tuned-mujoco
description: panda-paper-tuned with MuJoCo 2.2 as the simulated arm (models/panda.urdf through MuJoCo's URDF importer, RK4, 10 substeps)
robot:
  type: urdf
  file: ../models/panda.urdf
trajectory:
  type: cosine
  offset_deg: [-15, -60, -15, -150, -15, 75, 30]
  amplitude_deg: [15, 15, 15, 15, 15, 15, 15]
  omega: [1.0, 0.8, 1.2, 0.9, 1.5, 1.1, 1.3]
controller:
  type: bounded_adaptive_ofb
  Kp: [348.084, 348.084, 174.042, 174.042, 10.4425, 6.96167, 1.74042]
  Kv: [436.783, 436.783, 218.391, 218.391, 13.1035, 8.73565, 2.18391]
  A: [976.294, 976.294, 976.294, 976.294, 976.294, 976.294, 976.294]
  B: [361.617, 361.617, 361.617, 361.617, 361.617, 361.617, 361.617]
  Gamma: [0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573, 0.000360573]
  sigma: 320.933
  xi: 8.09622
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
limits: {}
initial:
  q_deg: [-10, -55, -10, -145, -10, 80, 35]
  qdot: [0, 0, 0, 0, 0, 0, 0]
simulation:
  mode: sampled
  rate_hz: 1000
  duration: 20
  settle_after: 6
  settle_band: 0.001
sensor:
  counts_per_rev: 65536
plant:
  engine: mujoco
  model: ../models/panda.urdf
  timestep: 0.0001
