# Experiment 2 (Sec. VI-A4, Fig. 11): shared control (39) without the CBF (cbf.enabled: false; B, I, J are still
# computed and logged), lambda scaling (c = 0.7) and time scaling on, the field obstacle set (orchards/lido.yaml):
# the moving obstacle (from (5, 0) along +X at 0.35 m/s, met first), Obs1 (10, 2.8), Obs2 (-1.2, 3.8) in the near
# headland turn, Obs3 (10, 7.7). Nothing automatic avoids them: the scripted operator steers around each one with
# the stick, passing every obstacle on its right (roll to the right, r_joy < 0, against the automatic yaw that pulls
# back to the path, as in Fig. 11).
#   trellis run graphs/exp2.yaml -o out/exp2
name: exp2
description: Exp 2 - shared control without CBF; the operator steers around the static and moving obstacles.
clock: {base_period: 0.01, duration: 300}
solver: {type: cvode, method: adams}
seed: 1
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  stick:
    type: hmi.stick
  operator:
    type: hmi.scripted_operator
    params:
      # Both axes held (pitch, roll normalised; full pitch = 1.5 m/s, full roll = 2 rad/s, right roll < 0): roll
      # away, roll back, hold a slight roll while passing, then release. Each obstacle on the side with more room
      # (the paper does not say which side the operator took). Found by a search over the segment times and
      # positions (docs/paper.md, "Experiments", X3).
      timeline:
        # moving obstacle (aisle centre, 0.35 m/s ahead): overtaken on its right (y < 0)
        - {t_start: 10.95, t_end: 13.12, pitch: 0.402, roll: -0.229, grip: 1}
        - {t_start: 13.12, t_end: 14.0, pitch: 0.402, roll: 0.39, grip: 1}
        - {t_start: 14.0, t_end: 15.0, pitch: 0.402, roll: -0.059, grip: 1}
        # Obs1 (10, 2.8), 0.1 m to the robot's right: passed on its left (y < 2.2)
        - {t_start: 60.95, t_end: 62.98, pitch: 0.451, roll: 0.219, grip: 1}
        - {t_start: 62.98, t_end: 63.85, pitch: 0.451, roll: -0.26, grip: 1}
        - {t_start: 63.85, t_end: 67.72, pitch: 0.451, roll: -0.023, grip: 1}
        # Obs2 (-1.2, 3.8), inside the near turn: passed on its left, outside the turn
        - {t_start: 79.73, t_end: 82.4, pitch: 0.431, roll: 0.17, grip: 1}
        - {t_start: 82.4, t_end: 84.09, pitch: 0.431, roll: -0.198, grip: 1}
        - {t_start: 84.09, t_end: 87.93, pitch: 0.431, roll: -0.054, grip: 1}
        # Obs3 (10, 7.7), 0.4 m to the robot's left: passed on its right (y > 8.3)
        - {t_start: 155.23, t_end: 157.35, pitch: 0.429, roll: -0.183, grip: 1}
        - {t_start: 157.35, t_end: 158.19, pitch: 0.429, roll: 0.247, grip: 1}
        - {t_start: 158.19, t_end: 160.75, pitch: 0.429, roll: -0.047, grip: 1}
  obstacles:                   # slots 0-2: Obs1, Obs2, Obs3 (the scene's static cones); 3: the moving obstacle
    type: world.obstacles
    params:
      scene: orchards/lido.yaml
      # The scene's moving obstacle as a path that ends at x = 34 m, 6.6 m beyond the far headland turn, so that
      # it stays inside the trajectory plot instead of running on for ever.
      scene_moving: false
      path_names: Moving                 # the scene's name for it
      paths:
        - {path: 0, x: 5, y: 0}
        - {path: 0, x: 34, y: 0}
      path_motion:
        - {speed: 0.35, r_safe: 0.6, t_start: 0}
      path_end: stop
  controller:
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      c: 0.7                         # tracker/lambda.c and tracker/lyap.guarantee_c
      # No CBF in Exp 2 (Table I); its parameters as in exp2a.yaml, for the logged B, I, J.
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left, enabled: false}
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido.yaml}
  clearance:
    type: monitor.obstacle_distance
  limits:
    type: monitor.limits
wires:
  - robot.pose -> controller.pose, rows.pose
  - obstacles.obstacles -> controller.obstacles, clearance.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - controller.u -> robot.u, limits.u
  - robot.pose[0:2] -> tracking.position, clearance.position
  - controller.pose_d[0:2] -> tracking.reference
  - controller.cbf_active -> clearance.active
log:
  period: 0.05
  signals: [robot.pose, stick.stick, operator.hand, controller.mapped, controller.u, controller.u_a,
            controller.u_lambda, controller.u_o, controller.V_h, controller.weights, controller.lambda,
            controller.V, controller.lambda_active, controller.epsilon, controller.time_scale_active,
            controller.pose_d, controller.B, controller.I, controller.J, controller.cbf_active, obstacles.obstacles,
            tracking.e_xy, rows.clearance, rows.crossings, clearance.clearance, clearance.dis2obs, clearance.nearest,
            controller.finished]
metrics:
  max_abs_u: {signal: "controller.u[0]", reduce: max_abs}
  max_abs_r: {signal: "controller.u[1]", reduce: max_abs}
  e_xy_rms: {signal: "tracking.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking.e_xy[0]", reduce: max}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}
  min_dis2obs: {signal: "clearance.dis2obs[0]", reduce: min}            # Eq. (48) as printed, m^2
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  lambda_active_s: {signal: "controller.lambda_active[0]", reduce: time_nonzero}
  cbf_active_s: {signal: "controller.cbf_active[0]", reduce: time_nonzero}
  cbf_activations: {signal: "controller.cbf_active[0]", reduce: count_rising}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp2.png
    title: "Experiment 2: shared control without CBF; the operator steers around every obstacle"
    panels:
      - title: a) Reference and actual trajectories with obstacles
        xy: true
        background: orchards/lido.yaml
        obstacles: obstacles.obstacles   # each record by its name: Obs1..Obs3, Moving
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: "b) e^(−V_h): the operator's intent"
        series:
          - {y: "controller.weights[0]", label: "e^(−V_hx)"}
          - {y: "controller.weights[1]", label: "e^(−V_hψ)", style: dashed}
        bands:
          - {signal: "operator.hand[2]", label: operator holds the roll}
      - title: c) Mapped surge speed u_m and joystick pitch u_joy
        series:
          - {y: "controller.mapped[0]", label: u_m}
          - {y: "stick.stick[0]", label: u_joy, style: dashed}
      - title: d) Mapped yaw rate r_m and joystick roll r_joy
        series:
          - {y: "controller.mapped[1]", label: r_m}
          - {y: "stick.stick[1]", label: r_joy, style: dashed}
        bands:
          - {signal: "controller.cbf_active[0]", label: CBF active}
  - file: exp2_commands.png
    title: "Experiment 2: commands, λ, time scaling and clearances"
    panels:
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
          - {y: "controller.u_o[0]", label: u_o, style: dotted}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
          - {y: "controller.u_o[1]", label: r_o, style: dotted}
        bands:
          - {signal: "controller.cbf_active[0]", label: CBF active}
      - title: λ and ε
        series:
          - {y: "controller.lambda[0]", label: λ}
          - {y: "controller.epsilon[0]", label: ε, style: dashed}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Clearance to the nearest safe circle, dis2obs (48), footprint clearance to the tree lines
        ylabel: "[m], [m²]"
        series:
          - {y: "clearance.clearance[0]", label: "clearance [m]"}
          - {y: "clearance.dis2obs[0]", label: "dis2obs [m²]", style: dashed}
          - {y: "rows.clearance[0]", label: "row clearance [m]", style: dotted}
      - title: Position error (47)
        ylabel: e_xy [m]
        series:
          - {y: "tracking.e_xy[0]", label: e_xy}
