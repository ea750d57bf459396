tuning: 3
controllers:
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
