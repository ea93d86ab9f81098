# Exp 8 (graphs/exp8.yaml: full shared control on the field scene read in NED) over issue 13's variations, drawn
# jointly per run: (a) the operator's reaction delay 0.1-1.0 s (a grid, 10 runs each), (b) the tracker's k_x and
# k_psi +-30 % of Table III (0.6, 1.7), (c) every obstacle up to 0.25 m along and across its aisle (the cones as
# obstacles.static rows named as in the scene; the moving obstacle's start and line), (d) the operator's remnant
# seed (the graph's seed; the campaign gives the operator a remnant of 0.02, the shipped graph has none). The
# operator sees where Obs2 is: its turn round Obs2 (intent 1) is centred on the moved cone. The claims of the
# scenario test Exp8FieldSharedControl... are the predicates: the avoidance sides (monitor.closest_pass), the
# clearances, no tree line crossed, and the stop, read while the operator's stop intent is active (the metrics'
# `while:` gate), wherever the robot's timing puts it. Results: docs/robustness-exp8.md.
#   trellis sweep graphs/campaigns/robust_exp8.yaml --jobs 2
name: robust_exp8
graph: exp8_passes.yaml      # exp8.yaml with the per-obstacle closest approach
seed: 8008
samples: 10
set:
  operator.remnant: 0.02
  obstacles.scene: ""
  obstacles.static: [{x: 10, y: -2.8, r_safe: 0.6}, {x: -1.2, y: -3.8, r_safe: 0.6}, {x: 10, y: -7.7, r_safe: 0.6}]
  obstacles.static_names: "Obs1, Obs2, Obs3"
vary:
  operator.reaction_delay: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}
  controller/tracker/lyap.k_x: {uniform: [0.42, 0.78]}
  controller/tracker/lyap.k_psi: {uniform: [1.19, 2.21]}
  obstacles.static[0].x: {uniform: [9.75, 10.25]}
  obstacles.static[0].y: {uniform: [-3.05, -2.55]}
  obstacles.static[1].x: {uniform: [-1.45, -0.95]}
  obstacles.static[1].y: {uniform: [-4.05, -3.55]}
  obstacles.static[2].x: {uniform: [9.75, 10.25]}
  obstacles.static[2].y: {uniform: [-7.95, -7.45]}
  operator.intents[1].x: {relative_to: "obstacles.static[1].x", offset: 0}
  operator.intents[1].y: {relative_to: "obstacles.static[1].y", offset: 0}
  obstacles.paths[0].x: {uniform: [4.75, 5.25]}
  obstacles.paths[0].y: {uniform: [-0.25, 0.25]}
  obstacles.paths[1].y: {relative_to: "obstacles.paths[0].y", offset: 0}
pass:
  - min_obstacle_clearance >= 0   # no safe circle entered, at any base tick
  - row_crossings == 0            # no tree line crossed
  - moving_side == -1             # the moving obstacle, Obs1 and Obs3 on their left (the CBF's left turn) ...
  - obs1_side == -1
  - obs3_side == -1
  - obs2_side == 1                # ... Obs2 on its right, the operator's pass outside the near turn
  - stop_started_at < 100.05      # the operator's stop starts at 100 s ...
  - stop_s > 14.9                 # ... and lasts its 15 s
  - max_speed_stop < 0.1          # the stop stops the robot (while the stop intent is active, from 3 s on)
  - max_u_a_stop > 1              # "the surge control increases to u > 1 m/s" while stopped
  - e_xy_max_stop > 2             # the error exceeds the 2 m threshold during the stop ...
  - e_xy_max_stop < 4             # ... and stays below e_max
  - finished_s > 0                # the serpentine is completed
worst: {min_obstacle_clearance: lowest, max_speed_stop: highest}
worst_count: 5
plots:
  - {histogram: min_obstacle_clearance}
  - {scatter: [operator.reaction_delay, max_speed_stop], file: scatter_delay_stop_speed.png}
  - {scatter: [operator.reaction_delay, min_obstacle_clearance], file: scatter_delay_clearance.png}
