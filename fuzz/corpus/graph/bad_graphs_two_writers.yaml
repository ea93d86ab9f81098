clock: {base_period: 0.01, duration: 1}
blocks:
  a:
    type: sources.constant
  b:
    type: sources.constant
  k:
    type: math.gain
wires:
  - a.y -> k.u
  - b.y -> k.u
