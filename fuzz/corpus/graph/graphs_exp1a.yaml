# Experiment 1A (Sec. VI-A2, Fig. 9): shared control (39) without time scaling. The operator holds the stick at rest
# 25-40 s, 70-80 s and 140-160 s; the robot stops while the reference keeps evolving, and after each release the
# automatic controller takes a shortcut to the reference, here through a tree row of the LIDO orchard.
# Fig. 3 closed: robot (plant.unicycle) <- controller (subsystems/shared_controller.yaml) <- stick (hmi.stick)
# <- operator (hmi.scripted_operator); no obstacles (an empty slot), CBF off (Table I: no obstacle avoidance),
# lambda scaling on with the simulation's c = 0.7, time scaling off.
#   trellis run graphs/exp1a.yaml -o out/exp1a
name: exp1a
description: Exp 1A - shared control without time scaling; three operator stops; shortcuts through the tree rows.
clock: {base_period: 0.01, duration: 240}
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
      timeline:                # hold the stick at rest (stop), Sec. VI-A2
        - {t_start: 25, t_end: 40, pitch: 0, roll: 0, grip: 1}
        - {t_start: 70, t_end: 80, pitch: 0, roll: 0, grip: 1}
        - {t_start: 140, t_end: 160, pitch: 0, roll: 0, grip: 1}
  obstacles:
    type: world.obstacles
    params: {capacity: 1}      # no obstacles in Exp 1A: one empty slot
  controller:
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      tracker/time_scale.enabled: false
      c: 0.7                         # tracker/lambda.c and tracker/lyap.guarantee_c
      cbf.enabled: false
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_rows.yaml}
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
            controller.u_lambda, controller.V_h, controller.weights, controller.lambda, controller.V,
            controller.lambda_active, controller.epsilon, controller.time_scale_active, controller.pose_d,
            controller.finished, tracking.e_xy, rows.clearance, rows.crossings]
metrics:
  max_abs_u: {signal: "controller.u[0]", reduce: max_abs}
  max_abs_r: {signal: "controller.u[1]", reduce: max_abs}
  e_xy_rms: {signal: "tracking.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking.e_xy[0]", reduce: max}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}   # +inf: no obstacles
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  lambda_active_s: {signal: "controller.lambda_active[0]", reduce: time_nonzero}
  lambda_max: {signal: "controller.lambda[0]", reduce: max}
  max_abs_u_a: {signal: "controller.u_a[0]", reduce: max_abs}
  # the robot during the stops (after 3 s to settle) and the error they leave
  max_speed_stop1: {signal: "controller.u[0]", reduce: max_abs, from: 28, until: 39.7}
  max_speed_stop2: {signal: "controller.u[0]", reduce: max_abs, from: 73, until: 79.7}
  max_speed_stop3: {signal: "controller.u[0]", reduce: max_abs, from: 143, until: 159.7}
  e_xy_at_release1: {signal: "tracking.e_xy[0]", reduce: max, from: 39.9, until: 40.1}
  e_xy_at_release3: {signal: "tracking.e_xy[0]", reduce: max, from: 159.9, until: 160.1}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp1a.png
    title: "Experiment 1A: shared control without time scaling, operator stops 25-40 s, 70-80 s, 140-160 s"
    panels:
      - title: a) Reference and actual trajectories
        xy: true
        background: orchards/lido_rows.yaml
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: "b) e^(−V_h) and the stick errors"
        series:
          - {y: "controller.weights[0]", label: "e^(−V_hx)"}
          - {y: "controller.weights[1]", label: "e^(−V_hψ)", style: dashed}
        bands:
          - {signal: "operator.hand[0]", label: operator holds the stick}
      - title: c) Mapped surge speed u_m and joystick pitch u_joy
        series:
          - {y: "controller.mapped[0]", label: u_m}
          - {y: "stick.stick[0]", label: u_joy, style: dashed}
      - title: d) Mapped yaw rate r_m and joystick roll r_joy
        series:
          - {y: "controller.mapped[1]", label: r_m}
          - {y: "stick.stick[1]", label: r_joy, style: dashed}
  - file: exp1a_commands.png
    title: "Experiment 1A: commands, λ and the position error"
    panels:
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
      - title: λ and V
        series:
          - {y: "controller.lambda[0]", label: λ}
          - {y: "controller.V[0]", label: V, style: dashed}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Position error (47) and footprint clearance to the tree lines
        ylabel: "[m]"
        series:
          - {y: "tracking.e_xy[0]", label: e_xy}
          - {y: "rows.clearance[0]", label: row clearance, style: dashed}
