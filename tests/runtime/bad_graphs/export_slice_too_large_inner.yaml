# Included by export_slice_too_large.yaml: exports a slice whose start is the largest int.
blocks:
  c: {type: sources.constant, params: {value: [1, 2]}}
outputs:
  y: c.y[2147483647:]
