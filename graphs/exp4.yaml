# Experiment 4 (Sec. VI-A6, Fig. 14): the shared control (39) with the NMPC of Sec. IV-E as the trajectory tracker,
# under the conditions of Experiment 2: exp2.yaml with its `controller` replaced by
# subsystems/nmpc_shared_controller.yaml (the one-line swap of docs/nmpc.md; the replaced instance keeps its wires,
# and its parameters are given again below). Same orchard, obstacles (the moving one first, then Obs1, Obs2, Obs3),
# reference, time scaling, stick and scripted operator as exp2.yaml. The NMPC constrains every obstacle within
# reach by (46) (r_safe 0.6 m, Table II) and the operator steers around them as in Exp 2; the CBF is off, as in
# Exp 2 (nmpc_shared_controller.yaml keeps it disabled), so u_a is the NMPC's command.
# The NMPC's wall-clock budget is not enforced (a simulation gives the same signals.csv on a loaded machine); its
# solve times are measured all the same (metrics.json: solve_time_us_*, nmpc_*). A deployment built on this file
# sets controller/tracker/nmpc.enforce_time_budget: true.
# Exp 2's figures are removed: exp4.png and exp4_nmpc.png take their place.
#   trellis run graphs/exp4.yaml -o out/exp4
base: exp2.yaml
remove: [{plot: exp2.png}, {plot: exp2_commands.png}]
name: exp4
description: Exp 4 - shared control with the NMPC (Sec. IV-E) as the tracker; the operator steers around the obstacles.
blocks:
  controller:
    include: subsystems/nmpc_shared_controller.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      tracker/nmpc.enforce_time_budget: false
      # the base's 0.1 s hold and its rate limits in the NMPC's model (docs/nmpc.md, 2: "The robot base")
      tracker/nmpc.base_hold: true
      tracker/nmpc.max_du: 3.0
      tracker/nmpc.max_dr: 6.0
      # exp2.yaml's CBF parameters, for the logged B, I, J; disabled as there.
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left, enabled: false}
log:
  signals: [controller.u_nmpc, controller.nmpc_status, controller.nmpc_fallback, controller.nmpc_iterations,
            controller.nmpc_constraints]
metrics:
  max_abs_u_nmpc: {signal: "controller.u_nmpc[0]", reduce: max_abs}
  max_abs_r_nmpc: {signal: "controller.u_nmpc[1]", reduce: max_abs}
  nmpc_status_max: {signal: "controller.nmpc_status[0]", reduce: max}
  nmpc_fallback_s: {signal: "controller.nmpc_fallback[0]", reduce: time_nonzero}
  nmpc_constrained_s: {signal: "controller.nmpc_constraints[0]", reduce: time_nonzero}
plots:
  - file: exp4.png
    title: "Experiment 4: shared control with the NMPC as the tracker; the operator steers around the obstacles"
    panels:
      - title: a) Reference and actual trajectories and obstacles
        xy: true
        background: orchards/lido.yaml
        xlabel: x [m]
        ylabel: y [m]
        height: 1.6
        series:
          - {x: "controller.pose_d[0]", y: "controller.pose_d[1]", label: reference, style: dashed}
          - {x: "robot.pose[0]", y: "robot.pose[1]", label: robot}
          - {x: "obstacles.obstacles[Moving].x", y: "obstacles.obstacles[Moving].y", label: moving obstacle, style: dotted}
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
          - {signal: "controller.nmpc_constraints[0]", label: obstacle constraints in the NMPC}
  - file: exp4_nmpc.png
    title: "Experiment 4: the NMPC's commands, the blend, clearances and solver iterations"
    panels:
      - title: Surge speed
        ylabel: "[m/s]"
        series:
          - {y: "controller.u[0]", label: u (blend)}
          - {y: "controller.u_nmpc[0]", label: u (NMPC), style: dashed}
      - title: Yaw rate
        ylabel: "[rad/s]"
        series:
          - {y: "controller.u[1]", label: r (blend)}
          - {y: "controller.u_nmpc[1]", label: r (NMPC), style: dashed}
        bands:
          - {signal: "controller.nmpc_constraints[0]", label: obstacle constraints in the NMPC}
      - title: ε (time scaling)
        series:
          - {y: "controller.epsilon[0]", label: ε}
        bands:
          - {signal: "controller.time_scale_active[0]", label: time scaling active}
      - title: Clearance to the nearest safe circle and to the tree lines
        ylabel: "[m]"
        series:
          - {y: "clearance.clearance[0]", label: "obstacle clearance"}
          - {y: "rows.clearance[0]", label: "row clearance", style: dotted}
      - title: NMPC per call
        xlabel: t [s]
        series:
          - {y: "controller.nmpc_iterations[0]", label: SQP iterations}
          - {y: "controller.nmpc_constraints[0]", label: obstacle rows, style: dotted}
