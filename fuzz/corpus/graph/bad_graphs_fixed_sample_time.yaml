clock: {base_period: 0.01, duration: 1}
blocks:
  command:
    type: sources.constant
    params: {value: [1, 0]}
  robot:
    type: plant.unicycle
    sample_time: 0.1
wires:
  - command.y -> robot.u
