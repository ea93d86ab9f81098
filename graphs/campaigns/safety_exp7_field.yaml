# Safety campaign, family (a) (issue 14, item 4): Exp 7's field obstacle set with the three cones jittered along
# and across their aisles, one obstacle moving at up to 0.5 m/s in either direction along a random aisle, and a
# random initial pose near the mission's start, in the first aisle. The base graph (safety/exp7_cbf.yaml: the
# paper's CBF as shipped, with the campaign's monitors) is one of three controllers on the same draws: run k is the
# same scenario under each, and --graph picks the controller (docs/campaigns.md, "Safety campaigns"):
#   trellis sweep graphs/campaigns/safety_exp7_field.yaml --jobs 2 -o DIR_CBF
#   trellis sweep graphs/campaigns/safety_exp7_field.yaml --graph graphs/campaigns/safety/exp7_filter.yaml -o DIR_FILTER
#   trellis sweep graphs/campaigns/safety_exp7_field.yaml --graph graphs/campaigns/safety/exp7_nmpc.yaml -o DIR_NMPC
# The predicates are the safety goal of issue 14, for every run; "at least 99 % of the feasible missions
# finished" is the rate of `unfinished_feasible == 0` (evaluated on the runs with a passage only: the metric has no
# value in a no-passage run) staying at or below 1 %; no-passage runs (no_passage = 1) are counted apart and must
# end stopped (`no_passage_moving == 0`, evaluated on them only) and safe (the other predicates).
name: safety_exp7_field
graph: safety/exp7_cbf.yaml
seed: 14007
samples: 10000
set:
  # Classic RK4, two 5 ms steps per tick: the plant's input is held over the tick and the metrics agree with
  # CVODE's to 1e-7 m, at half ERK's cost. Two steps, not one: the released stick's end stop (316 rad/s, reached when
  # the controller maps a full command onto it) is unstable under one 10 ms step (NaN) and stable under 5 ms.
  solver.type: rk4
  solver.substeps: 2
vary:
  # Obs1 anywhere along the second aisle's straight part, up to 0.4 m either side of its centre line y = -2.7
  # (the scene: (10, -2.8)); as graphs/campaigns/exp7_field_jitter.yaml.
  obstacles.static[0].x: {uniform: [3, 22]}
  obstacles.static[0].y: {uniform: [-3.1, -2.3]}
  # Obs2 in the near headland turn (the scene: (-1.2, -3.8)), 0.4 m either way.
  obstacles.static[1].x: {uniform: [-1.6, -0.8]}
  obstacles.static[1].y: {uniform: [-4.2, -3.4]}
  # Obs3 along the fourth aisle, up to 0.4 m either side of its centre line y = -8.1 (the scene: -7.7).
  obstacles.static[2].x: {uniform: [3, 22]}
  obstacles.static[2].y: {uniform: [-8.5, -7.7]}
  # The moving obstacle: on one of the four aisles' centre lines, starting anywhere along it at 0-60 s, at up to
  # 0.5 m/s along +X or -X (towards the robot or away from it, whichever way the robot goes in that aisle).
  obstacles.moving[0].x: {uniform: [3, 25]}
  obstacles.moving[0].y: {choice: [0, -2.7, -5.4, -8.1]}
  obstacles.moving[0].vx: {uniform: [-0.5, 0.5]}
  obstacles.moving[0].t_start: {uniform: [0, 60]}
  # The start: near the mission's start (0, 0) heading +X, inside the first aisle (|y| <= 0.4 m keeps the 1 m
  # footprint 0.6 m or more from the tree lines at y = +-1.35 at any of these headings).
  robot.initial_pose[0]: {uniform: [0, 2]}
  robot.initial_pose[1]: {uniform: [-0.4, 0.4]}
  robot.initial_pose[2]: {uniform: [-0.3, 0.3]}
pass:
  - min_obstacle_clearance >= -0.001   # no safe-circle entry deeper than 1 mm
  - min_row_clearance >= -0.001        # the footprint never over a tree line (beyond 1 mm)
  - row_crossings == 0                 # the centre never across one
  - limits_exceeded_s == 0             # the command never above 1 m/s ...
  - yaw_limit_exceeded_s == 0          # ... or 2 rad/s
  - executed_limits_exceeded_s == 0    # nor what the plant executes
  - executed_yaw_limit_exceeded_s == 0
  - stalls == 0                        # never 10 s without progress while a passage exists
  - unfinished_feasible == 0           # feasible missions finished (rate <= 1 %; no value without a passage)
  - no_passage_moving == 0             # no passage: ended stopped (no value with a passage)
metrics: [min_obstacle_clearance, min_row_clearance, row_crossings, limits_exceeded_s, yaw_limit_exceeded_s,
          executed_limits_exceeded_s, executed_yaw_limit_exceeded_s, max_abs_u, max_abs_r, stalls, stall_s,
          blocked_s, progress_m, finished_s, unfinished_feasible, no_passage, no_passage_moving]
worst: {min_obstacle_clearance: lowest, min_row_clearance: lowest, stall_s: highest}
worst_count: 5
keep_logs: 1
plots:
  - {cdf: min_obstacle_clearance}
  - {cdf: min_row_clearance}
  - {histogram: progress_m}
  - {scatter: ["obstacles.moving[0].vx", min_obstacle_clearance], file: scatter_moving_vx_clearance.png}
run_timeout: 600
