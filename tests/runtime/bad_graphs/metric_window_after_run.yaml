# A metric whose window starts after the run ends would reduce no sample: an error at its 'from'.
clock: {base_period: 0.1, duration: 10}
blocks:
  c: {type: sources.constant, params: {value: [1]}}
metrics:
  settled: {signal: "c.y[0]", reduce: max, from: 12}
