# Experiment 5 (Sec. VI-B1), re-enacted in simulation: the field test of the unscaled trajectory tracking law (6)
# (lambda disabled) on the LIDO serpentine, with Table III's gains (k_x 0.6, k_psi 1.7; c 0.8 is unused here), time
# scaling (Table I), no obstacles and no operator (the stick is released, so u = u_a exactly).
# The world of the field: a bounded matched disturbance (world.disturbance, Eq. (10)), the RTK GNSS at 10 Hz with
# 0.02 m noise, the IMU heading at 200 Hz, and the paper's localisation node (estimation.pose_assembly, 10 Hz, no
# filtering) feeding the controller. The monitors watch the true pose.
# Disturbance: the paper's bound C_d = 0.1 (Sec. VI-B4), half in each channel (|d_x| <= 0.22 m/s,
# |d_psi| <= 0.22 rad/s), 4 sines per channel between 0.02 and 0.5 Hz, seeded. Strong in open loop, but in closed
# loop it gives the field's straight-line errors: 0.12-0.16 m RMS, 0.24 m peak on the straights with this seed,
# 0.08-0.19 m RMS and 0.14-0.30 m peaks over seeds 1-10 (the paper: 0.1-0.2 m). Smaller bounds: docs/paper.md,
# "Experiments".
# Orchard: orchards/lido_field_rows.yaml and lido_field_serpentine.csv, the field's printed coordinates read in
# Fig. 3's NED frame and converted into ours by y -> -y (docs/paper.md, "The orchard", decision 8).
#   trellis run graphs/exp5.yaml -o out/exp5
name: exp5
description: Exp 5 (field, re-enacted) - unscaled tracking (6), Table III gains, GNSS/IMU models, disturbance.
clock: {base_period: 0.005, duration: 200}
solver: {type: cvode, method: adams}
seed: 5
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
    type: hmi.scripted_operator    # no operator input in Exp 5: the hand stays off the stick
  obstacles:
    type: world.obstacles
    params: {capacity: 1}          # no obstacles in Exp 5: one empty slot
  controller:
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_field_serpentine.csv
      cbf.enabled: false
      tracker/lambda.enabled: false   # law (6): lambda = 1
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_field_rows.yaml}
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
            base_limiter.u, controller.u_a, controller.u_lambda, controller.weights, controller.lambda, controller.V,
            controller.lambda_active, controller.epsilon, controller.time_scale_active, controller.pose_d,
            controller.e_xy, controller.finished, tracking.e_xy, rows.clearance, rows.crossings]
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
  # e_xy on the four straights (between the turns, 5 s after each turn to recover), true pose against reference
  e_xy_rms_straight1: {signal: "tracking.e_xy[0]", reduce: rms, from: 5, until: 36}
  e_xy_rms_straight2: {signal: "tracking.e_xy[0]", reduce: rms, from: 48, until: 76}
  e_xy_rms_straight3: {signal: "tracking.e_xy[0]", reduce: rms, from: 88, until: 118}
  e_xy_rms_straight4: {signal: "tracking.e_xy[0]", reduce: rms, from: 131, until: 162}
  e_xy_max_straight1: {signal: "tracking.e_xy[0]", reduce: max, from: 5, until: 36}
  e_xy_max_straight2: {signal: "tracking.e_xy[0]", reduce: max, from: 48, until: 76}
  e_xy_max_straight3: {signal: "tracking.e_xy[0]", reduce: max, from: 88, until: 118}
  e_xy_max_straight4: {signal: "tracking.e_xy[0]", reduce: max, from: 131, until: 162}
  # the controller's own error, measured pose against reference, as the field logs saw it
  e_xy_measured_rms: {signal: "controller.e_xy[0]", reduce: rms}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}   # +inf: no obstacles
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  lambda_active_s: {signal: "controller.lambda_active[0]", reduce: time_nonzero}
  lambda_max: {signal: "controller.lambda[0]", reduce: max}
  V_max: {signal: "controller.V[0]", reduce: max}
  pose_stale_s: {signal: "pose.stale[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp5.png
    title: "Experiment 5 (field, simulated): unscaled tracking (6), Table III gains, GNSS/IMU and disturbance"
    panels:
      - title: Reference and actual trajectories
        xy: true
        background: orchards/lido_field_rows.yaml
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: Norm of the position error (47)
        ylabel: e_xy [m]
        series:
          - {y: "tracking.e_xy[0]", label: e_xy (true pose)}
          - {y: "controller.e_xy[0]", label: e_xy (measured pose), style: dotted}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Lyapunov function V and λ
        series:
          - {y: "controller.V[0]", label: V}
          - {y: "controller.lambda[0]", label: λ, style: dashed}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
      - title: Disturbance
        series:
          - {y: "disturbance.d[0]", label: "d_x [m/s]"}
          - {y: "disturbance.d[1]", label: "d_ψ [rad/s]", style: dashed}
