clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.clock
    sample_time: sometimes
