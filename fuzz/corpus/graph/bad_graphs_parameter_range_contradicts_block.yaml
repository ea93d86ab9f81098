clock: {base_period: 0.01, duration: 1}
params:
  k_jx: {default: 1.5, unit: m/s, doc: surge speed of a full pitch, range: [-1, 2]}
blocks:
  map:
    type: shared.joystick_map
    params: {k_jx: $k_jx}
