# A small campaign on Exp 7's scene for the tests of the campaign machinery (not of the controller): 12 runs of
# 12 s, a grid of two gains times six random draws of the CBF's K and the moving obstacle's speed.
name: small_exp7
graph: ../../../graphs/exp7.yaml
set: {clock.duration: 12}
seed: 11
samples: 6
vary:
  controller/tracker/lyap.k_x: {grid: [0.6, 0.9]}
  controller/cbf.K: {uniform: [0.8, 1.2]}
  controller/cbf.turn_side: {choice: [left, right]}
metrics: [max_abs_u, e_xy_rms]
pass: ["min_obstacle_clearance >= 0", "row_crossings == 0"]
worst: {min_obstacle_clearance: lowest}
worst_count: 3
plots: [{histogram: e_xy_rms}, {cdf: max_abs_u}, {scatter: [controller/cbf.K, max_abs_u]}]
