clock: {base_period: 0.01, duration: 1}
params:
  gain: {default: 5, unit: "", doc: the gain, range: [0, 1]}
blocks:
  c:
    type: sources.constant
  k:
    type: math.gain
    params: {k: $gain}
wires:
  - c.y -> k.u
