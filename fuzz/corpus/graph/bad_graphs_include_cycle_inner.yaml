blocks:
  again:
    include: include_cycle.yaml
