clock: {base_period: 0.01, duration: 1}
blocks:
  s: {include: slice_beyond_export_inner.yaml}
  g: {type: math.gain}
wires:
  - s.y[1:3] -> g.u
