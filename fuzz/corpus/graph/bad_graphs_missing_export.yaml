clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
  scaled:
    include: ../graphs/scaler.yaml
wires:
  - c.y -> scaled.input
