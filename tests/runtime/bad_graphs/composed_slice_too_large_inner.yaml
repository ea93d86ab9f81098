# Included by composed_slice_too_large.yaml: each start is allowed alone; their sum starts beyond any port.
blocks:
  c: {type: sources.constant, params: {value: [1, 2]}}
outputs:
  y: c.y[1000000000:]
