clock: {base_period: 0.01, duration: 1}
blocks:
  a:
    type: sources.constant
  k:
    type: math.gain
wires:
  - a.y -> k.y
