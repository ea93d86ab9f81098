# The shared controller of Fig. 3 with the NMPC of Sec. IV-E as the trajectory tracker (Exp 4, Sec. VI-A6):
# shared_controller.yaml with nmpc_tracker.yaml in place of lyapunov_tracker.yaml, the same inputs and every
# output of shared_controller.yaml (plus the NMPC's status), so a graph swaps controllers by changing one include
# line (docs/nmpc.md, "The one-line swap").
#
# Obstacles go to the NMPC's constraint (46) (r_safe 0.6 m, Table II). The CBF block stays for its outputs
# (B, I, J, clearance: dis2obs of the nearest obstacle, Eq. (48)) but is disabled, u_o = 0: in Exp 4 the
# automatic part is the NMPC alone, u_a = u_nmpc (33 with u_o = 0), blended with the operator by (36)-(41).
# `params: {cbf.enabled: true}` adds the CBF on top of the NMPC (not a configuration of the paper).
#
# Rate: discrete at 100 Hz, the parameter `sample_time` of the three input samplers (tracker/pose_in, obstacles_in,
# stick_in), as in shared_controller.yaml; control.nmpc inherits it (its prediction grid is T_s = 0.1 s; see nmpc_tracker.yaml).
# Inputs: pose [x, y, psi]; obstacles, 5 per obstacle [x, y, vx, vy, r_safe] (r_safe <= 0: empty slot; wire a
# constant [0, 0, 0, 0, 0] when there are none); stick [u_joy, r_joy].
# The waypoints are given by the including graph: params: {tracker/reference.waypoints: [[0, 0], [30, 0]]}.
name: nmpc_shared_controller
description: Shared controller of Fig. 3 with the NMPC (Sec. IV-E) as the automatic tracker (Exp 4).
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
blocks:
  tracker:
    include: nmpc_tracker.yaml
    params: {sample_time: $sample_time}
  obstacles_in:
    type: math.zero_order_hold
    sample_time: $sample_time
  stick_in:
    type: math.zero_order_hold
    sample_time: $sample_time
  cbf:                         # disabled: u_o = 0; kept for B, I, J and the clearance of Eq. (48)
    type: safety.cbf
    params: {K: 0.08, C: 0.01, k_cbf: 1.0, r_max: 1.0, rate_fraction: 0.5, turn_side: left, enabled: false}
  automatic:                   # Eq. (33) with u_o = 0: u_a = u_nmpc
    type: math.sum
    params: {signs: "++"}
  map:
    type: shared.joystick_map
    params: {k_jx: $k_jx, k_jpsi: $k_jpsi, clamp: true}
  blend:
    type: shared.blend
    params: {k_s: 50.0, k_jx: $k_jx, k_jpsi: $k_jpsi, human_command: stick_velocity}
wires:
  - tracker.pose_sampled -> cbf.pose
  - tracker.u_lambda -> cbf.u_c, automatic.u1
  - obstacles_in.y -> cbf.obstacles, tracker.obstacles
  - cbf.u_o -> automatic.u2
  - automatic.y -> map.u_a, blend.u_a
  - map.mapped -> blend.mapped
  - stick_in.y -> blend.stick
inputs:
  pose: tracker.pose
  obstacles: obstacles_in.u
  stick: stick_in.u
outputs:
  u: blend.u                   # the command to the robot [u, r], Eq. (39)
  mapped: map.mapped           # force-feedback target [u_m, r_m] the stick follows
  u_a: automatic.y             # Eq. (33): the NMPC's command (u_o = 0)
  u_lambda: tracker.u_lambda   # the NMPC's command, under the Lyapunov tracker's name
  u_nmpc: tracker.u_nmpc
  u_o: cbf.u_o                 # 0 (CBF disabled)
  u_h: blend.u_h               # Eq. (36)
  V_h: blend.V_h               # [V_hx, V_hpsi], Eqs. (37), (38)
  weights: blend.weights       # [e^{-V_hx}, e^{-V_hpsi}]
  B: cbf.B
  I: cbf.I
  J: cbf.J
  cbf_active: cbf.active       # 0 (disabled)
  clearance: cbf.clearance     # dis2obs of the nearest obstacle, Eq. (48)
  lambda: tracker.lambda       # 1 (no lambda-scaling in the NMPC)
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
  nmpc_status: tracker.nmpc_status
  nmpc_fallback: tracker.nmpc_fallback
  nmpc_iterations: tracker.nmpc_iterations
  nmpc_constraints: tracker.nmpc_constraints
  nmpc_plan: tracker.nmpc_plan
