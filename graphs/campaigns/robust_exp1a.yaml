# Robustness of Exp 1A (graphs/exp1a.yaml: shared control without time scaling, three operator stops, shortcuts
# through the tree rows) to the operator and the tracker (issue 13): (a) the operator's reaction delay over
# 0.1-1.0 s (a grid: both ends in every campaign), (b) the tracker's gains k_x and k_psi +-30 % about Table III's
# 0.6 and 1.7, (d) the seed of the operator's remnant (each run's graph seed is its derived seed). (c), obstacles
# moved along and across their aisles, is void: Exp 1A has none. The claims are those of
# Experiments.Exp1aOperatorStopsAndTheRobotShortcutsThroughATreeRowAfterARelease. docs/robustness-exp1.md.
#   trellis sweep graphs/campaigns/robust_exp1a.yaml --jobs 2 -o out/robust_exp1a
name: robust_exp1a
graph: ../exp1a.yaml
seed: 1101
samples: 10                      # per delay: 100 runs
vary:
  operator.reaction_delay: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}
  controller/tracker/lyap.k_x: {uniform: [0.42, 0.78]}
  controller/tracker/lyap.k_psi: {uniform: [1.19, 2.21]}
pass:
  - max_speed_stop1 < 0.1              # each stop stops the robot (the hand's compliance and remnant only)
  - max_speed_stop2 < 0.1
  - max_speed_stop3 < 0.1
  - automatic_share_stop1 < 0.05       # with the operator in command (e^(-V_hx) ~ 0)
  - automatic_share_stop2 < 0.05
  - automatic_share_stop3 < 0.05
  - time_scale_active_s == 0           # the reference keeps evolving
  - e_xy_at_release1 > 5               # and runs away during the first stop
  - row_crossings > 0                  # the automatic controller's shortcut through a tree row
  - row_crossings_before_release1 == 0 # after a release, not before
worst: {max_speed_stop1: highest, e_xy_at_release1: lowest, row_crossings: lowest}
worst_count: 5
plots:
  - {histogram: row_crossings}
  - {histogram: max_speed_stop3}
  - {scatter: [operator.reaction_delay, e_xy_at_release1], file: scatter_delay_release_error.png}
  - {scatter: [controller/tracker/lyap.k_x, min_row_clearance], file: scatter_kx_row_clearance.png}
