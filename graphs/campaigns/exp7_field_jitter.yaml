# Campaign (a): Exp 7's field obstacle set (graphs/exp7.yaml: CBF, no operator, GNSS/IMU models, disturbance;
# orchards/lido_field.yaml, the printed coordinates read in NED and converted by y -> -y)
# with the three cones moved along and across their aisles and the moving obstacle's start and speed drawn per
# run. The cones become parameters (obstacles.static, named as in the scene) so that they can be moved; with
# every value at its nominal one the run is exp7's, bit for bit (checked in tests/sweep). Results and reading:
# docs/campaigns.md.
#   trellis sweep graphs/campaigns/exp7_field_jitter.yaml
name: exp7_field_jitter
graph: ../exp7.yaml
seed: 7007
samples: 200
set:
  obstacles.scene: ""
  obstacles.static: [{x: 10, y: -2.8, r_safe: 0.6}, {x: -1.2, y: -3.8, r_safe: 0.6}, {x: 10, y: -7.7, r_safe: 0.6}]
  obstacles.static_names: "Obs1, Obs2, Obs3"
vary:
  # Obs1 anywhere along the second aisle's straight part (the scene: x = 10), up to 0.4 m either side of its
  # centre line y = -2.7 (the scene: 0.1 m off it).
  obstacles.static[0].x: {uniform: [3, 22]}
  obstacles.static[0].y: {uniform: [-3.1, -2.3]}
  # Obs2 in the near headland turn (the scene: (-1.2, -3.8)), 0.4 m either way.
  obstacles.static[1].x: {uniform: [-1.6, -0.8]}
  obstacles.static[1].y: {uniform: [-4.2, -3.4]}
  # Obs3 along the fourth aisle, up to 0.4 m either side of its centre line y = -8.1 (the scene: -7.7).
  obstacles.static[2].x: {uniform: [3, 22]}
  obstacles.static[2].y: {uniform: [-8.5, -7.7]}
  # The moving obstacle (path 0, from (5, 0) along +X): speed and start.
  obstacles.path_motion[0].speed: {uniform: [0.2, 0.5]}
  obstacles.path_motion[0].t_start: {uniform: [0, 20]}
pass:
  - min_obstacle_clearance >= 0   # never inside a safe circle
  - row_crossings == 0            # never across a tree line
  - limits_exceeded_s == 0        # never above the Husky's 1 m/s, 2 rad/s
  - finished_s > 0                # the mission reached its end
worst: {min_obstacle_clearance: lowest, min_row_clearance: lowest}
worst_count: 5
keep_logs: 2
plots:
  - {histogram: min_obstacle_clearance}
  - {cdf: min_obstacle_clearance}
  - {histogram: max_abs_u}
  - {scatter: ["obstacles.path_motion[0].speed", min_obstacle_clearance], file: scatter_moving_speed_clearance.png}
  - {scatter: ["obstacles.static[2].y", min_obstacle_clearance], file: scatter_obs3_y_clearance.png}
