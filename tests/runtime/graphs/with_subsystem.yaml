# A graph that uses tests/runtime/graphs/scaler.yaml twice, with an instance parameter.
clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
    params: {value: [1, 2]}
  first:
    include: scaler.yaml
  second:
    include: scaler.yaml
    params: {twice.k: 3}
wires:
  - c.y -> first.u
  - first.y -> second.u
log:
  signals: [second.y, first.y]
