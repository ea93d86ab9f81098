# The paper's trajectory tracker (Fig. 3, upper half): reference through waypoints, time scaling (42)-(43),
# body-frame error (7), lambda scaling (15)-(20) and the Lyapunov law (6)/(18). No plant, no obstacle avoidance.
#
# Rate: discrete at 100 Hz, the parameter `sample_time` of the pose sampler; every other block inherits it
# (docs/paper.md, "Blocks"). The waypoints are not set here: the including graph gives them, e.g.
#   tracker: {include: subsystems/lyapunov_tracker.yaml,
#             params: {reference: {waypoints: [[0, 0], [30, 0]]}}}        (or reference.file: path/to/waypoints.csv)
# Parameters default to Table III (u_d 0.7 m/s, k_x 0.6 1/s, k_psi 1.7 rad/s, c 0.8) and Fig. 4 (a 2 m, e_max 4 m).
name: lyapunov_tracker
description: Reference, time scaling, body-frame error, lambda scaling and Lyapunov tracking law (Eqs. (4)-(20), (42)-(43)).
params:                        # set by the including graph: params: {c: 0.7}, or --set tracker.c=0.7
  c:
    default: 0.8
    unit: ""
    doc: "the guarantee c of the lambda scaling (19): lambda's c and the Lyapunov law's guarantee_c, always equal"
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
    type: reference.waypoints
    params: {u_d: 0.7}
  error:
    type: control.body_error
  lambda:
    type: control.lambda
    params: {c: $c, enabled: true}
  lyap:
    type: control.lyapunov
    params: {k_x: 0.6, k_psi: 1.7, guarantee_c: $c}
wires:
  - pose_in.y -> error.pose
  - time_scale.h -> reference.h
  - time_scale.epsilon -> reference.rate
  - reference.pose_d -> error.pose_d
  - error.error -> time_scale.error, lambda.error, lyap.error
  - reference.rates -> lyap.rates
  - lambda.lambda -> lyap.lambda
inputs:
  pose: pose_in.u              # robot pose [x, y, psi]
outputs:
  u_lambda: lyap.u             # tracking command [u, r] (u_lambda of Eq. (18))
  pose_sampled: pose_in.y      # the pose as the controller saw it (100 Hz)
  pose_d: reference.pose_d     # [x_d, y_d, psi_d]
  rates: reference.rates       # feed-forward [u_d, r_d] (time-scaled)
  finished: reference.finished
  error: error.error           # [x~_b, y~_b, psi~_b]
  e_xy: error.e_xy             # Eq. (47)
  lambda: lambda.lambda
  V: lambda.V
  lambda_active: lambda.active
  h: time_scale.h
  epsilon: time_scale.epsilon
  time_scale_active: time_scale.active
