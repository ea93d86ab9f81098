clock: {base_period: 0.01, duration: 1}
blocks:
  n:
    type: test.needs_gain
