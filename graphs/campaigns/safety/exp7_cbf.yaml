# The safety campaigns' family (a) (issue 14, item 4; graphs/campaigns/safety_exp7_field.yaml): Exp 7 (the paper's
# CBF as shipped, the field obstacle set, GNSS/IMU models, disturbance; graphs/exp7.yaml) with
# - the obstacles as parameters: the three cones (rows of obstacles.static, named as in the scene) and one obstacle
#   moving at a constant velocity of either sign (obstacles.moving: vx < 0 drives it along -X), so that the campaign
#   moves them;
# - the monitors the campaign counts: mission progress, stalls and the no-passage classification
#   (monitor.mission_progress), and the limits of the command and of the executed input (monitor.limits).
# - the IMU sampled at the controller's 100 Hz (the controller reads it at 100 Hz in any case: it holds the newest
#   sample), so that the base period is 0.01 s instead of 0.005: half the ticks of a run, for the campaign's cost.
# The controllers of the campaign are variants of this file: exp7_filter.yaml, exp7_nmpc.yaml.
#   trellis run graphs/campaigns/safety/exp7_cbf.yaml -o out/safety_exp7_cbf
base: ../../exp7.yaml
name: safety_exp7_cbf
clock: {base_period: 0.01, duration: 200}
blocks:
  imu:
    type: sensors.imu_heading
    sample_time: 0.01
  obstacles:                       # slots 0-2: Obs1, Obs2, Obs3; 3: Moving (exp7's, as a constant velocity)
    type: world.obstacles
    params:
      static: [{x: 10, y: -2.8, r_safe: 0.6}, {x: -1.2, y: -3.8, r_safe: 0.6}, {x: 10, y: -7.7, r_safe: 0.6}]
      static_names: "Obs1, Obs2, Obs3"
      moving: [{x: 5, y: 0, vx: 0.35, vy: 0, r_safe: 0.6, t_start: 0}]
      moving_names: Moving
  limits:                          # a command held at a limit may round above it: 1e-9 is not a violation
    type: monitor.limits
    params: {tolerance: 1.0e-9}
  mission:
    type: monitor.mission_progress
    params: {reference: ../../orchards/lido_field_serpentine.csv, scene: ../../orchards/lido_field.yaml}
wires:
  - robot.pose -> mission.pose
  - obstacles.obstacles -> mission.obstacles
  - controller.finished -> mission.finished
  - base_limiter.u -> mission.u, limits.executed   # what the plant executes: the base's limiter's output
metrics:
  yaw_limit_exceeded_s: {signal: "limits.exceeded[1]", reduce: time_nonzero}
  executed_limits_exceeded_s: {signal: "limits.executed_exceeded[0]", reduce: time_nonzero}
  executed_yaw_limit_exceeded_s: {signal: "limits.executed_exceeded[1]", reduce: time_nonzero}
  progress_m: {signal: "mission.progress[0]", reduce: last}
  stalls: {signal: "mission.stalled[0]", reduce: count_rising}
  stall_s: {signal: "mission.stalled[0]", reduce: time_nonzero}
  blocked_s: {signal: "mission.blocked[0]", reduce: time_nonzero}
  unfinished_feasible: {signal: "mission.unfinished_feasible[0]", reduce: last}
  no_passage: {signal: "mission.no_passage[0]", reduce: last}
  no_passage_moving: {signal: "mission.no_passage_moving[0]", reduce: last}
