# A variant of with_subsystem.yaml, as a deployment file makes one: drop a subsystem instance, replace a block by
# name (its wires stay), add a block and wire it.
name: variant
base: with_subsystem.yaml
remove: [second]
clock: {duration: 2}
blocks:
  c:
    type: sources.constant
    params: {value: [10, 20]}
  halve:
    type: math.gain
    params: {k: 0.5}
wires:
  - first.y -> halve.u
log:
  signals: [halve.y]
