# The example plugin's block (example.deadband) between two built-in blocks: a sine of amplitude 1 through a dead
# zone of half width 0.25, so that the output peaks at 0.75 and is 0 while |sin| <= 0.25.
#   TRELLIS_PLUGINS=build-plugin/libtrellis_example_plugin.so trellis run examples/plugin/deadband.yaml -o out/deadband
# A graph may name its plugins itself, relative to the graph file: plugins: [build/libtrellis_example_plugin.so]
name: deadband
description: A sine through the example plugin's dead zone.
clock: {base_period: 0.01, duration: 8}
blocks:
  wave:
    type: sources.sine
    params: {amplitude: [1.0], frequency: [0.25]}
  deadband:
    type: example.deadband
    params: {width: 0.25}
  scaled:
    type: math.gain
    params: {k: 2.0}
wires:
  - wave.y -> deadband.u
  - deadband.y -> scaled.u
log:
  signals: [wave.y, deadband.y, scaled.y]
metrics:
  peak: {signal: "deadband.y[0]", reduce: max}
  trough: {signal: "deadband.y[0]", reduce: min}
  scaled_peak: {signal: "scaled.y[0]", reduce: max}
  outside_dead_zone_s: {signal: "deadband.y[0]", reduce: time_nonzero}
