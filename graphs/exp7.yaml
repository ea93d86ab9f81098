# Experiment 7 (Sec. VI-B2, Fig. 16), re-enacted in simulation: the CBF collision avoidance (32) on the LIDO
# serpentine with the field obstacle set (orchards/lido_field.yaml: the printed field coordinates read in Fig. 3's
# NED frame and converted into ours by y -> -y, docs/paper.md "The orchard", decision 8): Obs1 (10, -2.8),
# Obs2 (-1.2, -3.8) inside the near headland turn (a left turn), Obs3 (10, -7.7), and one virtual obstacle moving
# along +X at 0.35 m/s from (5, 0), met first. Table III's gains (k_x 0.6, k_psi 1.7, c 0.8), lambda and time
# scaling on, no operator (the stick is released: u = u_a). The field world as in exp6.yaml: disturbance
# C_d = 0.1, RTK GNSS, IMU, the localisation node; the monitors watch the true pose.
# CBF: tuned for the 2.7 m aisles as in exp2a.yaml (K 1, C 0.2, k_cbf 4, r_max 0.5, rate_fraction 0.8), turning to
# the paper's default side, left, as in every graph (D6). With the NED reading that side passes Obs3 on its wide
# side and Obs2 on the inside of the near turn, where the field run's violation happened.
#   trellis run graphs/exp7.yaml -o out/exp7
name: exp7
description: Exp 7 (field, re-enacted) - CBF collision avoidance, field obstacle set, GNSS/IMU models, disturbance.
clock: {base_period: 0.005, duration: 200}
solver: {type: cvode, method: adams}
seed: 7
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
    type: hmi.scripted_operator    # no operator input in Exp 7 (Table I): the hand stays off the stick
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
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_field.yaml}
  clearance:
    type: monitor.obstacle_distance
  limits:
    type: monitor.limits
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
  - controller.u -> base_limiter.command, limits.u
  - base_limiter.u -> robot.u
log:
  period: 0.05
  signals: [robot.pose, pose.pose, pose.stale, disturbance.d, stick.stick, controller.mapped, controller.u,
            base_limiter.u, controller.u_a, controller.u_lambda, controller.u_o, controller.weights, controller.lambda,
            controller.V, controller.lambda_active, controller.epsilon, controller.time_scale_active,
            controller.pose_d, controller.B, controller.I, controller.J, controller.cbf_active, controller.e_xy,
            controller.finished, obstacles.obstacles, tracking.e_xy, rows.clearance, rows.crossings,
            clearance.clearance, clearance.dis2obs, clearance.nearest]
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
  cbf_active_s: {signal: "controller.cbf_active[0]", reduce: time_nonzero}
  cbf_activations: {signal: "controller.cbf_active[0]", reduce: count_rising}
  e_xy_measured_rms: {signal: "controller.e_xy[0]", reduce: rms}
  pose_stale_s: {signal: "pose.stale[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp7.png
    title: "Experiment 7 (field, simulated): CBF collision avoidance (32), field obstacle set"
    panels:
      - title: Reference and actual trajectories, with obstacle locations
        xy: true
        background: orchards/lido_field.yaml
        obstacles: obstacles.obstacles   # each record by its name: Obs1..Obs3, Moving
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: Distance to the closest obstacle less its safe radius, and dis2obs (48)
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
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
          - {y: "controller.u_o[0]", label: u_o, style: dotted}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
          - {y: "controller.u_o[1]", label: r_o, style: dotted}
      - title: λ, ε and the position error (47)
        series:
          - {y: "controller.lambda[0]", label: λ}
          - {y: "controller.epsilon[0]", label: ε, style: dashed}
          - {y: "tracking.e_xy[0]", label: "e_xy [m]", style: dotted}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
