# The paper's 2-link case study compared at equal tuning effort (docs/compare.md, "--tune-each";
# results in docs/reproduction.md, "Equal tuning effort"): every controller is tuned by the same
# tuner with the same envelope (the paper's claim, |e_i| <= 0.001 rad from 6 s), objective
# (settling time), torque limits (the scenarios' 150 / 35 N m, saturation (16) allowed), optimiser,
# number of trials and seed; each starts from its own scenario's gains and searches its own free
# gains over ranges of about three decades. Then the tuned designs are compared.
#   nice -n 10 armctl compare --tune-each comparisons/paper-tune-each.yaml --out runs/paper-tune-each
name: paper-tune-each
description: the paper's controller, DCAL, Slotine-Li (measured velocity) and PD + gravity, each tuned alike
set:
  # Every design of every controller is simulated by the same solver at the same tolerance (the
  # paper's: dopri5, rtol 1e-8; compare-slotine-li.yaml alone runs cvode_bdf, which its stiff
  # wound-up run needs, but a trial using up a budget of 1 M CVODE steps costs several times one
  # using up 1 M dopri5 steps) with the same step budget: a trial needing more (the Slotine-Li law winding its estimate up while the torque
  # saturates takes ~7 M dopri5 steps, ~9 s) counts as diverged instead of costing seconds.
  - simulation.max_steps=1000000
  - simulation.integrator=dopri5
  - simulation.rtol=1e-8
  - simulation.atol=1e-10
tuning:
  envelope:
    points: [[6, 0.001], [20, 0.001]]
  allow_saturation: true
  objective: settling_time
  optimizer:
    evals: 200
    seed: 1
    local: sbplx
controllers:
  - scenario: ../scenarios/paper.yaml                 # bounded_adaptive_ofb from its printed gains
    free:
      Kp: {min: [10, 2], max: [2000, 400]}
      Kv: {min: [1, 0.5], max: [500, 100]}
      A: {min: 0.5, max: 200}
      B: {min: 0.5, max: 200}
      Gamma: {scale: true, min: 0.01, max: 100}
      sigma: {min: 10, max: 20000}
      xi: {min: 0.001, max: 1}
  - scenario: ../scenarios/compare-dcal.yaml          # dcal_ofb from its bandwidth-matched gains (wc = 30)
    free:
      k: {min: [0.95, 0.39], max: [950, 390]}
      Gamma: {scale: true, min: 0.01, max: 100}
  - scenario: ../scenarios/compare-slotine-li.yaml    # slotine_li (measured velocity), wc = 30
    free:
      Lambda: {min: 0.3, max: 300}
      Kd: {min: [3, 0.5], max: [3000, 500]}
      Gamma: {scale: true, min: 0.01, max: 100}
  - scenario: ../scenarios/compare-pd-gravity.yaml    # pd_gravity (exact gravity, not adaptive), wc = 30
    free:
      Kp: {min: [90, 15], max: [90000, 15000]}
      Kd: {min: [6, 1], max: [6000, 1000]}
      filter: {min: 30, max: 3000, shared: true}
