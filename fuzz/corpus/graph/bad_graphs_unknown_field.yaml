# A wire names a field the pose does not have.
clock: {base_period: 0.01, duration: 1}
blocks:
  robot: {type: plant.unicycle}
  command: {type: sources.constant, params: {value: [0.5, 0]}}
  heading: {type: math.gain}
wires:
  - command.y -> robot.u
  - robot.pose.phi -> heading.u
