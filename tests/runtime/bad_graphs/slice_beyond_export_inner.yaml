# Included by slice_beyond_export.yaml: exports two of the constant's four elements.
blocks:
  c: {type: sources.constant, params: {value: [1, 2, 3, 4]}}
outputs:
  y: c.y[0:2]
