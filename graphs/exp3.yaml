# Experiment 3 (Sec. VI-A6, Fig. 13): the NMPC of Sec. IV-E (Eqs. (44)-(46), Table II: N = 15, T_s = 0.1 s,
# N_sub = 5, |u| <= 1 m/s, |r| <= 0.5 rad/s) as the trajectory tracker, under the conditions of Experiment 1:
# the LIDO serpentine translated to start at (0, 10), the robot at (0, 0) heading +X, open field, time scaling off
# (exp1.yaml explains why). Built on exp1.yaml, whose two Lyapunov loops stay in the graph unchanged (their
# figure exp1.png and their metrics *_unscaled, lambda_* come out of this run too), with two NMPC loops added:
#   robot_nmpc   <- tracker_nmpc:   the NMPC called every 10 ms (our rate; warm start shifted by 0.01 s)
#   robot_nmpc10 <- tracker_nmpc10: the NMPC called every 0.1 s, the paper's 10 Hz, its command held in between
# Both trackers are graphs/subsystems/nmpc_tracker.yaml, the drop-in for lyapunov_tracker.yaml (docs/nmpc.md); their
# obstacles input is left unconnected: an open field.
# Metrics under the common names (max_abs_u, e_xy_rms, ...) are the 100 Hz NMPC's (they replace exp1's, which
# named the scaled Lyapunov loop); *_nmpc10 (signals) and paper_rate_* (solver) the 10 Hz NMPC's; *_lyapunov the scaled Lyapunov loop's, side by side.
# The NMPC's wall-clock budget is not enforced: a simulation must give the same signals.csv on a loaded machine;
# the solve-time statistics in metrics.json (solve_time_us_*, nmpc_*) are measured all the same.
#   trellis run graphs/exp3.yaml -o out/exp3
base: exp1.yaml
name: exp3
description: Exp 3 - NMPC trajectory tracking (Sec. IV-E, Table II) from a 10 m offset, at 100 Hz and at the paper's 10 Hz.
blocks:
  robot_nmpc:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  robot_nmpc10:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  base_limiter_nmpc:                 # each robot's base with its own limits (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  base_limiter_nmpc10:
    type: plant.base_limiter
  tracker_nmpc:
    include: subsystems/nmpc_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      nmpc.enforce_time_budget: false
      nmpc.base_hold: true           # the base's 0.1 s hold and rate limits in the model (docs/nmpc.md, 2)
      nmpc.max_du: 3.0
      nmpc.max_dr: 6.0
  tracker_nmpc10:
    include: subsystems/nmpc_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      nmpc.sample_time: 0.1          # called at 10 Hz (the block's rate); the prediction grid stays T_s = 0.1 s
      nmpc.enforce_time_budget: false
      nmpc.base_hold: true
      nmpc.max_du: 3.0
      nmpc.max_dr: 6.0
      nmpc.metrics_prefix: paper_rate_
  tracking_nmpc:
    type: monitor.tracking_error
  tracking_nmpc10:
    type: monitor.tracking_error
  rows_nmpc:                         # the open field of exp1.yaml: row_crossings 0
    type: monitor.tree_rows
    params: {scene: orchards/open_field.yaml}
  limits_nmpc:                       # Table II's bounds: any time over them would be a bug
    type: monitor.limits
    params: {u_max: 1.0, r_max: 0.5}
wires:
  - robot_nmpc.pose -> tracker_nmpc.pose, rows_nmpc.pose
  - robot_nmpc10.pose -> tracker_nmpc10.pose
  - tracker_nmpc.u_lambda -> base_limiter_nmpc.command, limits_nmpc.u
  - base_limiter_nmpc.u -> robot_nmpc.u
  - tracker_nmpc10.u_lambda -> base_limiter_nmpc10.command
  - base_limiter_nmpc10.u -> robot_nmpc10.u
  - robot_nmpc.pose[0:2] -> tracking_nmpc.position
  - tracker_nmpc.pose_d[0:2] -> tracking_nmpc.reference
  - robot_nmpc10.pose[0:2] -> tracking_nmpc10.position
  - tracker_nmpc10.pose_d[0:2] -> tracking_nmpc10.reference
log:
  signals: [robot_nmpc.pose, robot_nmpc10.pose, tracker_nmpc.pose_d, tracker_nmpc.u_lambda, tracker_nmpc10.u_lambda,
            base_limiter_nmpc.u, base_limiter_nmpc10.u,
            tracking_nmpc.e_xy, tracking_nmpc10.e_xy, tracker_nmpc.nmpc_status, tracker_nmpc.nmpc_fallback,
            tracker_nmpc.nmpc_iterations, tracker_nmpc10.nmpc_status, tracker_nmpc10.nmpc_iterations]
metrics:
  # the NMPC called at 100 Hz
  max_abs_u: {signal: "tracker_nmpc.u_lambda[0]", reduce: max_abs}
  max_abs_r: {signal: "tracker_nmpc.u_lambda[1]", reduce: max_abs}
  max_abs_u_executed: {signal: "base_limiter_nmpc.u[0]", reduce: max_abs}       # what the base executed
  max_abs_r_executed: {signal: "base_limiter_nmpc.u[1]", reduce: max_abs}
  base_limited_u_s: {signal: "base_limiter_nmpc.limited[0]", reduce: time_nonzero}   # the base changed u
  base_limited_r_s: {signal: "base_limiter_nmpc.limited[1]", reduce: time_nonzero}   # the base changed r
  e_xy_rms: {signal: "tracking_nmpc.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking_nmpc.e_xy[0]", reduce: max}
  e_xy_rms_after_40s: {signal: "tracking_nmpc.e_xy[0]", reduce: rms, from: 40}
  e_xy_max_after_40s: {signal: "tracking_nmpc.e_xy[0]", reduce: max, from: 40}
  time_scale_active_s: {signal: "tracker_nmpc.time_scale_active[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits_nmpc.exceeded[0]", reduce: time_nonzero}
  row_crossings: {signal: "rows_nmpc.crossings[0]", reduce: last}
  lambda_max: {signal: "tracker_nmpc.lambda[0]", reduce: max}                  # 1: no lambda-scaling
  lambda_active_s: {signal: "tracker_nmpc.lambda_active[0]", reduce: time_nonzero}
  nmpc_status_max: {signal: "tracker_nmpc.nmpc_status[0]", reduce: max}
  nmpc_fallback_s: {signal: "tracker_nmpc.nmpc_fallback[0]", reduce: time_nonzero}
  # the NMPC called at 10 Hz (the paper's rate)
  max_abs_u_nmpc10: {signal: "tracker_nmpc10.u_lambda[0]", reduce: max_abs}
  max_abs_r_nmpc10: {signal: "tracker_nmpc10.u_lambda[1]", reduce: max_abs}
  max_abs_u_executed_nmpc10: {signal: "base_limiter_nmpc10.u[0]", reduce: max_abs}
  max_abs_r_executed_nmpc10: {signal: "base_limiter_nmpc10.u[1]", reduce: max_abs}
  base_limited_u_s_nmpc10: {signal: "base_limiter_nmpc10.limited[0]", reduce: time_nonzero}
  base_limited_r_s_nmpc10: {signal: "base_limiter_nmpc10.limited[1]", reduce: time_nonzero}
  e_xy_rms_nmpc10: {signal: "tracking_nmpc10.e_xy[0]", reduce: rms}
  e_xy_max_nmpc10: {signal: "tracking_nmpc10.e_xy[0]", reduce: max}
  e_xy_rms_after_40s_nmpc10: {signal: "tracking_nmpc10.e_xy[0]", reduce: rms, from: 40}
  e_xy_max_after_40s_nmpc10: {signal: "tracking_nmpc10.e_xy[0]", reduce: max, from: 40}
  # exp1's scaled Lyapunov loop (law (18), c = 0.7), for the comparison
  max_abs_u_lyapunov: {signal: "tracker_scaled.u_lambda[0]", reduce: max_abs}
  max_abs_r_lyapunov: {signal: "tracker_scaled.u_lambda[1]", reduce: max_abs}
  max_abs_u_executed_lyapunov: {signal: "base_limiter_scaled.u[0]", reduce: max_abs}
  max_abs_r_executed_lyapunov: {signal: "base_limiter_scaled.u[1]", reduce: max_abs}
  e_xy_rms_lyapunov: {signal: "tracking_scaled.e_xy[0]", reduce: rms}
  e_xy_max_lyapunov: {signal: "tracking_scaled.e_xy[0]", reduce: max}
  e_xy_rms_after_40s_lyapunov: {signal: "tracking_scaled.e_xy[0]", reduce: rms, from: 40}
  e_xy_max_after_40s_lyapunov: {signal: "tracking_scaled.e_xy[0]", reduce: max, from: 40}
plots:
  - file: exp3.png
    title: "Experiment 3: NMPC tracking from a 10 m offset (100 Hz and 10 Hz), Lyapunov (18) for comparison"
    panels:
      - title: Reference and actual trajectories (Fig. 13)
        xy: true
        xlabel: x [m]
        ylabel: y [m]
        height: 2
        series:
          - {x: "tracker_nmpc.pose_d[0]", y: "tracker_nmpc.pose_d[1]", label: reference, style: dashed}
          - {x: "robot_nmpc.pose[0]", y: "robot_nmpc.pose[1]", label: NMPC 100 Hz}
          - {x: "robot_nmpc10.pose[0]", y: "robot_nmpc10.pose[1]", label: NMPC 10 Hz, style: dotted}
          - {x: "robot_scaled.pose[0]", y: "robot_scaled.pose[1]", label: Lyapunov (18)}
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "tracker_nmpc.u_lambda[0]", label: u (NMPC 100 Hz)}
          - {y: "tracker_nmpc10.u_lambda[0]", label: u (NMPC 10 Hz), style: dotted}
          - {y: "tracker_scaled.u_lambda[0]", label: u_λ (Lyapunov), style: dashed}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "tracker_nmpc.u_lambda[1]", label: r (NMPC 100 Hz)}
          - {y: "tracker_nmpc10.u_lambda[1]", label: r (NMPC 10 Hz), style: dotted}
          - {y: "tracker_scaled.u_lambda[1]", label: r_λ (Lyapunov), style: dashed}
      - title: Position error (47)
        ylabel: e_xy [m]
        series:
          - {y: "tracking_nmpc.e_xy[0]", label: NMPC 100 Hz}
          - {y: "tracking_nmpc10.e_xy[0]", label: NMPC 10 Hz, style: dotted}
          - {y: "tracking_scaled.e_xy[0]", label: Lyapunov, style: dashed}
      - title: NMPC iterations per call (100 Hz)
        xlabel: t [s]
        series:
          - {y: "tracker_nmpc.nmpc_iterations[0]", label: SQP iterations}
          - {y: "tracker_nmpc.nmpc_status[0]", label: "status (0 solved, 1 iteration cap)", style: dotted}
