clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
  scaled:
    include: ../graphs/gain_with_param.yaml
    params: {k: fast}
wires:
  - c.y -> scaled.u
