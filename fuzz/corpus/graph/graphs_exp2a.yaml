# Experiment 2A (Sec. VI-A5, Fig. 12): shared control (39) with the CBF collision avoidance (32), time scaling and
# lambda scaling (c = 0.7), obstacle set orchards/lido_exp2a.yaml: moving obstacle 1 (from (5, 0) at 0.35 m/s
# along +X, same direction as the robot), Obs1 (27, 1.8) in the first far turn, moving obstacle 2 (from (-10, 2.6)
# at 1.0 m/s towards the robot, starting at 38 s), then Obs2 (-1.2, 3.8) and Obs3 (10, 7.7).
# The CBF avoids moving obstacle 1, Obs1 and moving obstacle 2 on its own, to the left (its default side); the
# operator forces the avoidances of Obs2 and Obs3 to the right with the stick's roll (scripted below), against
# the CBF's left turn (r_joy < 0 while r_m > 0, as in Fig. 12).
# This is the README's main simulation (scripts/main.sh runs it by default).
#   trellis run graphs/exp2a.yaml -o out/exp2a
name: exp2a
description: Exp 2A - shared control with CBF; two moving obstacles; the operator forces two avoidances to the right.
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
        - {t_start: 77.0, t_end: 85.24, pitch: 0.12, roll: 0.0, grip: 1}
        - {t_start: 85.24, t_end: 87.37, pitch: 0.0, roll: -0.4, grip: 1}
        - {t_start: 87.37, t_end: 87.47, pitch: 0.12, roll: 0.094, grip: 1}
        - {t_start: 87.47, t_end: 89.85, pitch: 0.0, roll: 0.4, grip: 1}
        - {t_start: 89.85, t_end: 94.49, pitch: 0.12, roll: 0.084, grip: 1}
        - {t_start: 94.49, t_end: 101.73, pitch: 0.12, roll: -0.163, grip: 1}
        # Obs3 (10, 7.7), 0.4 m to the robot's left in the fourth aisle, passed on its right (towards y = 9.45):
        # roll right, roll back, hold a slight right roll while passing, at about 0.6 m/s (pitch 0.42).
        - {t_start: 166.62, t_end: 168.52, pitch: 0.42, roll: -0.2, grip: 1}
        - {t_start: 168.52, t_end: 169.45, pitch: 0.42, roll: 0.247, grip: 1}
        - {t_start: 169.45, t_end: 171.53, pitch: 0.42, roll: -0.061, grip: 1}
  obstacles:                   # slots 0-2: Obs1, Obs2, Obs3 (the scene's static cones); 3: Moving1; 4: Moving2
    type: world.obstacles
    params:
      scene: orchards/lido_exp2a.yaml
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
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      c: 0.7                         # tracker/lambda.c and tracker/lyap.guarantee_c
      # CBF tuned for the 2.7 m aisles (docs/paper.md, "Experiments", X2): K = 1 1/s, C = 0.2 instead of Table III's
      # 0.08 and 0.01, k_cbf r_max = 2 rad/s (a full stick), B_dot = 0.8 J while active.
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_exp2a.yaml}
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
  - file: exp2a.png
    title: "Experiment 2A: shared control with CBF, two moving obstacles; Obs2 and Obs3 to the right by hand"
    panels:
      - title: a) Reference and actual trajectories with obstacles
        xy: true
        background: orchards/lido_exp2a.yaml
        obstacles: obstacles.obstacles   # each record by its name: Obs1..Obs3, Moving1, Moving2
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
  - file: exp2a_commands.png
    title: "Experiment 2A: commands, λ, time scaling, CBF and clearances"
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
