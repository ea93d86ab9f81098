clock: {base_period: 0.01, duration: 1}
blocks:
  c:
    type: sources.constant
    params: {value: [1, 2]}
  m:
    type: math.demux
    params: {widths: [2, 0]}
wires:
  - c.y -> m.u
