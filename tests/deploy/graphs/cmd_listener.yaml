# The other end of cmd_constant.yaml: a base that logs the command it receives.
name: cmd_listener
clock: {base_period: 0.01, duration: forever}
blocks:
  cmd_vel:
    type: dds.cmd_vel_reader
    params: {deadline: 0.5}
  wall:
    type: io.monotonic_clock
wires: []
log:
  period: 0.01
  signals: [wall.t, cmd_vel.u, cmd_vel.valid]
