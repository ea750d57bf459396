# The paper's case study under the uncertainty a real arm brings: every 2-link controller over
# +-20 % link masses and inertias (each independently), an unmodelled payload of 0 - 20 % of m2
# (a point mass at the tip of link 2, on from t = 0, in the plant only), encoder resolutions
# 2^12 - 2^20 counts/rev and control rates 0.5 - 10 kHz (both log-uniform), sampled-data loop with
# quantised encoders.
# All controllers see the same 1000 draws (common random numbers). The adaptive controllers know
# only the regressor (link lengths, g), so the masses are uncertainty they must adapt to;
# pd_gravity computes G(q) from the perturbed arm (exact gravity knowledge of the arm, not of the
# payload).
#   armctl sweep plan sweeps/paper-robustness.yaml --out runs/paper-robustness
#   armctl sweep run runs/paper-robustness          # or: mpirun -n P ... --mpi, scripts/sweep-*.sh
#   armctl sweep merge runs/paper-robustness
# Results in docs/reproduction.md.
name: paper-robustness
scenarios:
  - ../scenarios/paper-tuned.yaml
  - ../scenarios/compare-dcal.yaml
  - ../scenarios/compare-slotine-li.yaml
  - ../scenarios/compare-pd-gravity.yaml
method: monte_carlo
samples: 1000
seed: 1
# The payload's fixed part (its mass, 0 here, is drawn below).
set: [simulation.mode=sampled, plant.engine=armctl, plant.payload.link=1, plant.payload.t_attach=0,
      'plant.payload.com=[1, 0, 0]', 'plant.payload.inertia=[0, 0, 0]', plant.payload.mass=0]
parameters:
  plant.payload.mass: {distribution: uniform, low: 0, high: 1}  # kg: 0 - 20 % of m2 = 5 kg
  robot.m[0]: {distribution: uniform, low: 0.8, high: 1.2, relative: true}
  robot.m[1]: {distribution: uniform, low: 0.8, high: 1.2, relative: true}
  robot.I[0]: {distribution: uniform, low: 0.8, high: 1.2, relative: true}
  robot.I[1]: {distribution: uniform, low: 0.8, high: 1.2, relative: true}
  sensor.counts_per_rev: {distribution: loguniform, low: 4096, high: 1048576, integer: true}
  simulation.rate_hz: {distribution: loguniform, low: 500, high: 10000}
