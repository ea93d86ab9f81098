# The shared controller of Fig. 3 in closed loop on a 40 m straight line: the unicycle plant, the force-feedback
# stick model and a scripted operator around graphs/subsystems/shared_controller.yaml.
#   - the robot starts 1.5 m right of the line and converges onto it (Lyapunov law (18));
#   - the operator holds the stick at rest from 8 s to 16 s: the robot stops, the reference waits (time scaling);
#     after the release the robot resumes;
#   - a cone stands on the line at x = 22 m: the CBF turns left around it (its default side).
#   trellis run graphs/examples/shared_control_line.yaml -o out/shared_control_line
name: shared_control_line
description: Shared control on a straight line with an operator stop and an obstacle dead ahead.
clock: {base_period: 0.01, duration: 75}
solver: {type: cvode, method: adams}
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, -1.5, 0]}
  base_limiter:                # the robot base's own limits, as on the Husky (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  stick:
    type: hmi.stick
  operator:
    type: hmi.scripted_operator
    params:
      timeline:
        - {t_start: 8, t_end: 16, pitch: 0, roll: 0, grip: 1}   # hold the stick at rest: stop
  obstacles:
    type: sources.constant
    params: {value: [22, 0, 0, 0, 0.6]}                        # [x, y, vx, vy, r_safe]
  controller:
    include: ../subsystems/shared_controller.yaml
    params:
      tracker/reference.waypoints: [[0, 0], [40, 0]]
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
  signals: [robot.pose, stick.stick, controller.mapped, controller.u, base_limiter.u,
            controller.u_lambda, controller.u_o,
            controller.lambda, controller.epsilon, controller.time_scale_active, controller.weights,
            controller.cbf_active, controller.clearance, controller.e_xy, controller.pose_d]
metrics:
  max_abs_u: {signal: "controller.u[0]", reduce: max_abs}
  max_abs_r: {signal: "controller.u[1]", reduce: max_abs}
  # max_abs_u, max_abs_r: the command; *_executed: what the base executed (1 m/s, 2 rad/s at most)
  max_abs_u_executed: {signal: "base_limiter.u[0]", reduce: max_abs}
  max_abs_r_executed: {signal: "base_limiter.u[1]", reduce: max_abs}
  base_limited_u_s: {signal: "base_limiter.limited[0]", reduce: time_nonzero}   # the base changed u
  base_limited_r_s: {signal: "base_limiter.limited[1]", reduce: time_nonzero}   # the base changed r
  e_xy_max_after_20s: {signal: "controller.e_xy[0]", reduce: max, from: 20}
  min_obstacle_clearance: {signal: "controller.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  cbf_active_s: {signal: "controller.cbf_active[0]", reduce: time_nonzero}
plots:
  - file: shared_control_line.png
    title: Shared control on a straight line
    panels:
      - title: Trajectory
        xy: true
        background: shared_control_line_scene.yaml
        xlabel: x [m]
        ylabel: y [m]
        height: 1.5
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: Surge speed
        ylabel: u [m/s]
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_lambda, style: dashed}
        bands:
          - {signal: "controller.cbf_active[0]", label: CBF active}
      - title: Yaw rate
        ylabel: r [rad/s]
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_lambda, style: dashed}
          - {y: "controller.u_o[1]", label: r_o, style: dotted}
      - title: Blend weights and time scale
        series:
          - {y: "controller.weights[0]", label: "e^-V_hx"}
          - {y: "controller.weights[1]", label: "e^-V_hpsi", style: dashed}
          - {y: "controller.epsilon[0]", label: epsilon, style: dotted}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Joystick
        series:
          - {y: "stick.stick[0]", label: u_joy}
          - {y: "controller.mapped[0]", label: u_m, style: dashed}
          - {y: "stick.stick[1]", label: r_joy}
          - {y: "controller.mapped[1]", label: r_m, style: dashed}
