# Slotine & Li 1987 adaptive control with MEASURED joint velocity (a tachometer): the reference
# an output-feedback law is measured against, not an output-feedback law itself.
# Same arm, trajectory, limits and initial state as scenarios/paper.yaml.
# Gains: bandwidth-matched at wc = 30 rad/s (docs/reproduction.md, scripts/compare_sweep.sh).
name: compare-slotine-li
description: Slotine-Li with measured velocity (not output feedback) on the paper's case study
robot:
  type: two_link_planar
  m: [10, 5]                 # kg
  l: [1, 1]                  # m
  lc: [0.5, 0.5]             # m (docs/paper-notes.md)
  I: [0.8333333333333334, 0.4166666666666667]   # kg m^2: 10/12, 5/12
  g: 9.81
trajectory:
  type: cosine
  offset_deg: [-90, -90]
  amplitude_deg: [52.5, 52.5]
  omega: [1.26, 1.26]        # rad/s
controller:
  type: slotine_li
  velocity: measured         # this controller reads q' from the simulator
  Lambda: [30, 30]           # wc
  Kd: [300, 50]              # wc m_i: s-dynamics pole at -wc
  Gamma: [1.2, 3.36, 7.44, 19.33, 2.42]   # the paper's Gamma
  theta_hat0: [0, 0, 0, 0, 0]
limits:
  tau_max: [150, 35]         # N m
initial:
  q_deg: [-90, 30]
  qdot: [0, 0]
simulation:
  mode: continuous
  duration: 20
  # Stiff: while the torque is saturated the wound-up estimate makes the loop decay fast, and
  # dopri5 needs ~7 M stability-limited steps (13 s) at any rtol. CVODE's BDF takes 56 k steps
  # (0.2 s) at rtol 1e-12 and agrees with dopri5 at rtol 1e-10 within 6.6e-4 rad over 20 s
  # (docs/simulation.md, "A stiff loop").
  integrator: cvode_bdf
  rtol: 1.0e-12
  atol: 1.0e-14
  max_steps: 20000000
  settle_after: 6
  settle_band: 0.001
