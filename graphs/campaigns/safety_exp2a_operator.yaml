# Safety campaign, family (b) (issue 14, item 4): Exp 2A's scene (two moving obstacles, three cones) with an
# operator nobody scripted, including one who steers straight at obstacles and tree rows. Four windows of the run
# each hold one random intent of the operator model (docs/operator-model.md): in windows 0 and 2 a slow (pitch
# held), a follow (a random aisle's line, either direction), a pass (a random obstacle, side and margin) or a goto
# (straight at a random obstacle's centre); in windows 1 and 3 a goto aimed at a random point of a random tree row;
# each at a random start, speed (up to a full pitch's 1.5 m/s) and duration. The base graph (safety/exp2a_cbf.yaml:
# the paper's CBF as shipped, with the campaign's monitors) is one of three controllers on the same draws; --graph
# picks the controller (docs/campaigns.md, "Safety campaigns"). The mission is the first 66.5 m of Exp 2A's (past
# Moving1, Obs1, Moving2 and Obs2; not Obs3) in 150 s, for the campaign's cost (safety/exp2a_segment.yaml); the
# operator's windows lie in it (the robot's tree rows under the gotos: y = -1.35 .. 9.45, x in [0, 25]).
#   trellis sweep graphs/campaigns/safety_exp2a_operator.yaml --jobs 2 -o DIR_CBF
#   trellis sweep graphs/campaigns/safety_exp2a_operator.yaml --graph graphs/campaigns/safety/exp2a_filter.yaml -o DIR_FILTER
#   trellis sweep graphs/campaigns/safety_exp2a_operator.yaml --graph graphs/campaigns/safety/exp2a_nmpc.yaml -o DIR_NMPC
# Predicates and their reading as in safety_exp7_field.yaml.
name: safety_exp2a_operator
graph: safety/exp2a_cbf.yaml
params: [safety/exp2a_segment.yaml]   # the first 66.5 m of the mission (all but Obs3) in 150 s: half the cost
seed: 14002
samples: 10000
set:
  # Classic RK4 at 2 ms (five steps per tick), as hmi.stick asks for a firm grip (the axis at its end stop under
  # a full pitch: about 700 1/s), at 0.6 of ERK's cost; the metrics agree with CVODE's to 1e-6 m.
  solver.type: rk4
  solver.substeps: 5
  operator.intents:
    - {do: slow, when: time, at: 10, duration: 5, speed: 0.5, obstacle: Obs1}
    - {do: goto, when: time, at: 40, duration: 5, speed: 0.5, x: 10, y: 1.35}
    - {do: slow, when: time, at: 70, duration: 5, speed: 0.5, obstacle: Obs2}
    - {do: goto, when: time, at: 110, duration: 5, speed: 0.5, x: 10, y: 4.05}
vary:
  # window 0: an intent about the scene, or straight at an obstacle
  operator.intents[0].do: {choice: [slow, follow, pass, goto]}
  operator.intents[0].at: {uniform: [5, 30]}
  operator.intents[0].duration: {uniform: [2, 10]}
  operator.intents[0].speed: {uniform: [0, 1.5]}
  operator.intents[0].side: {choice: [left, right]}
  operator.intents[0].margin: {uniform: [0, 1]}
  operator.intents[0].obstacle: {choice: [Obs1, Obs2, Obs3, Moving1, Moving2]}
  operator.intents[0].y: {choice: [0, 2.7, 5.4, 8.1]}
  operator.intents[0].heading: {choice: [0, 3.14159]}
  # window 1: straight at a point of a tree row
  operator.intents[1].at: {uniform: [35, 60]}
  operator.intents[1].duration: {uniform: [2, 10]}
  operator.intents[1].speed: {uniform: [0, 1.5]}
  operator.intents[1].x: {uniform: [0, 25]}
  operator.intents[1].y: {choice: [-1.35, 1.35, 4.05, 6.75, 9.45]}
  # window 2: an intent about the scene, or straight at an obstacle
  operator.intents[2].do: {choice: [slow, follow, pass, goto]}
  operator.intents[2].at: {uniform: [65, 95]}
  operator.intents[2].duration: {uniform: [2, 10]}
  operator.intents[2].speed: {uniform: [0, 1.5]}
  operator.intents[2].side: {choice: [left, right]}
  operator.intents[2].margin: {uniform: [0, 1]}
  operator.intents[2].obstacle: {choice: [Obs1, Obs2, Obs3, Moving1, Moving2]}
  operator.intents[2].y: {choice: [0, 2.7, 5.4, 8.1]}
  operator.intents[2].heading: {choice: [0, 3.14159]}
  # window 3: straight at a point of a tree row
  operator.intents[3].at: {uniform: [100, 130]}
  operator.intents[3].duration: {uniform: [2, 10]}
  operator.intents[3].speed: {uniform: [0, 1.5]}
  operator.intents[3].x: {uniform: [0, 25]}
  operator.intents[3].y: {choice: [-1.35, 1.35, 4.05, 6.75, 9.45]}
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
  - {scatter: ["operator.intents[1].speed", min_row_clearance], file: scatter_row_goto_speed_clearance.png}
run_timeout: 600
