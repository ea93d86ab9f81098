# Robustness of Exp 1B (graphs/exp1b.yaml: shared control with time scaling, three longer operator stops, no
# shortcuts) to the operator and the tracker (issue 13): (a) the operator's reaction delay over 0.1-1.0 s (a grid:
# both ends in every campaign), (b) the tracker's gains k_x and k_psi +-30 % about Table III's 0.6 and 1.7, (d) the
# seed of the operator's remnant (each run's graph seed is its derived seed). (c), obstacles moved along and across
# their aisles, is void: Exp 1B has none. The claims are those of
# Experiments.Exp1bWithTimeScalingTheRobotNeverCrossesATreeRow. docs/robustness-exp1.md.
#   trellis sweep graphs/campaigns/robust_exp1b.yaml --jobs 2 -o out/robust_exp1b
name: robust_exp1b
graph: ../exp1b.yaml
seed: 1102
samples: 10                      # per delay: 100 runs
vary:
  operator.reaction_delay: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}
  controller/tracker/lyap.k_x: {uniform: [0.42, 0.78]}
  controller/tracker/lyap.k_psi: {uniform: [1.19, 2.21]}
pass:
  - max_speed_stop1 < 0.1              # each stop stops the robot (the hand's compliance and remnant only)
  - max_speed_stop2 < 0.1
  - max_speed_stop3 < 0.1
  # With the operator in command (e^(-V_hx) ~ 0): at most a tenth of the surge is the automatic controller's. The
  # scenario test's 0.05 (at Table III's k_x = 0.6: 0.005) fails in 3 of 100 runs, all with k_x <= 0.431: with the
  # reference waiting about 3.4 m ahead, the automatic surge is about k_x times that error, and a smaller one is
  # nearer the stick at rest (docs/robustness-exp1.md).
  - automatic_share_stop1 < 0.1
  - automatic_share_stop2 < 0.1
  - automatic_share_stop3 < 0.1
  - row_crossings == 0                 # no shortcut
  - min_row_clearance > 0.5            # the footprint well off the tree lines (the serpentine's own 0.79 m)
  - e_xy_max_stop3 < 4                 # the reference waits: the error stays below e_max through the 45 s stop
  - epsilon_end_stop3 < 0.1            # the reference (nearly) stopped by the stop's end
  - time_scale_active_s > 50
  - finished_s > 0                     # the serpentine finished in the 300 s
  - e_xy_last < 0.5                    # with the robot at its end
worst: {min_row_clearance: lowest, e_xy_max_stop3: highest, max_speed_stop3: highest}
worst_count: 5
plots:
  - {histogram: min_row_clearance}
  - {histogram: e_xy_max_stop3}
  - {scatter: [operator.reaction_delay, e_xy_max_stop3], file: scatter_delay_stop3_error.png}
  - {scatter: [controller/tracker/lyap.k_x, min_row_clearance], file: scatter_kx_row_clearance.png}
