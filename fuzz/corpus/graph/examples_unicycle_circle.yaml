# The smallest closed example: a unicycle driven by a constant command drives a circle of radius u/r.
name: unicycle_circle
description: Constant surge speed and yaw rate; the robot drives a circle of radius 2 m.
clock: {base_period: 0.01, duration: 20}
solver: {type: cvode, method: adams, rtol: 1.0e-9, atol: 1.0e-12}
blocks:
  command:
    type: sources.constant
    params: {value: [1.0, 0.5]}
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
wires:
  - command.y -> robot.u
log:
  signals: [robot.pose]
plots:
  - file: trajectory.png
    title: Unicycle under constant command
    panels:
      - title: Trajectory
        xy: true
        xlabel: x [m]
        ylabel: y [m]
        height: 2
        series:
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: Heading
        ylabel: psi [rad]
        series:
          - {y: "robot.pose[2]", label: psi}
