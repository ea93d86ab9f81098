clock: {base_period: 0.01, duration: 1}
blocks:
  s: {include: composed_slice_too_large_inner.yaml}
  g: {type: math.gain}
wires:
  - s.y[1000000000:] -> g.u
