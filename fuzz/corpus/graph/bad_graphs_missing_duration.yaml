clock: {base_period: 0.01}
blocks:
  c:
    type: sources.clock
