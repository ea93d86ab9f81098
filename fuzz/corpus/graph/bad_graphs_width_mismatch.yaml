clock: {base_period: 0.01, duration: 1}
blocks:
  command:
    type: sources.constant
    params: {value: [1, 0.5, 0]}
  robot:
    type: plant.unicycle
wires:
  - command.y -> robot.u
