# A metric selects by name in a plain vector.
clock: {base_period: 0.01, duration: 1}
blocks:
  c: {type: sources.constant, params: {value: [1, 2]}}
metrics:
  first: {signal: "c.y.x", reduce: max}
