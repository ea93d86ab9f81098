# A stand-in for graphs/exp8.yaml with the same block names and ports (robot, base_limiter, disturbance, gnss, imu,
# pose, stick, operator, obstacles, controller, tracking, rows, clearance, limits), for the deployment tests: the
# orchard mission on the LIDO serpentine with an operator stop from 6 s to 10 s (exp8's stop comes at 100 s, too
# late for a test of about 30 s), RTK GNSS and IMU models, a small disturbance, and two cones in the fourth aisle
# (far from the first 20 s of the mission). The tests bind it exactly as graphs/deploy/*.yaml bind graphs/exp8.yaml
# (only the `base:` line differs), so the deployment files are tested on a mission that stays fixed while the
# experiment graph is tuned; deploy_graphs_test checks them against exp8.yaml itself.
name: field_base
description: Orchard mission with operator stop (stand-in for the field experiment 8 graph).
clock: {base_period: 0.005, duration: 60}
solver: {type: cvode, method: bdf}
seed: 8
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, 0, 0]}
  base_limiter:                # the robot base's own limits, as on the Husky (plant.base_limiter, docs/paper.md D23)
    type: plant.base_limiter
  disturbance:
    type: world.disturbance
    params: {C_d: 0.01}
  gnss:
    type: sensors.gnss
    params: {lever_arm: [0.2, 0.0]}
  imu:
    type: sensors.imu_heading
  pose:
    type: estimation.pose_assembly
    params: {lever_arm: [0.2, 0.0]}
  stick:
    type: hmi.stick
  operator:                      # exp8's kind of operator, with its ports (pose, obstacles, stick)
    type: hmi.operator_model
    params:
      intents:
        - {do: stop, when: time, at: 6, duration: 4}   # hold the stick at rest: stop
  obstacles:
    type: world.obstacles
    params: {static: [[12, 8.1, 0.6], [20, 8.1, 0.6]], capacity: 4}   # in the fourth aisle, two slots empty
  tracking:                      # the experiment graphs' monitors (graphs/exp1a.yaml), on the true pose
    type: monitor.tracking_error
  rows:
    type: monitor.tree_rows
    params: {scene: ../../../graphs/orchards/lido_rows.yaml}
  clearance:
    type: monitor.obstacle_distance
  limits:
    type: monitor.limits
  controller:
    include: ../../../graphs/subsystems/shared_controller.yaml
    params:
      tracker/reference.file: ../../../graphs/orchards/lido_serpentine.csv
wires:
  - disturbance.d -> robot.d
  - robot.pose -> gnss.pose, imu.pose, rows.pose
  - robot.pose[0:2] -> tracking.position, clearance.position
  - controller.pose_d[0:2] -> tracking.reference
  - controller.cbf_active -> clearance.active
  - gnss.position -> pose.gnss_position
  - gnss.stamp -> pose.gnss_stamp
  - gnss.valid -> pose.gnss_valid
  - imu.heading -> pose.heading
  - imu.stamp -> pose.imu_stamp
  - imu.valid -> pose.imu_valid
  - pose.pose -> controller.pose
  - obstacles.obstacles -> controller.obstacles, clearance.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
  - stick.stick -> operator.stick
  - controller.u -> base_limiter.command, limits.u
  - base_limiter.u -> robot.u
log:
  period: 0.01
  signals: [robot.pose, pose.pose, pose.stale, stick.stick, controller.u, base_limiter.u,
            controller.u_a, controller.mapped,
            controller.e_xy, controller.lambda, controller.epsilon, controller.weights, controller.cbf_active,
            controller.clearance, tracking.e_xy, rows.clearance, rows.crossings]
metrics:
  e_xy_max: {signal: "tracking.e_xy[0]", reduce: max, from: 2}
  e_xy_rms: {signal: "tracking.e_xy[0]", reduce: rms, from: 2}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  limits_exceeded_s: {signal: "limits.exceeded[0]", reduce: time_nonzero}
