tuning: {free: {Kp: {min: 1, max: 2}}}
controllers:
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
  - scenario: ../base.yaml
    free: {Kp: {shared: true, min: 1, max: 1000}}
