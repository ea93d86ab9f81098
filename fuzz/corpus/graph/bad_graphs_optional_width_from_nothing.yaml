# An output that would take its width from an optional input of inherited width that nothing drives.
clock: {base_period: 0.1, duration: 1}
blocks:
  probe: {type: test.optional_width, params: {echo: true}}
