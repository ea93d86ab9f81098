clock: {base_period: 0.01, duration: 1e18}
blocks:
  c: {type: sources.constant}
