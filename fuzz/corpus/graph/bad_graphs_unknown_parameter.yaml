clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
    params: {value: [1], gain: 2}
  k:
    type: math.gain
wires:
  - c.y -> k.u
