clock: {base_period: 0.01, duration: 1}
blocks:
  command:
    type: sources.constant
    params: {value: [1, 0]}
  robot:
    type: plant.unicycle
  k:
    type: math.gain
wires:
  - command.y -> robot.u
  - robot.pose[2:4] -> k.u
