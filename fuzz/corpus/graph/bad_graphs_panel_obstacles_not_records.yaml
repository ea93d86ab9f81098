# A panel's obstacles must be records with x, y and r_safe.
clock: {base_period: 0.01, duration: 1}
blocks:
  robot: {type: plant.unicycle}
  command: {type: sources.constant, params: {value: [0.5, 0]}}
wires:
  - command.y -> robot.u
plots:
  - file: o.png
    panels:
      - xy: true
        obstacles: robot.pose
        series: ["robot.pose[0]"]
