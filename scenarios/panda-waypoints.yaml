# the paper's controller (bounded_adaptive_ofb) with the gains of scenarios/panda-paper-tuned.yaml
# (tuned there on a cosine trajectory) on a pick-and-place-like path through 6 waypoints: from the
# cosine's start to above a pick point, down, up, across to above a place point, down, then held
# (trajectory type waypoints: C^3 septic segments, at rest at both ends, no overshoot between
# waypoints). Peak joint speed 0.43 rad/s (the URDF allows 2.175-2.61 rad/s); every waypoint is
# inside the URDF's joint limits, which the reader checks. Same loop as the tuned scenario (1 kHz
# sampled, 16-bit encoder, torque clipped at the URDF efforts, 5 deg off at t = 0).
# Results: docs/reproduction.md, "Arms". Run with:
#   armctl run scenarios/panda-waypoints.yaml
name: panda-waypoints
description: the paper's controller with the Panda gains of panda-paper-tuned on a 6-waypoint pick-and-place path (waypoints trajectory, 1 kHz sampled, 16-bit encoder)
robot:
  type: urdf
  file: ../models/panda.urdf
trajectory:
  type: waypoints
  waypoints_deg:
    - [-15, -60, -15, -150, -15, 75, 30]   # start (qd(0), as the tuned cosine's)
    - [10, -45, 0, -135, 0, 90, 45]        # above the pick point
    - [10, -35, 0, -140, 0, 105, 45]       # pick
    - [10, -45, 0, -135, 0, 90, 45]        # above the pick point
    - [-35, -45, -20, -135, -20, 90, 10]   # above the place point
    - [-35, -35, -20, -140, -20, 105, 10]  # place, then held
  times: [0, 3, 5, 7, 11, 13]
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
