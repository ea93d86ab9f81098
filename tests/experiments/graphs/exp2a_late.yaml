# Regression graph of docs/paper.md D25 (issue 14): Exp 2A as it was before hmi.operator_model (commit e67c1ec^,
# the scripted operator of X3), with the Obs2 manoeuvre 0.2 s late. After the operator lets go at 101.9 s the robot
# is at Obs2's safe circle with the cone 68 degrees to its left. The paper's turning term turns left, into the
# cone, the tracker turns right, towards the next aisle: with the law of D7-D9 (controller/cbf.stall_repair=false,
# yaw_precedence=false) the two yaw rates cancel, the surge is 0 on the circle, and the robot stands at clearance
# 0.000 from 109 s until the Obs3 rows move it at 166.6 s, and again at Obs3 from 258 s to the end (never finished).
# Test: CbfRegressions.Exp2aLateManoeuvreDoesNotStallOnTheSafeCircle.
name: exp2a_late
description: Exp 2A with the scripted operator, its Obs2 manoeuvre 0.2 s late (the stall on the safe circle).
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
      # Both axes held (pitch, roll normalised; full pitch = 1.5 m/s, full roll = 2 rad/s, right roll < 0). The
      # sequences were found by a search over the segment times and positions (docs/paper.md, "Experiments", X3).
      timeline:
        # Obs2 (-1.2, 3.8), inside the near headland turn, passed on its right, between its safe circle and the
        # last tree of the middle line (0, 4.05): slow down (pitch 0.12, about 0.2 m/s), pivot right, pivot left
        # (a small lane shift towards the tree end), creep west, then a tight right turn around the tree end.
        - {t_start: 77.20, t_end: 85.44, pitch: 0.12, roll: 0.0, grip: 1}
        - {t_start: 85.44, t_end: 87.57, pitch: 0.0, roll: -0.4, grip: 1}
        - {t_start: 87.57, t_end: 87.67, pitch: 0.12, roll: 0.094, grip: 1}
        - {t_start: 87.67, t_end: 90.05, pitch: 0.0, roll: 0.4, grip: 1}
        - {t_start: 90.05, t_end: 94.69, pitch: 0.12, roll: 0.084, grip: 1}
        - {t_start: 94.69, t_end: 101.93, pitch: 0.12, roll: -0.163, grip: 1}
        # Obs3 (10, 7.7), 0.4 m to the robot's left in the fourth aisle, passed on its right (towards y = 9.45):
        # roll right, roll back, hold a slight right roll while passing, at about 0.6 m/s (pitch 0.42).
        - {t_start: 166.62, t_end: 168.52, pitch: 0.42, roll: -0.2, grip: 1}
        - {t_start: 168.52, t_end: 169.45, pitch: 0.42, roll: 0.247, grip: 1}
        - {t_start: 169.45, t_end: 171.53, pitch: 0.42, roll: -0.061, grip: 1}
  obstacles:                   # slots 0-2: Obs1, Obs2, Obs3 (the scene's static cones); 3: Moving1; 4: Moving2
    type: world.obstacles
    params:
      scene: ../../../graphs/orchards/lido_exp2a.yaml
      # The scene's two moving obstacles, as paths that end at x = 34 m, 6.6 m beyond the far headland turn (out of
      # the CBF's reach), so that they stay inside the trajectory plot instead of running on at constant velocity.
      scene_moving: false
      path_names: "Moving1, Moving2"     # the scene's names for them
      paths:
        - {path: 0, x: 5, y: 0}        # Moving1: from (5, 0) along +X (docs/paper.md, "The orchard", decision 1)
        - {path: 0, x: 34, y: 0}
        - {path: 1, x: -10, y: 2.6}    # Moving2: from (-10, 2.6) along +X, towards the robot, from t = 38 s
        - {path: 1, x: 34, y: 2.6}
      path_motion:
        - {speed: 0.35, r_safe: 0.6, t_start: 0}
        - {speed: 1.0, r_safe: 0.6, t_start: 38}
      path_end: stop
  controller:
    include: ../../../graphs/subsystems/shared_controller.yaml
    params:
      tracker/reference.file: ../../../graphs/orchards/lido_serpentine.csv
      c: 0.7                         # tracker/lambda.c and tracker/lyap.guarantee_c
      # CBF tuned for the 2.7 m aisles (docs/paper.md, "Experiments", X2): K = 1 1/s, C = 0.2 instead of Table III's
      # 0.08 and 0.01, k_cbf r_max = 2 rad/s (a full stick), B_dot = 0.8 J while active.
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: ../../../graphs/orchards/lido_exp2a.yaml}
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
  signals: [robot.pose, operator.hand, controller.u, controller.u_lambda, controller.u_o, controller.epsilon,
            controller.B, controller.I, controller.J, controller.cbf_active, controller.cbf_cancelling,
            clearance.clearance, rows.clearance, controller.finished]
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
  cbf_cancelling_s: {signal: "controller.cbf_cancelling[0]", reduce: time_nonzero}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
