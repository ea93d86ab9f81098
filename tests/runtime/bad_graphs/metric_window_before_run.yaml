# A metric whose window ends before the run starts would reduce no sample: an error at its 'until'.
clock: {base_period: 0.1, duration: 10}
blocks:
  c: {type: sources.constant, params: {value: [1]}}
metrics:
  early: {signal: "c.y[0]", reduce: max, from: -5, until: -1}
