clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
  k:
    type: math.gain
wires:
  - c.out -> k.u
