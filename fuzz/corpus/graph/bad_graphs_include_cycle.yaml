clock: {base_period: 0.01, duration: 1}
blocks:
  inner:
    include: include_cycle_inner.yaml
