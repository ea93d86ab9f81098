# Experiment 1 (Sec. VI-A1, Fig. 8): Lyapunov trajectory tracking from a 10 m offset, without and with the
# geometric lambda scaling (18). Two closed loops side by side in one graph, so that one figure shows both
# trajectories as Fig. 8 does:
#   robot_unscaled <- tracker_unscaled: law (6) (lambda disabled, lambda = 1)
#   robot_scaled   <- tracker_scaled:   law (18) with lambda of (19), c = 0.7 (the simulation value, PAPER-NOTES 6)
# The reference is the LIDO serpentine translated to start at (0, 10) (orchards/serpentine_exp1.csv); both robots
# start at (0, 0) heading +X, in an open field (no tree rows, no obstacles).
# Deviation: time scaling is off, although Table I ticks it for Exp 1. With the 10 m initial error (> e_max = 4 m)
# epsilon = 0.5 + 0.5 tanh(3 (3 - 10)) ~ 1e-18: the reference would never start, and with the feed-forward scaled
# by epsilon (D18) the only term that turns the robot toward a lateral offset (y~ u_d) vanishes, so neither robot
# would move at all. Fig. 8's text ("lambda > 1 from 0 s to 24 s", the unscaled robot "reached the reference
# faster") describes a reference that moves from t = 0. docs/paper.md, "Experiments".
#   trellis run graphs/exp1.yaml -o out/exp1
name: exp1
description: Exp 1 - Lyapunov tracking from a 10 m offset, unscaled law (6) against lambda-scaled law (18), c = 0.7.
clock: {base_period: 0.01, duration: 180}
solver: {type: cvode, method: adams}
seed: 1
blocks:
  robot_unscaled:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  robot_scaled:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  # Each robot's base with its own limits, as on the Husky (plant.base_limiter, docs/paper.md D23).
  base_limiter_unscaled:
    type: plant.base_limiter
  base_limiter_scaled:
    type: plant.base_limiter
  tracker_unscaled:
    include: subsystems/lyapunov_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      lambda.enabled: false
      c: 0.7                         # lyap.guarantee_c (and lambda.c, unused while lambda is disabled)
  tracker_scaled:
    include: subsystems/lyapunov_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      c: 0.7                         # lambda.c and lyap.guarantee_c
  tracking_unscaled:
    type: monitor.tracking_error
  tracking_scaled:
    type: monitor.tracking_error
  limits_unscaled:
    type: monitor.limits
  limits_scaled:
    type: monitor.limits
  # Exp 1 is in an open field ("The orchard", decision 6): no obstacles (one empty slot) and no tree lines, so
  # min_obstacle_clearance is +inf (null in metrics.json) and row_crossings 0.
  obstacles:
    type: world.obstacles
    params: {capacity: 1}
  clearance:
    type: monitor.obstacle_distance
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/open_field.yaml}
wires:
  - robot_unscaled.pose -> tracker_unscaled.pose
  - tracker_unscaled.u_lambda -> base_limiter_unscaled.command, limits_unscaled.u
  - base_limiter_unscaled.u -> robot_unscaled.u
  - robot_scaled.pose -> tracker_scaled.pose
  - tracker_scaled.u_lambda -> base_limiter_scaled.command, limits_scaled.u
  - base_limiter_scaled.u -> robot_scaled.u
  - robot_unscaled.pose[0:2] -> tracking_unscaled.position
  - tracker_unscaled.pose_d[0:2] -> tracking_unscaled.reference
  - robot_scaled.pose[0:2] -> tracking_scaled.position
  - tracker_scaled.pose_d[0:2] -> tracking_scaled.reference
  - robot_scaled.pose[0:2] -> clearance.position
  - robot_scaled.pose -> rows.pose
  - obstacles.obstacles -> clearance.obstacles
log:
  period: 0.05
  signals: [robot_unscaled.pose, robot_scaled.pose, tracker_scaled.pose_d, tracker_unscaled.u_lambda,
            tracker_scaled.u_lambda, tracker_scaled.lambda, tracker_scaled.V, tracker_scaled.lambda_active,
            tracker_scaled.rates, base_limiter_unscaled.u, base_limiter_scaled.u,
            tracker_unscaled.V, tracking_unscaled.e_xy, tracking_scaled.e_xy, tracker_scaled.finished]
metrics:
  # the scaled run (law (18), c = 0.7): bounds |u| <= 0.7 + 0.6 sqrt(1.4) = 1.41 m/s, |r| <= |r_d| + 2.18 rad/s (D4)
  max_abs_u: {signal: "tracker_scaled.u_lambda[0]", reduce: max_abs}
  max_abs_r: {signal: "tracker_scaled.u_lambda[1]", reduce: max_abs}
  # max_abs_u, max_abs_r: the command; *_executed: what the base executed (1 m/s, 2 rad/s at most)
  max_abs_u_executed: {signal: "base_limiter_scaled.u[0]", reduce: max_abs}
  max_abs_r_executed: {signal: "base_limiter_scaled.u[1]", reduce: max_abs}
  base_limited_u_s: {signal: "base_limiter_scaled.limited[0]", reduce: time_nonzero}   # the base changed u
  base_limited_r_s: {signal: "base_limiter_scaled.limited[1]", reduce: time_nonzero}   # the base changed r
  e_xy_rms: {signal: "tracking_scaled.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking_scaled.e_xy[0]", reduce: max}
  e_xy_rms_after_40s: {signal: "tracking_scaled.e_xy[0]", reduce: rms, from: 40}
  e_xy_max_after_40s: {signal: "tracking_scaled.e_xy[0]", reduce: max, from: 40}
  lambda_max: {signal: "tracker_scaled.lambda[0]", reduce: max}
  lambda_active_s: {signal: "tracker_scaled.lambda_active[0]", reduce: time_nonzero}
  # the unscaled run (law (6))
  max_abs_u_unscaled: {signal: "tracker_unscaled.u_lambda[0]", reduce: max_abs}
  max_abs_r_unscaled: {signal: "tracker_unscaled.u_lambda[1]", reduce: max_abs}
  max_abs_u_executed_unscaled: {signal: "base_limiter_unscaled.u[0]", reduce: max_abs}
  max_abs_r_executed_unscaled: {signal: "base_limiter_unscaled.u[1]", reduce: max_abs}
  base_limited_u_s_unscaled: {signal: "base_limiter_unscaled.limited[0]", reduce: time_nonzero}
  base_limited_r_s_unscaled: {signal: "base_limiter_unscaled.limited[1]", reduce: time_nonzero}
  e_xy_rms_unscaled: {signal: "tracking_unscaled.e_xy[0]", reduce: rms}
  e_xy_max_unscaled: {signal: "tracking_unscaled.e_xy[0]", reduce: max}
  e_xy_max_unscaled_after_40s: {signal: "tracking_unscaled.e_xy[0]", reduce: max, from: 40}
  limits_exceeded_s_unscaled: {signal: "limits_unscaled.exceeded[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits_scaled.exceeded[0]", reduce: time_nonzero}
  # no obstacles, no tree rows and no time scaling in Exp 1: the common metrics with their neutral values
  time_scale_active_s: {signal: "tracker_scaled.time_scale_active[0]", reduce: time_nonzero}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
plots:
  - file: exp1.png
    title: "Experiment 1: Lyapunov tracking from a 10 m offset, unscaled (6) and λ-scaled (18), c = 0.7"
    panels:
      - title: a) Reference and actual trajectories
        xy: true
        xlabel: x [m]
        ylabel: y [m]
        height: 2
        series:
          - {x: "tracker_scaled.pose_d[0]", y: "tracker_scaled.pose_d[1]", label: reference, style: dashed}
          - {x: "robot_unscaled.pose[0]", y: "robot_unscaled.pose[1]", label: unscaled}
          - {x: "robot_scaled.pose[0]", y: "robot_scaled.pose[1]", label: scaled}
      - title: b) Scaling function λ
        ylabel: λ
        series:
          - {y: "tracker_scaled.lambda[0]", label: λ}
        bands:
          - {signal: "tracker_scaled.lambda_active[0]", label: λ-scaling active}
      - title: c) Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "tracker_unscaled.u_lambda[0]", label: u (unscaled)}
          - {y: "tracker_scaled.u_lambda[0]", label: u_λ (scaled)}
      - title: d) Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "tracker_unscaled.u_lambda[1]", label: r (unscaled)}
          - {y: "tracker_scaled.u_lambda[1]", label: r_λ (scaled)}
      - title: Position error (47)
        ylabel: e_xy [m]
        series:
          - {y: "tracking_unscaled.e_xy[0]", label: unscaled}
          - {y: "tracking_scaled.e_xy[0]", label: scaled}
