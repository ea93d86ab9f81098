# A subsystem: y = 2 u, exported as 'u' and 'y'.
name: scaler
inputs:
  u: twice.u
outputs:
  y: twice.y
blocks:
  twice:
    type: math.gain
    params: {k: 2}
