# A constant velocity command through dds.cmd_vel_writer: what the shutdown and launcher tests stop.
name: cmd_constant
clock: {base_period: 0.01, duration: forever}
blocks:
  command:
    type: sources.constant
    params: {value: [0.5, 0.2]}
  robot:
    type: dds.cmd_vel_writer
    sample_time: 0.01          # its input is constant: without this it would inherit 'constant' and write once
wires:
  - command.y -> robot.u
log:
  period: 0.01
  signals: [robot.command]
