clock: {base_period: 0.01, duration: 1}
blocks:
  s: {include: export_slice_too_large_inner.yaml}
  g: {type: math.gain}
wires:
  - s.y[2137483649:] -> g.u
