# A figure-eight reference (a lemniscate of Gerono, 12 m x 6 m) with one cone on it, the shared controller with the
# block defaults (Table III's K and C, D7's rate_fraction, D10's k_cbf and r_max), the stick released: what a new
# user's first own graph looks like. The cone sits on the top of the right lobe, which the reference runs
# clockwise (a right turn), so the CBF's default turn (left, out of the lobe) opposes the tracker's pull back
# onto the curving path.
#   trellis run graphs/examples/figure_eight_cone.yaml -o out/figure_eight_cone
# With the paper's turning term (--set controller/cbf.yaw_precedence=false) the two yaw rates cancel: the robot
# creeps at 0.02-0.1 m/s for 90 s in front of the cone and never finishes (docs/paper.md D24). With the default
# (yaw precedence) it passes the cone on its left and finishes. Test: CbfRegressions.FigureEightConeDoesNotCreep.
name: figure_eight_cone
description: Figure-eight reference with a cone on it; the CBF against the tracker.
clock: {base_period: 0.01, duration: 120}
solver: {type: cvode, method: adams}
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0.785]}
  base_limiter:                # the robot base's own limits, as on the Husky (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  stick:
    type: hmi.stick
  operator:
    type: hmi.scripted_operator                                # no rows: the hand never touches the stick
  obstacles:
    type: sources.constant
    params: {value: [4.24, 3.0, 0, 0, 0.6]}                    # [x, y, vx, vy, r_safe]: on the right lobe's top
  controller:
    include: ../subsystems/shared_controller.yaml
    params:
      tracker/reference.waypoints: [[0, 0], [1.17, 1.15], [2.3, 2.12], [3.33, 2.77], [4.24, 3.0], [4.99, 2.77],
                                    [5.54, 2.12], [5.88, 1.15], [6.0, 0.0], [5.88, -1.15], [5.54, -2.12],
                                    [4.99, -2.77], [4.24, -3.0], [3.33, -2.77], [2.3, -2.12], [1.17, -1.15], [0, 0],
                                    [-1.17, 1.15], [-2.3, 2.12], [-3.33, 2.77], [-4.24, 3.0], [-4.99, 2.77],
                                    [-5.54, 2.12], [-5.88, 1.15], [-6.0, 0.0], [-5.88, -1.15], [-5.54, -2.12],
                                    [-4.99, -2.77], [-4.24, -3.0], [-3.33, -2.77], [-2.3, -2.12], [-1.17, -1.15],
                                    [0, 0]]
wires:
  - robot.pose -> controller.pose
  - obstacles.y -> controller.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - controller.u -> base_limiter.command
  - base_limiter.u -> robot.u
log:
  period: 0.05
  signals: [robot.pose, controller.u, base_limiter.u, controller.u_lambda, controller.u_o, controller.cbf_active, controller.cbf_cancelling,
            controller.clearance, controller.e_xy, controller.pose_d, controller.epsilon, controller.finished]
metrics:
  max_abs_u: {signal: "controller.u[0]", reduce: max_abs}
  # max_abs_u: the command; max_abs_u_executed: what the base executed (1 m/s at most)
  max_abs_u_executed: {signal: "base_limiter.u[0]", reduce: max_abs}
  base_limited_u_s: {signal: "base_limiter.limited[0]", reduce: time_nonzero}   # the base changed u
  min_obstacle_clearance: {signal: "controller.clearance[0]", reduce: min}
  cbf_active_s: {signal: "controller.cbf_active[0]", reduce: time_nonzero}
  cbf_cancelling_s: {signal: "controller.cbf_cancelling[0]", reduce: time_nonzero}   # D24's detector
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
