clock: {base_period: 0.01, duration: 1}
params:
  unused: {default: 1, unit: "", doc: nothing refers to it}
blocks:
  c:
    type: sources.constant
