# A pose wired where the CBF expects a list of obstacle records: both layouts are named.
clock: {base_period: 0.01, duration: 1}
blocks:
  robot: {type: plant.unicycle}
  command: {type: sources.constant, params: {value: [0.5, 0]}}
  cbf: {type: safety.cbf}
wires:
  - command.y -> robot.u, cbf.u_c
  - robot.pose -> cbf.pose, cbf.obstacles
