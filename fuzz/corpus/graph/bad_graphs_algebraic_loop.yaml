# u -> sum -> gain -> sum: every block feeds its input straight through.
clock: {base_period: 0.01, duration: 1}
blocks:
  source:
    type: sources.constant
  add:
    type: math.sum
  half:
    type: math.gain
    params: {k: 0.5}
  limit:
    type: math.saturation
wires:
  - source.y -> add.u1
  - limit.y -> add.u2
  - add.y -> half.u
  - half.y -> limit.u
