# The CBF reads obstacles as 5 numbers each; a 3-wide input is only known after widths are resolved.
clock: {base_period: 0.01, duration: 1}
blocks:
  pose: {type: sources.constant, params: {value: [0, 0, 0]}}
  command: {type: sources.constant, params: {value: [0.5, 0]}}
  obstacles: {type: sources.constant, params: {value: [1, 2, 3]}}
  cbf: {type: safety.cbf}
wires:
  - pose.y -> cbf.pose
  - command.y -> cbf.u_c
  - obstacles.y -> cbf.obstacles
