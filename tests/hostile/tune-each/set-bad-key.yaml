tuning: {optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}}
set: [robot.nope=1]
controllers:
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
