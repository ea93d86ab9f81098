# Experiment 8 (Sec. VI-B3, Figs. 17-19), re-enacted in simulation: the full shared controller (39) with the CBF
# (32), lambda and time scaling, on the LIDO serpentine with the field obstacle set (orchards/lido_field.yaml: the
# printed field coordinates read in Fig. 3's NED frame and converted into ours by y -> -y, docs/paper.md "The
# orchard", decision 8), the field world of exp6.yaml (disturbance C_d = 0.1, RTK GNSS, IMU, the localisation
# node) and Table III's gains.
# The CBF turns to the left (the paper's default: "by default, avoids the obstacle by turning to the left", as in
# every graph) and avoids the moving obstacle, Obs1 and Obs3 on its own; the operator (hmi.operator_model, in
# operator terms below) forces the avoidance of Obs2 to the right, round the open outside of the near (left)
# headland turn, and then holds the stick at rest from t = 100 s for 15 s: the robot stops, lambda scaling (V > c)
# and time scaling become active (Figs. 18, 19).
# CBF tuned for the 2.7 m aisles as in exp2a.yaml (docs/paper.md, "Experiments", X2), but with K = 0.5: every
# obstacle the CBF takes here is overtaken (the moving one, 0.35 m/s closing speed) or static, and with K = 1 the
# avoidance starts only 0.34 m before the moving obstacle's safe circle (0.72 m before Obs1's), too late to turn
# round an obstacle 0.25 m off the robot's line at r_max; K = 0.5 starts it at 0.62 m (1.07 m). The other graphs
# keep X2's K = 1, chosen with a head-on obstacle (exp2a's, 1.7 m/s closing; X2's aisle test), where a smaller K
# crosses tree lines. docs/robustness-exp8.md.
# This graph is also the base of the deployment (graphs/deploy/*.yaml replace robot, pose, stick, obstacles by
# name): keep the block names robot, stick, operator, obstacles, controller, disturbance, gnss, imu, pose,
# tracking, rows, clearance, limits.
#   trellis run graphs/exp8.yaml -o out/exp8
name: exp8
description: Exp 8 (field, re-enacted) - shared control with CBF, Obs2 avoided to the right by hand, stop at 100 s.
clock: {base_period: 0.005, duration: 240}
solver: {type: cvode, method: adams}
seed: 8
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  base_limiter:                # the robot base's own limits, as on the Husky (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  disturbance:
    type: world.disturbance
    params: {C_d: 0.1, surge_share: 0.5, components: 4, min_frequency: 0.02, max_frequency: 0.5}
  gnss:
    type: sensors.gnss
  imu:
    type: sensors.imu_heading
  pose:
    type: estimation.pose_assembly
  stick:
    type: hmi.stick
  operator:
    # The operator at the station (docs/operator-model.md): sees the robot and the cones, steers through the stick
    # with a 0.25 s reaction delay, McRuer's crossover gain and a 0.1 s neuromuscular lag.
    type: hmi.operator_model
    params:
      reaction_delay: 0.25
      intents:
        # Within 3 m of Obs2 (-1.2, -3.8), 0.12 m inside the near headland turn (a left turn), pass it on its right,
        # the open outside of the turn, 0.3 m beyond its safe circle, at 0.3 m/s; once it is abeam, go on round it
        # on the left at 1 m until heading along the third aisle (+X), and let go (the controller takes the robot
        # back onto the aisle).
        - {do: pass, when: near, obstacle: Obs2, within: 3.0, side: right, margin: 0.3, speed: 0.3}
        - {do: shortcut, x: -1.2, y: -3.8, side: left, margin: 1.0, speed: 0.3, heading: 0}
        # At t = 100 s hold the stick at rest for 15 s: the robot stops (Fig. 17). The stop is ordered for 100 s and
        # obeyed then even if the Obs2 manoeuvre is still under way (interrupts: the manoeuvre resumes after it).
        - {do: stop, when: time, at: 100, duration: 15, interrupts: true}
  obstacles:                       # slots 0-2: Obs1, Obs2, Obs3 (the scene's cones); 3: the moving obstacle
    type: world.obstacles
    params:
      scene: orchards/lido_field.yaml
      # The scene's moving obstacle as a path that ends at x = 34 m, 6.6 m beyond the far headland turn (out of
      # the CBF's reach), so that it stays inside the trajectory plot instead of running on for ever.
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
      tracker/reference.file: orchards/lido_field_serpentine.csv
      cbf: {K: 0.5, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_field.yaml}
  clearance:
    type: monitor.obstacle_distance
  limits:
    type: monitor.limits
  time: {type: sources.clock}      # for the stop's start time, a metric
wires:
  - disturbance.d -> robot.d
  - robot.pose -> gnss.pose, imu.pose, rows.pose
  - robot.pose[0:2] -> tracking.position, clearance.position
  - controller.pose_d[0:2] -> tracking.reference
  - controller.cbf_active -> clearance.active
  - gnss.position -> pose.gnss_position
  - gnss.stamp -> pose.gnss_stamp
  - gnss.valid -> pose.gnss_valid
  - imu.heading -> pose.heading
  - imu.stamp -> pose.imu_stamp
  - imu.valid -> pose.imu_valid
  - pose.pose -> controller.pose
  - obstacles.obstacles -> controller.obstacles, clearance.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
  - stick.stick -> operator.stick
  - controller.u -> base_limiter.command, limits.u
  - base_limiter.u -> robot.u
log:
  period: 0.05
  signals: [robot.pose, pose.pose, pose.stale, disturbance.d, stick.stick, operator.hand, operator.intent,
            controller.mapped, controller.u, base_limiter.u,
            controller.u_a, controller.u_lambda, controller.u_o, controller.V_h,
            controller.weights, controller.lambda, controller.V, controller.lambda_active, controller.epsilon,
            controller.time_scale_active, controller.pose_d, controller.h, controller.B, controller.I, controller.J,
            controller.cbf_active, controller.e_xy, controller.finished, obstacles.obstacles, tracking.e_xy,
            rows.clearance, rows.crossings, clearance.clearance, clearance.dis2obs, clearance.nearest]
metrics:
  max_abs_u: {signal: "controller.u[0]", reduce: max_abs}
  max_abs_r: {signal: "controller.u[1]", reduce: max_abs}
  # max_abs_u, max_abs_r: the command; *_executed: what the base executed (1 m/s, 2 rad/s at most)
  max_abs_u_executed: {signal: "base_limiter.u[0]", reduce: max_abs}
  max_abs_r_executed: {signal: "base_limiter.u[1]", reduce: max_abs}
  base_limited_u_s: {signal: "base_limiter.limited[0]", reduce: time_nonzero}   # the base changed u
  base_limited_r_s: {signal: "base_limiter.limited[1]", reduce: time_nonzero}   # the base changed r
  e_xy_rms: {signal: "tracking.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking.e_xy[0]", reduce: max}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}
  min_dis2obs: {signal: "clearance.dis2obs[0]", reduce: min}            # Eq. (48) as printed, m^2
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  lambda_active_s: {signal: "controller.lambda_active[0]", reduce: time_nonzero}
  lambda_max: {signal: "controller.lambda[0]", reduce: max}
  cbf_active_s: {signal: "controller.cbf_active[0]", reduce: time_nonzero}
  cbf_activations: {signal: "controller.cbf_active[0]", reduce: count_rising}
  cbf_cancelling_s: {signal: "controller.cbf_cancelling[0]", reduce: time_nonzero}   # D24: CBF turn cancelled by the tracker
  # The stop: while the operator's stop intent (intents[2]) is active (operator.intent = [2, 1]), wherever the
  # robot's timing puts it: the command from 3 s on (the reaction delay, up to 1 s, and the braking), the automatic
  # command the operator overrides, the error that grows meanwhile.
  stop_started_at: {signal: time.t, reduce: min, while: {signal: operator.intent, equals: [2, 1]}}
  stop_s: {signal: "operator.intent[1]", reduce: time_nonzero, while: {signal: operator.intent, equals: [2, 1]}}
  max_speed_stop: {signal: "controller.u[0]", reduce: max_abs, while: {signal: operator.intent, equals: [2, 1], after: 3}}
  max_u_a_stop: {signal: "controller.u_a[0]", reduce: max, while: {signal: operator.intent, equals: [2, 1]}}
  e_xy_max_stop: {signal: "tracking.e_xy[0]", reduce: max, while: {signal: operator.intent, equals: [2, 1]}}
  e_xy_measured_rms: {signal: "controller.e_xy[0]", reduce: rms}
  pose_stale_s: {signal: "pose.stale[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp8.png
    title: "Experiment 8 (field, simulated): shared control with CBF; Obs2 to the right by hand, stop at 100 s"
    panels:
      - title: a) Reference and actual trajectories, with obstacle locations
        xy: true
        background: orchards/lido_field.yaml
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
          - {signal: "operator.hand[0]", label: operator holds the stick}
      - title: c) Mapped surge speed u_m and joystick pitch u_joy
        series:
          - {y: "controller.mapped[0]", label: u_m}
          - {y: "stick.stick[0]", label: u_joy, style: dashed}
      - title: d) Yaw rate r and joystick roll r_joy
        series:
          - {y: "controller.u[1]", label: "r [rad/s]"}
          - {y: "stick.stick[1]", label: r_joy, style: dashed}
        bands:
          - {signal: "controller.cbf_active[0]", label: CBF active}
  - file: exp8_lambda.png
    title: "Experiment 8: effect of the λ scaling (Fig. 18)"
    panels:
      - title: a) Lyapunov function V and λ
        series:
          - {y: "controller.V[0]", label: V}
          - {y: "controller.lambda[0]", label: λ, style: dashed}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: b) Surge speed u and u_λ
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: c) Yaw rate r and r_λ
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
  - file: exp8_time_scaling.png
    title: "Experiment 8: the reference time re-scaling (Fig. 19)"
    panels:
      - title: Reference x_d and robot x
        ylabel: x [m]
        series:
          - {y: "controller.pose_d[0]", label: x_d}
          - {y: "robot.pose[0]", label: x, style: dashed}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: ε and the position error (47)
        series:
          - {y: "controller.epsilon[0]", label: ε}
          - {y: "tracking.e_xy[0]", label: "e_xy [m]", style: dashed}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
  - file: exp8_cbf.png
    title: "Experiment 8: clearances and the CBF"
    panels:
      - title: Distance to the closest obstacle less its safe radius, dis2obs (48), footprint clearance to the rows
        ylabel: "[m], [m²]"
        series:
          - {y: "clearance.clearance[0]", label: "clearance [m]"}
          - {y: "clearance.dis2obs[0]", label: "dis2obs [m²]", style: dashed}
          - {y: "rows.clearance[0]", label: "row clearance [m]", style: dotted}
        bands:
          - {signal: "controller.cbf_active[0]", label: CBF active}
      - title: I (30) and J (31)
        ylabel: "[1/(m² s)]"
        series:
          - {y: "controller.I[0]", label: I}
          - {y: "controller.J[0]", label: J, style: dashed}
      - title: Disturbance
        series:
          - {y: "disturbance.d[0]", label: "d_x [m/s]"}
          - {y: "disturbance.d[1]", label: "d_ψ [rad/s]", style: dashed}
