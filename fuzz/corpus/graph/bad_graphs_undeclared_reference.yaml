clock: {base_period: 0.01, duration: 1}
params:
  gain: {default: 2, unit: "", doc: the gain}
blocks:
  c:
    type: sources.constant
  k:
    type: math.gain
    params: {k: $gian}
wires:
  - c.y -> k.u
