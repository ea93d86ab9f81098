# Robustness of Exp 2A (graphs/exp2a.yaml: shared control with the CBF, two moving obstacles, the operator model
# forcing Obs2 and Obs3 to the right): the claims of its test (tests/experiments, Exp2a...) as predicates, with
# (a) the operator's reaction delay anywhere in 0.1-1.0 s, (b) the tracker's gains k_x, k_psi +-30 %, (c) every
# obstacle moved up to 0.25 m along and across its aisle (the cones as obstacles.static rows, named as in the
# scene; each moving obstacle's start and its path's line), (d) the seed of the operator's remnant (each run's
# derived seed). Issue 13; results in docs/robustness-exp2a.md.
#   trellis sweep graphs/campaigns/robust_exp2a.yaml --jobs 2 -o /work/results/robust_exp2a
name: robust_exp2a
graph: ../exp2a.yaml
seed: 2113
samples: 100
set:
  obstacles.scene: ""
  obstacles.static: [{x: 27, y: 1.8, r_safe: 0.6}, {x: -1.2, y: 3.8, r_safe: 0.6}, {x: 10, y: 7.7, r_safe: 0.6}]
  obstacles.static_names: "Obs1, Obs2, Obs3"
vary:
  # (a) whole samples of the operator's 100 Hz: 0.10, 0.15, ..., 1.00 s
  operator.reaction_delay: {choice: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75,
                                     0.8, 0.85, 0.9, 0.95, 1.0]}
  # (b) the tracker's gains (0.6 1/s, 1.7 rad/s) +-30 %
  controller/tracker/lyap.k_x: {uniform: [0.42, 0.78]}
  controller/tracker/lyap.k_psi: {uniform: [1.19, 2.21]}
  # (c) Obs1 (27, 1.8) in the far headland turn and Obs2 (-1.2, 3.8) in the near one (along y, across x); Obs3
  # (10, 7.7) in its aisle (along x, across y); each moving obstacle's start (along x) and line (across y).
  obstacles.static[0].x: {uniform: [26.75, 27.25]}
  obstacles.static[0].y: {uniform: [1.55, 2.05]}
  obstacles.static[1].x: {uniform: [-1.45, -0.95]}
  obstacles.static[1].y: {uniform: [3.55, 4.05]}
  obstacles.static[2].x: {uniform: [9.75, 10.25]}
  obstacles.static[2].y: {uniform: [7.45, 7.95]}
  obstacles.paths[0].x: {uniform: [4.75, 5.25]}
  obstacles.paths[0].y: {uniform: [-0.25, 0.25]}
  obstacles.paths[1].y: {relative_to: "obstacles.paths[0].y", offset: 0}
  obstacles.paths[2].x: {uniform: [-10.25, -9.75]}
  obstacles.paths[2].y: {uniform: [2.35, 2.85]}
  obstacles.paths[3].y: {relative_to: "obstacles.paths[2].y", offset: 0}
pass:
  - min_obstacle_clearance >= 0   # never inside a safe circle, automatic and manual avoidances
  - moving1_side == -1            # the CBF's side, left, for moving obstacle 1 ...
  - obs1_side == -1               # ... and Obs1
  - hand_before_70s == 0          # the automatic encounters without a hand on the stick
  - obs2_side == 1                # the operator's: Obs2 on its right
  - obs3_side == 1                # and Obs3 on its right
  - row_crossings == 0            # never across a tree line
  - finished_s > 0                # the serpentine completed
worst: {min_obstacle_clearance: lowest, min_row_clearance: lowest}
worst_count: 5
keep_logs: 1
plots:
  - {histogram: min_obstacle_clearance}
  - {scatter: ["operator.reaction_delay", min_obstacle_clearance], file: scatter_delay_clearance.png}
  - {scatter: ["obstacles.static[1].x", obs2_clearance], file: scatter_obs2_x_clearance.png}
