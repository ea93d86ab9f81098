clock: {duration: 1}
blocks:
  slow: {type: sources.constant, sample_time: 9223372036854775807}
  fast: {type: math.unit_delay, sample_time: 0.01}
wires:
  - slow.y -> fast.u
