clock: {base_period: 0.01, duration: 1}
blocks:
  sub:
    include: no_such_subsystem.yaml
