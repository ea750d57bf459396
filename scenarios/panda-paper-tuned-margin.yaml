# The paper's controller on the Franka Emika Panda with margin: panda-paper-tuned.yaml sits on the edge
# of the 0.001 rad band (9.65e-4 rad on joint 1 with our plant, 1.06e-3 on MuJoCo; 9.4e-4 - 1.12e-3 rad
# over plant steps, engines and round-off),
# so its gains were refined by a second search inside a tighter envelope, |e_i| <= 0.8e-3 rad after
# 6 s, from that design (the same arm, trajectory, loop and torque limits):
#   armctl tune scenarios/panda-tune.yaml --out runs/panda-retune --evals 200 --seed 1 --threads 2 \
#     --set 'tuning.envelope.points=[[6, 0.0008], [20, 0.0008]]' --set 'controller.Kp=[...]' ...
# with Kp, Kv, A, B, Gamma, sigma and xi of panda-paper-tuned.yaml set (the whole command:
# docs/reproduction.md)
# (200 trials, 62 s wall, 26 s of CPU; best trial 82). The 0.8e-3 envelope itself is missed
# (joint 7: 8.9e-4 rad), the paper's 0.001 rad is met on both plants: docs/reproduction.md, "Arms".
# Gamma, sigma and xi ended where they started. Run with:
#   armctl run scenarios/panda-paper-tuned-margin.yaml
#   armctl run scenarios/panda-paper-tuned-margin.yaml --set plant.engine=mujoco   # MuJoCo as the arm
name: panda-paper-tuned-margin
description: the paper's controller (bounded_adaptive_ofb) on the Franka Emika Panda, gains of panda-paper-tuned refined by armctl tune inside a 0.8e-3 rad envelope (1 kHz sampled, 16-bit encoder)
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
  Kp: [291.824, 291.824, 145.912, 145.912, 8.75471, 5.83648, 1.45912]
  Kv: [512.622, 512.622, 256.31, 256.31, 15.3787, 10.2524, 2.5631]
  A: [989.188, 989.188, 989.188, 989.188, 989.188, 989.188, 989.188]
  B: [399.584, 399.584, 399.584, 399.584, 399.584, 399.584, 399.584]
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
