# A subsystem with a parameter: y = k u, where k is the subsystem's own parameter (default 2).
name: gain_with_param
params:
  k: {default: 2, unit: "", doc: the gain}
inputs:
  u: twice.u
outputs:
  y: twice.y
blocks:
  twice:
    type: math.gain
    params: {k: $k}
