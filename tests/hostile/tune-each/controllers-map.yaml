tuning: {optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}}
controllers: {a: 1}
