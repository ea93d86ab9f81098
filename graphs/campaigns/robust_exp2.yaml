# Robustness of Exp 2 (graphs/exp2.yaml: shared control without the CBF, the operator model steers round every
# obstacle): the claims of its test (tests/experiments, Exp2...) as predicates, with (a) the operator's reaction
# delay anywhere in 0.1-1.0 s, (b) the tracker's gains k_x, k_psi +-30 %, (c) every obstacle moved up to 0.25 m
# along and across its aisle (the cones as obstacles.static rows, named as in the scene; the moving obstacle's
# start and its path's line), (d) the seed of the operator's remnant (each run's derived seed). Issue 13;
# results in docs/robustness-exp2.md.
#   trellis sweep graphs/campaigns/robust_exp2.yaml --jobs 2 -o /work/results/robust_exp2
name: robust_exp2
graph: ../exp2.yaml
seed: 2013
samples: 100
set:
  obstacles.scene: ""
  obstacles.static: [{x: 10, y: 2.8, r_safe: 0.6}, {x: -1.2, y: 3.8, r_safe: 0.6}, {x: 10, y: 7.7, r_safe: 0.6}]
  obstacles.static_names: "Obs1, Obs2, Obs3"
vary:
  # (a) whole samples of the operator's 100 Hz: 0.10, 0.15, ..., 1.00 s
  operator.reaction_delay: {choice: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75,
                                     0.8, 0.85, 0.9, 0.95, 1.0]}
  # (b) the tracker's gains (0.6 1/s, 1.7 rad/s) +-30 %
  controller/tracker/lyap.k_x: {uniform: [0.42, 0.78]}
  controller/tracker/lyap.k_psi: {uniform: [1.19, 2.21]}
  # (c) Obs1 (10, 2.8) and Obs3 (10, 7.7) in their aisles (along x, across y); Obs2 (-1.2, 3.8) in the near
  # headland turn (along y, across x); the moving obstacle's start (5, 0) along and its line y = 0 across.
  obstacles.static[0].x: {uniform: [9.75, 10.25]}
  obstacles.static[0].y: {uniform: [2.55, 3.05]}
  obstacles.static[1].x: {uniform: [-1.45, -0.95]}
  obstacles.static[1].y: {uniform: [3.55, 4.05]}
  obstacles.static[2].x: {uniform: [9.75, 10.25]}
  obstacles.static[2].y: {uniform: [7.45, 7.95]}
  obstacles.paths[0].x: {uniform: [4.75, 5.25]}
  obstacles.paths[0].y: {uniform: [-0.25, 0.25]}
  obstacles.paths[1].y: {relative_to: "obstacles.paths[0].y", offset: 0}
pass:
  - min_obstacle_clearance >= 0   # never inside a safe circle
  - moving_side == 1              # the moving obstacle overtaken on its right
  - obs1_side == -1               # Obs1 on its left
  - obs2_side == -1               # Obs2 on its left, outside the turn
  - obs3_side == 1                # Obs3 on its right
  - row_crossings == 0            # never across a tree line
  - finished_s > 0                # the serpentine completed
worst: {min_obstacle_clearance: lowest, min_row_clearance: lowest}
worst_count: 5
keep_logs: 1
plots:
  - {histogram: min_obstacle_clearance}
  - {scatter: ["operator.reaction_delay", min_obstacle_clearance], file: scatter_delay_clearance.png}
