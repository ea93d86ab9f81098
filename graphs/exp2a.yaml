# Experiment 2A (Sec. VI-A5, Fig. 12): shared control (39) with the CBF collision avoidance (32), time scaling and
# lambda scaling (c = 0.7), obstacle set orchards/lido_exp2a.yaml: moving obstacle 1 (from (5, 0) at 0.35 m/s
# along +X, same direction as the robot), Obs1 (27, 1.8) in the first far turn, moving obstacle 2 (from (-10, 2.6)
# at 1.0 m/s towards the robot, starting at 38 s), then Obs2 (-1.2, 3.8) and Obs3 (10, 7.7).
# The CBF avoids moving obstacle 1, Obs1 and moving obstacle 2 on its own, to the left (its default side); the
# operator forces the avoidances of Obs2 and Obs3 to the right with the stick's roll (hmi.operator_model), against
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
  base_limiter:                # the robot base's own limits, as on the Husky (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  stick:
    type: hmi.stick
  operator:
    type: hmi.operator_model
    params:
      # Sec. VI-A5: "the operator forced the avoidance of Obs2 and Obs3 to the right" (Fig. 12: the roll to the
      # right, r_joy < 0, against the CBF's left turn, r_m > 0). Side: the robot's, in its direction of travel
      # (right: the obstacle stays on the robot's left). docs/operator-model.md; docs/paper.md, "Exp 2A".
      reaction_delay: 0.25
      remnant: 0.05                  # Levison's remnant; the graph's seed draws it
      intents:
        # Obs2 on its right, inside the near headland turn: the gap between its safe circle and the last tree of
        # the middle line (0, 4.05) is 0.63 m (0.35 m with the cone 0.25 m nearer along and across). Within 3 m of
        # Obs2, drive slowly (0.2 m/s) round the row end, a right turn at 0.3 m round the tree end, until heading
        # along the next aisle. A human sees the gap and drives round the row end, not round the cone (a pass
        # aimed at the cone's tangent would go through the tree end).
        - {do: shortcut, when: near, obstacle: Obs2, within: 3.0, x: 0, y: 4.05, side: right, margin: 0.3,
           speed: 0.2, heading: 0}
        # Then onto the next aisle's centre (y = 5.4, heading +X), and let go.
        - {do: follow, x: 0, y: 5.4, heading: 0, speed: 0.5, duration: 3}
        # Obs3 on its right, 0.4 m to the robot's left in aisle 4 (going -X): once in that aisle (Obs3 is 2.3 m
        # from aisle 3's centre), within 4 m of it, slow to 0.3 m/s and pass it on its right, 0.4 m beyond its
        # safe circle, then back onto the aisle's centre. Slow, because a 1 s reaction delay at 0.3 m/s is 0.3 m
        # of travel.
        - {do: release, when: region, x_min: 0, x_max: 30, y_min: 7.3, y_max: 9.2}
        - {do: pass, when: near, obstacle: Obs3, within: 4.0, side: right, margin: 0.4, speed: 0.3}
        - {do: follow, x: 0, y: 8.1, heading: 3.14159, speed: 0.5, duration: 4}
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
  # Each obstacle's closest approach (clearance, side) for the claims as metrics (graphs/campaigns/robust_exp2a.yaml).
  pass_moving1: {type: monitor.closest_pass, params: {obstacle: Moving1}}
  pass_obs1: {type: monitor.closest_pass, params: {obstacle: Obs1}}
  pass_moving2: {type: monitor.closest_pass, params: {obstacle: Moving2}}
  pass_obs2: {type: monitor.closest_pass, params: {obstacle: Obs2}}
  pass_obs3: {type: monitor.closest_pass, params: {obstacle: Obs3}}
wires:
  - robot.pose -> controller.pose, rows.pose, pass_moving1.pose, pass_obs1.pose, pass_moving2.pose, pass_obs2.pose,
      pass_obs3.pose
  - obstacles.obstacles -> controller.obstacles, clearance.obstacles, pass_moving1.obstacles, pass_obs1.obstacles,
      pass_moving2.obstacles, pass_obs2.obstacles, pass_obs3.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
  - stick.stick -> operator.stick
  - controller.u -> base_limiter.command, limits.u
  - base_limiter.u -> robot.u
  - robot.pose[0:2] -> tracking.position, clearance.position
  - controller.pose_d[0:2] -> tracking.reference
  - controller.cbf_active -> clearance.active
log:
  period: 0.05
  signals: [robot.pose, stick.stick, operator.hand, controller.mapped, controller.u, base_limiter.u,
            controller.u_a,
            controller.u_lambda, controller.u_o, controller.V_h, controller.weights, controller.lambda,
            controller.V, controller.lambda_active, controller.epsilon, controller.time_scale_active,
            controller.pose_d, controller.B, controller.I, controller.J, controller.cbf_active, obstacles.obstacles,
            tracking.e_xy, rows.clearance, rows.crossings, clearance.clearance, clearance.dis2obs, clearance.nearest,
            controller.finished, operator.intent]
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
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
  # The closest approach to each obstacle: clearance to its safe circle [m] and side (+1: passed on its right).
  moving1_clearance: {signal: "pass_moving1.clearance[0]", reduce: last}
  moving1_side: {signal: "pass_moving1.side[0]", reduce: last}
  obs1_clearance: {signal: "pass_obs1.clearance[0]", reduce: last}
  obs1_side: {signal: "pass_obs1.side[0]", reduce: last}
  moving2_clearance: {signal: "pass_moving2.clearance[0]", reduce: last}
  obs2_clearance: {signal: "pass_obs2.clearance[0]", reduce: last}
  obs2_side: {signal: "pass_obs2.side[0]", reduce: last}
  obs3_clearance: {signal: "pass_obs3.clearance[0]", reduce: last}
  obs3_side: {signal: "pass_obs3.side[0]", reduce: last}
  # The hand on the stick before the last automatic encounter (moving obstacle 2, met at about 60 s).
  hand_before_70s: {signal: "operator.hand[0]", reduce: max, until: 70}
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
