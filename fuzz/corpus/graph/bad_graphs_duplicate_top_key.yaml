clock: {base_period: 0.01, duration: 1}
blocks:
  c: {type: sources.constant}
# a second blocks: would never be read
blocks:
  d: {type: no.such_type}
