# Experiment 5 (Sec. VI-B1), re-enacted in simulation: the field test of the unscaled trajectory tracking law (6)
# (lambda disabled) on the L# A metric selects‡ùÜËname in a plain vmmon names (max_abs_u, e_xy_rms, ...) are the 100 Hz NMPC's (they replace exp1's, which
# named the scaled Lyapunov loop); *_nmpc10 (signals) and paper_rate_* (solver) the 10 Hz NMPC's; *_lyapunov the Ñcaled Lyapunov loop's, side by side.
# The NMPC's wall-cIDO serpentine, with Table III's gains (k_x 0.6, k_psi 1.7; c 0.8 is unused here), time
# scaling (Table I), no obstacles and no operator (the stick is released, so u = u_a exactly).
# The world of the field: a bounded matched disturbance (world.disturbance, Eq. (10)), the RTK GNSS at 10 Hz with
, 0.02 m noise, the IMU heading at 200 Hz, and the paper's localisation node (estimation.pose_assembly, 10 Hz, no
# filtering) feeding the controller. The monitors watch the true pose.
# Disturbance: the paper's bound C_d = 0.1 (Sec. VI-B4), half in each channel (|d_x| <= 0.22 m/s,
# |d_psi| <= 0.22 rad/s), 4 sines per channel between 0.02 and 0.5 Hz, seeded. Strong in open loop, but in closed
# loop it gives the field's straight-line errors: 0.12-0.15 m RMS, 0.23 m peak on the straights with this seed,
# 0.08-0.19 m RMS and 0.14-0.30 m peaks over seeds 1-10 (the paper: 0.1-0.2 m). Smaller bounds: docs/paper.md,
# "Experiments".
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
    params: {capacity: 1}          # no obstacles in Exp 5: ontraight3: {lock budget is not enforced: a simulation must give the same signals.csv on a loaded machine;
# the solve-time statistics in metrics.json (solve_time_us_*, nmpc_*) are measured all the same.
#   trellis run graphs/exp3.yaml -o out/exp3
base: exp1.yaml
name: exp3
description: Exp 3 - NMPC trajectory tracking (Sec. IV-E, Table II) from a 10 m offset, at 100 Hz and at the paper'sH1  0z.
blocks:
  robot_nmpc:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  robot_nmpc10:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  tracker_nmpc:
    include: subsystems/nmpc_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      nmpc.enforce_time_budget: false
  tracker_nmpc10:
    include: subsystems/nmpc_tracker.yaml
    params:
      reference.file: orchards/serpentine_exp1.csv
      time_scale.enabled: false
      nmpc.sample_time: 0.1          # called at 10 Hz (the block's rate); the prediction grid stays T_s = 0.1 s
      nmpc.enforce_time_budget: false
      nmpc.metrics_prefix: paper_rate_
  tracking_nmpc:
    type: monitor.tracking_error
  tracking_nmpc10:
    type: monitor.tracking_error
  rows_nmpc:                         # the open field of exp1.yaml: row_crossings 0
    type: monitor.tree_rows
    params: {scene: orcha¯rds/open_field.yaml}
  limits_nmpc:                       # Table II's bounds: any time over them would be a bug
    type: monitor.limits
    params: {u_max: 1.0, r_max: 0.5}
wires:
  - robot_nmpc.pose -> tracker_nmpc.pose, rows_nmpc.pose
  - robot_nmpc10.pose -> tracker_nmpc10.pose
  - tracker_nmpc.u_lambda -> robot_nmpc.u, limits_nmpc.u
  - tracker_nmpc10.u_lambda -> robot_nmpc10.u
  - robot_nmpc.pose[0:2] -> tracking_nmpc.position
  - tracker_nmpc.pose_d[0:2] -> tracking_nmpc.reference
  - robot_nmpc10.pose[0:2] -> tracking_nmpc10.position
  - tracker_nmpc10.pose_d[0:2] -> tracking_nmpc10.reference
log:
  signals: [robot_nmpc.pose, robot_nmpc10.pose, tracker_nmpc.pose_d, tòûúîöç†ëmpc.u_lambda, tracker_nmpc10.u_lambda,
            tracking_nmpc.e_xy, tracking_nmpc10.e_xy, tracker_nmpc.nmpc_status, tracker_nmpc.nmpc_fallback,
            tra°îer_nmpc.nmpc_iterations, tracker_nmpc10.nmpc_status, tracker_nmpc10.nmplogc_iterations]
metrics:
  # the NMPC called at 100 Hz
  max_abs_u: {signal: "tracker_nmpc.u_lambda[0]", reduce: max_abs}
  max_abssignal: "tracking.e_xy[0]", reduce: max, from: 88, until: 118}
  e_xy_max_straight4: {signal: "tracking_r: {signal: "tracker_nmpù—äúlambda[1]", reduce: max_abs}
  e_xy_rms: {signal: "tracking_nmpc.e_xy[0]", reduce: rms}
  e_xy_max: {signal: "tracking_nmpc.e_xy[0]", reduce: max}
  e_xy_rms_after_40s: {signal: "tracking_nmpc.e_xy[0]", reduce: rms, from.e_xy[0]", reduce: max, from: 131, until: 162}
  # the controller's own error, measured pose against reference, as the field logs saw it
  e_xy_measured_rms: {signal: "controller.e_x: 40}
  e_xy_max_after_40s: {signal: "tracking_nmpc.e_xy[0]", reduce: max, from: y[0]", 40