clock: {base_period: 0.01, duration: 1}
blocks:
  a:
    type: sources.constant
    params: {value: [1, 2]}
  b:
    type: sources.constant
    params: {value: [1, 2, 3]}
  s:
    type: math.sum
wires:
  - a.y -> s.u1
  - b.y -> s.u2
