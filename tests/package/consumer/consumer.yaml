# The consumer's block between built-in ones: a step from 0 to 1 at t = 0.5 s, offset by 0.5, doubled by a gain.
name: consumer
clock: {base_period: 0.01, duration: 1}
blocks:
  step:
    type: sources.step
    params: {step_time: 0.5, initial: [0.0], final: [1.0]}
  offset:
    type: consumer.offset
    params: {offset: 0.5}
  double:
    type: math.gain
    params: {k: 2.0}
wires:
  - step.y -> offset.u
  - offset.y -> double.u
log:
  signals: [step.y, offset.y, double.y]
metrics:
  low: {signal: "double.y[0]", reduce: min}
  high: {signal: "double.y[0]", reduce: max}
