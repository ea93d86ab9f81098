# The paper's NMPC baseline (Sec. IV-E, Eqs. (44)-(46), Table II) as a trajectory tracker with the exports of
# lyapunov_tracker.yaml, so that either file can be included in the same place (docs/nmpc.md, "The one-line swap"):
# the same reference (block `reference`, same parameters: waypoints / file / offset / u_d), the same time scaling
# (42)-(43) and body-frame error (7); the tracking command u_lambda comes from control.nmpc instead of the Lyapunov
# law (18). There is no lambda-scaling: the NMPC's input bounds play its part (Sec. VI-A6), so `lambda` is 1 and
# `lambda_active` 0 (control.lambda with enabled: false, which still gives V of Eq. (20) for the same error).
#
# Rate: discrete at 100 Hz like lyapunov_tracker.yaml (the parameter `sample_time` of pose_in); control.nmpc inherits it and shifts its warm
# start by 0.01 s per call. For the paper's 10 Hz call rate give the block a sample time, e.g. in the including
# graph `params: {nmpc.sample_time: 0.1}` or `--set controller/tracker/nmpc.sample_time=0.1`; the output is held
# between calls. The prediction grid T_s is the separate parameter `stage_period` (0.1 s, Table II's T_s).
#
# Inputs: pose [x, y, psi]; obstacles, 5 per slot [x, y, vx, vy, r_safe] (r_safe <= 0: empty slot), constrained by
# (46) with r_safe = 0.6 m; optional: left unconnected (as lyapunov_tracker.yaml has no such input), there are none.
# The waypoints are given by the including graph, as for lyapunov_tracker.yaml:
#   tracker: {include: subsystems/nmpc_tracker.yaml, params: {reference: {waypoints: [[0, 0], [30, 0]]}}}
name: nmpc_tracker
description: Reference, time scaling, body-frame error and the NMPC of Sec. IV-E (Eqs. (44)-(46), Table II).
params:
  sample_time:
    default: 0.01
    unit: s
    kind: sample_time
    doc: "the controller rate (the pose sampler; every other block inherits it), F_c = 100 Hz"
blocks:
  pose_in:
    type: math.zero_order_hold
    sample_time: $sample_time
  time_scale:
    type: reference.time_scale
    params: {a: 2.0, e_max: 4.0, eps_max: 1.25, mode: lead_aware, enabled: true}
  reference:
    type: reference.waypoints_horizon
    params: {u_d: 0.7, horizon: 15, stage_period: 0.1}
  error:
    type: control.body_error
  lambda:                      # no scaling in the NMPC: lambda = 1, V of Eq. (20) kept for the logs
    type: control.lambda
    params: {enabled: false}
  nmpc:
    type: control.nmpc
    params: {horizon: 15, stage_period: 0.1, substeps: 5, w_x: 10, w_y: 5, w_psi: 10, w_u: 1, w_r: 1, w_s: 0.01,
             u_max: 1.0, r_max: 0.5, r_safe: 0.6}
wires:
  - pose_in.y -> error.pose, nmpc.pose
  - time_scale.h -> reference.h
  - time_scale.epsilon -> reference.rate
  - reference.pose_d -> error.pose_d
  - reference.window -> nmpc.window
  - error.error -> time_scale.error, lambda.error
inputs:
  pose: pose_in.u              # robot pose [x, y, psi]
  obstacles: nmpc.obstacles    # [x, y, vx, vy, r_safe] per slot; optional (unconnected: none)
outputs:
  u_lambda: nmpc.u             # tracking command [u, r] (the NMPC's u_0; named as lyapunov_tracker's)
  u_nmpc: nmpc.u               # the same, by its own name
  pose_sampled: pose_in.y      # the pose as the controller saw it (100 Hz)
  pose_d: reference.pose_d     # [x_d, y_d, psi_d]
  rates: reference.rates       # feed-forward [u_d, r_d] (time-scaled)
  finished: reference.finished
  error: error.error           # [x~_b, y~_b, psi~_b]
  e_xy: error.e_xy             # Eq. (47)
  lambda: lambda.lambda        # 1
  V: lambda.V                  # Eq. (20) of the error
  lambda_active: lambda.active # 0
  h: time_scale.h
  epsilon: time_scale.epsilon
  time_scale_active: time_scale.active
  nmpc_status: nmpc.status     # 0 solved, 1 max_iterations, 2 timeout, 3 line search, 4 QP, 5 invalid input
  nmpc_fallback: nmpc.fallback # 0 none, 1 shifted plan, 2 stop
  nmpc_iterations: nmpc.iterations  # [SQP, interior-point]
  nmpc_constraints: nmpc.constraints
  nmpc_plan: nmpc.plan         # predicted [x_k, y_k], k = 0..N
