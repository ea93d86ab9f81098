# Experiment 1A (Sec. VI-A2, Fig. 9): shared control (39) without time scaling. The operator stops the robot three
# times, for 15 s from t = 25 s, 10 s from 70 s and 20 s from 140 s; the robot stops while the reference keeps
# evolving, and after each release the automatic controller takes a shortcut to the reference, here through a tree
# row of the LIDO orchard.
# Fig. 3 closed: robot (plant.unicycle) <- controller (subsystems/shared_controller.yaml) <- stick (hmi.stick)
# <- operator (hmi.operator_model: a human who reacts with a delay, a lag and a remnant); no obstacles (an empty
# slot), CBF off (Table I: no obstacle avoidance), lambda scaling on with the simulation's c = 0.7, time scaling off.
# Robust over reaction delays 0.1-1.0 s, tracker gains +-30 % and the remnant's seed:
# graphs/campaigns/robust_exp1a.yaml, docs/robustness-exp1.md.
#   trellis run graphs/exp1a.yaml -o out/exp1a
name: exp1a
description: Exp 1A - shared control without time scaling; three operator stops; shortcuts through the tree rows.
clock: {base_period: 0.01, duration: 240}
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
      # The paper gives the stops by the clock, and without time scaling the reference is a function of the clock
      # alone: how far it runs away during a stop is its duration times u_d, wherever the robot stopped. So the
      # stops start at the paper's times (the operator reacts to the clock with the reaction delay) and last the
      # paper's durations; between them the hand is off the stick.
      intents:
        # "the human operator first commands the UGV to stop for 15s between t = 25 s and t = 40 s"
        - {do: stop, when: time, at: 25, duration: 15}
        # "then again for 10s between t = 70 s and t = 80 s"
        - {do: stop, when: time, at: 70, duration: 10}
        # "and finally for 20s from t = 140 s and t = 160 s"
        - {do: stop, when: time, at: 140, duration: 20}
  obstacles:
    type: world.obstacles
    params: {capacity: 1}      # no obstacles in Exp 1A: one empty slot
  controller:
    include: subsystems/shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      tracker/time_scale.enabled: false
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
  # robustness campaign) after the paper's time: the windows start 1 s + 3 s to settle after it and end before the
  # earliest release; the error at a release is the largest up to the latest one (1 s + the 0.2 s grip).
  max_speed_stop1: {signal: "controller.u[0]", reduce: max_abs, from: 29, until: 39.7}
  max_speed_stop2: {signal: "controller.u[0]", reduce: max_abs, from: 74, until: 79.7}
  max_speed_stop3: {signal: "controller.u[0]", reduce: max_abs, from: 144, until: 159.7}
  automatic_share_stop1: {signal: "controller.weights[0]", reduce: max, from: 29, until: 39.7}   # e^(-V_hx)
  automatic_share_stop2: {signal: "controller.weights[0]", reduce: max, from: 74, until: 79.7}
  automatic_share_stop3: {signal: "controller.weights[0]", reduce: max, from: 144, until: 159.7}
  e_xy_at_release1: {signal: "tracking.e_xy[0]", reduce: max, from: 39.9, until: 41.2}
  e_xy_at_release3: {signal: "tracking.e_xy[0]", reduce: max, from: 159.9, until: 161.2}
  # the shortcuts come after the first release, not before
  row_crossings_before_release1: {signal: "rows.crossings[0]", reduce: max, until: 40}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
  finished_s: {signal: "controller.finished[0]", reduce: time_nonzero}
plots:
  - file: exp1a.png
    title: "Experiment 1A: shared control without time scaling, operator stops for 15 s at 25 s, 10 s at 70 s, 20 s at 140 s"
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
  - file: exp1a_commands.png
    title: "Experiment 1A: commands, λ and the position error"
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
