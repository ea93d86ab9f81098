# Experiment 1B (Sec. VI-A3, Fig. 10): Experiment 1A with the reference time scaling (42)-(43). The operator stops the
# robot for 25 s from t = 25 s, 15 s from 85 s and 45 s from 170 s; the reference waits for the stopped robot
# (epsilon -> 0 as the error approaches e_max = 4 m), and after each release the robot resumes along the path
# without shortcuts (no tree-row crossing).
# Fig. 3 closed: robot (plant.unicycle) <- controller (subsystems/shared_controller.yaml) <- stick (hmi.stick)
# <- operator (hmi.operator_model: a human who reacts with a delay, a lag and a remnant); no obstacles (an empty
# slot), CBF off (Table I: no obstacle avoidance), lambda scaling on with the simulation's c = 0.7, time scaling on
# (Fig. 4: a = 2 m, e_max = 4 m).
# Robust over reaction delays 0.1-1.0 s, tracker gains +-30 % and the remnant's seed:
# graphs/campaigns/robust_exp1b.yaml, docs/robustness-exp1.md.
#   trellis run graphs/exp1b.yaml -o out/exp1b
name: exp1b
description: Exp 1B - shared control with time scaling; three longer operator stops; no shortcuts.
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
      reaction_delay: 0.25     # McRuer's effective delay for a remote station (docs/operator-model.md)
      remnant: 0.02            # a small unsteady hand while it holds the stick (Levison); the graph's seed draws it
      # As in Exp 1A the paper gives the stops by the clock (the operator reacts to it with the reaction delay) and
      # their durations; between them the hand is off the stick. With time scaling the reference waits for the
      # robot wherever it stopped.
      intents:
        # "As in the previous experiment we stopped the UGV, but first for 25s between t = 25 s and t = 50 s"
        - {do: stop, when: time, at: 25, duration: 25}
        # "then again for 15s between t = 85 s and t = 100 s"
        - {do: stop, when: time, at: 85, duration: 15}
        # "and finally for 45s between t = 170 s and t = 215 s"
        - {do: stop, when: time, at: 170, duration: 45}
  obstacles:
    type: world.obstacles
    params: {capacity: 1}      # no obstacles in Exp 1B: one empty slot
  controller:
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      c: 0.7                         # tracker/lambda.c and tracker/lyap.guarantee_c
      cbf.enabled: false
  tracking:
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: orchards/lido_rows.yaml}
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
  - robot.pose -> operator.pose
  - stick.stick -> operator.stick
  - controller.u -> base_limiter.command, limits.u
  - base_limiter.u -> robot.u
  - robot.pose[0:2] -> tracking.position, clearance.position
  - controller.pose_d[0:2] -> tracking.reference
  - controller.cbf_active -> clearance.active
log:
  period: 0.05
  signals: [robot.pose, stick.stick, operator.hand, operator.intent, controller.mapped, controller.u, base_limiter.u,
            controller.u_a,
            controller.u_lambda, controller.V_h, controller.weights, controller.lambda, controller.V,
            controller.lambda_active, controller.epsilon, controller.time_scale_active, controller.pose_d,
            controller.finished, tracking.e_xy, rows.clearance, rows.crossings]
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
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}   # +inf: no obstacles
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
  time_scale_active_s: {signal: "controller.time_scale_active[0]", reduce: time_nonzero}
  lambda_active_s: {signal: "controller.lambda_active[0]", reduce: time_nonzero}
  lambda_max: {signal: "controller.lambda[0]", reduce: max}
  max_abs_u_a: {signal: "controller.u_a[0]", reduce: max_abs}
  # The robot during the stops and the error they leave. A stop's hand acts a reaction delay (at most 1 s in the
  # robustness campaign) after the paper's time: the speed windows start 1 s + 3 s to settle after it and end before
  # the earliest release; the error windows reach the latest release (1 s + the 0.2 s grip).
  max_speed_stop1: {signal: "controller.u[0]", reduce: max_abs, from: 29, until: 49.7}
  max_speed_stop2: {signal: "controller.u[0]", reduce: max_abs, from: 89, until: 99.7}
  max_speed_stop3: {signal: "controller.u[0]", reduce: max_abs, from: 174, until: 214.7}
  automatic_share_stop1: {signal: "controller.weights[0]", reduce: max, from: 29, until: 49.7}   # e^(-V_hx)
  automatic_share_stop2: {signal: "controller.weights[0]", reduce: max, from: 89, until: 99.7}
  automatic_share_stop3: {signal: "controller.weights[0]", reduce: max, from: 174, until: 214.7}
  e_xy_max_stop1: {signal: "tracking.e_xy[0]", reduce: max, from: 25, until: 51.2}
  e_xy_max_stop3: {signal: "tracking.e_xy[0]", reduce: max, from: 170, until: 216.2}
  # the reference has (nearly) stopped for the robot by the end of the 45 s stop
  epsilon_end_stop3: {signal: "controller.epsilon[0]", reduce: max, from: 214, until: 214}
  # the robot at the serpentine's end when the run ends: its distance to the finished reference
  e_xy_last: {signal: "tracking.e_xy[0]", reduce: last}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp1b.png
    title: "Experiment 1B: shared control with time scaling, operator stops for 25 s at 25 s, 15 s at 85 s, 45 s at 170 s"
    panels:
      - title: a) Reference and actual trajectories
        xy: true
        background: orchards/lido_rows.yaml
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
      - title: "b) e^(−V_h) and the stick errors"
        series:
          - {y: "controller.weights[0]", label: "e^(−V_hx)"}
          - {y: "controller.weights[1]", label: "e^(−V_hψ)", style: dashed}
        bands:
          - {signal: "operator.hand[0]", label: operator holds the stick}
      - title: c) Mapped surge speed u_m and joystick pitch u_joy
        series:
          - {y: "controller.mapped[0]", label: u_m}
          - {y: "stick.stick[0]", label: u_joy, style: dashed}
      - title: d) Mapped yaw rate r_m and joystick roll r_joy
        series:
          - {y: "controller.mapped[1]", label: r_m}
          - {y: "stick.stick[1]", label: r_joy, style: dashed}
  - file: exp1b_commands.png
    title: "Experiment 1B: commands, λ and the position error"
    panels:
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u}
          - {y: "controller.u_lambda[0]", label: u_λ, style: dashed}
        bands:
          - {signal: "controller.lambda_active[0]", label: λ-scaling active}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r}
          - {y: "controller.u_lambda[1]", label: r_λ, style: dashed}
      - title: λ and V
        series:
          - {y: "controller.lambda[0]", label: λ}
          - {y: "controller.V[0]", label: V, style: dashed}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Position error (47) and footprint clearance to the tree lines
        ylabel: "[m]"
        series:
          - {y: "tracking.e_xy[0]", label: e_xy}
          - {y: "rows.clearance[0]", label: row clearance, style: dashed}
