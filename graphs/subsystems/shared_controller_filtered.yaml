# The paper's shared controller (shared_controller.yaml, Fig. 3 without plant, stick and operator) with the safety
# filter after the blend (safety.filter, docs/safety.md): u = filter(blend.u), so that the filter judges the
# operator's command as well as the automatic one. The same inputs, parameters and block names as
# shared_controller.yaml, and every one of its outputs (u is the filtered command; the blend's is u_blend), so a
# graph swaps controllers by changing one include line, as with nmpc_shared_controller.yaml.
#
# The filter's tree rows are given by the including graph (the scene's rows, the robot's map):
#   params: {filter: {tree_rows: [[0, 1.35, 25, 1.35], ...]}}
# Its limits default to the Husky A200's (1 m/s, 2 rad/s, 3 m/s^2, 6 rad/s^2). It runs at the base's period
# (filter_sample_time, 0.1 s: plant.base_limiter's 10 Hz, the Husky's), in phase with the base, so that each
# filtered command is the one the base holds for the period its constraints were built for (docs/safety.md,
# "The base's hold").
#
# Rate: discrete at 100 Hz, the parameter `sample_time` of the three input samplers (tracker/pose_in, obstacles_in,
# stick_in); every other block inherits it (docs/paper.md, "Blocks").
# Inputs: pose [x, y, psi]; obstacles, 5 per obstacle [x, y, vx, vy, r_safe] (r_safe <= 0: empty slot; wire a
# constant [0, 0, 0, 0, 0] when there are none); stick [u_joy, r_joy].
# The waypoints are given by the including graph: params: {tracker/reference.waypoints: [[0, 0], [30, 0]]}.
name: shared_controller_filtered
description: Shared controller of Fig. 3 followed by the safety filter (docs/safety.md).
params:                        # set by the including graph: params: {c: 0.7}, or --set controller.k_jx=1.2
  k_jx:
    default: 1.5
    unit: m/s
    doc: "surge speed of a full pitch deflection, Eqs. (34), (36): the joystick map's and the blend's, always equal"
  k_jpsi:
    default: 2.0
    unit: rad/s
    doc: "yaw rate of a full roll deflection, Eqs. (35), (36): the joystick map's and the blend's, always equal"
  sample_time:
    default: 0.01
    unit: s
    kind: sample_time
    doc: "the controller rate: the three input samplers (tracker/pose_in, obstacles_in, stick_in), F_c = 100 Hz"
  filter_sample_time:
    default: 0.1
    unit: s
    kind: sample_time
    doc: "the safety filter's period: the base's update period (plant.base_limiter, 10 Hz), whose hold its constraints cover"
  c:
    default: 0.8
    unit: ""
    doc: "the guarantee c of the lambda scaling (19) (tracker.c)"
blocks:
  tracker:
    include: lyapunov_tracker.yaml
    params: {c: $c, sample_time: $sample_time}
  obstacles_in:
    type: math.zero_order_hold
    sample_time: $sample_time
  stick_in:
    type: math.zero_order_hold
    sample_time: $sample_time
  cbf:
    type: safety.cbf
    params: {K: 0.08, C: 0.01, k_cbf: 1.0, r_max: 1.0, rate_fraction: 0.5, turn_side: left, enabled: true}
  automatic:                   # Eq. (33): u_a = u_lambda + u_o
    type: math.sum
    params: {signs: "++"}
  map:
    type: shared.joystick_map
    params: {k_jx: $k_jx, k_jpsi: $k_jpsi, clamp: true}
  blend:
    type: shared.blend
    params: {k_s: 50.0, k_jx: $k_jx, k_jpsi: $k_jpsi, human_command: stick_velocity}
  filter:                      # after the blend: the command closest to blend.u that the barriers admit
    type: safety.filter
    sample_time: $filter_sample_time
wires:
  - tracker.pose_sampled -> cbf.pose
  - tracker.u_lambda -> cbf.u_c, automatic.u1
  - obstacles_in.y -> cbf.obstacles
  - cbf.u_o -> automatic.u2
  - automatic.y -> map.u_a, blend.u_a
  - map.mapped -> blend.mapped
  - stick_in.y -> blend.stick
  - blend.u -> filter.u_d
  - tracker.pose_sampled -> filter.pose
  - obstacles_in.y -> filter.obstacles
  - tracker.pose_d[0:2] -> filter.goal  # the slide's side: towards the reference position
inputs:
  pose: tracker.pose
  obstacles: obstacles_in.u
  stick: stick_in.u
outputs:
  u: filter.u                  # the command to the robot [u, r]: the blend's, filtered
  u_blend: blend.u             # Eq. (39), before the filter
  filter_active: filter.active # barrier constraints tight at the command
  filter_backup: filter.backup # 1 while the filter's backup acts
  filter_slack: filter.slack
  filter_min_barrier: filter.min_barrier
  filter_liveness: filter.liveness  # 1 sliding along a barrier, 2 backing away from one, 3 no way past: braking
  mapped: map.mapped           # force-feedback target [u_m, r_m] the stick follows
  u_a: automatic.y             # Eq. (33)
  u_lambda: tracker.u_lambda   # Eq. (18)
  u_o: cbf.u_o                 # Eq. (32)
  u_h: blend.u_h               # Eq. (36)
  V_h: blend.V_h               # [V_hx, V_hpsi], Eqs. (37), (38)
  weights: blend.weights       # [e^{-V_hx}, e^{-V_hpsi}]
  B: cbf.B
  I: cbf.I
  J: cbf.J
  cbf_active: cbf.active
  cbf_cancelling: cbf.cancelling  # D24: the tracker's yaw cancels the CBF's turn while the robot creeps
  clearance: cbf.clearance     # dis2obs of the nearest obstacle, Eq. (48)
  lambda: tracker.lambda
  V: tracker.V
  lambda_active: tracker.lambda_active
  h: tracker.h
  epsilon: tracker.epsilon
  time_scale_active: tracker.time_scale_active
  pose_d: tracker.pose_d
  rates: tracker.rates
  error: tracker.error
  e_xy: tracker.e_xy
  pose_sampled: tracker.pose_sampled
  finished: tracker.finished
