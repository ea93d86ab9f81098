# The simulated robot behind DDS, standing in for the Husky: the world of the field experiment (graphs/exp8.yaml:
# the unicycle plant with its disturbance, the RTK GNSS and IMU models, the localisation, the obstacles) without
# the controller and the operator. It takes the velocity command from rt/cmd_vel (with a 0.5 s command timeout,
# as the Husky's base controller has) and limits it as the Husky's base does (exp8's base_limiter: 1 m/s, 3 m/s^2,
# 2 rad/s, 6 rad/s^2 at 10 Hz; plant.base_limiter, docs/paper.md D23), publishes the localised pose on rt/pose at
# the localisation's 10 Hz (only while it is not stale) and the obstacles on rt/obstacles at 10 Hz.
#   trellis deploy graphs/deploy/sim_robot.yaml -o out/sim_robot
name: sim_robot
description: The field experiment's plant, sensors and obstacles behind DDS (cmd_vel in; pose and obstacles out).
base: ../exp8.yaml
remove: [controller, stick, operator, tracking, limits]   # tracking and limits watch the controller
clock: {duration: forever}
blocks:
  cmd_vel:
    type: dds.cmd_vel_reader
    sample_time: 0.01
    # the robot's own limits (exp8's base_limiter: 1 m/s, 2 rad/s): a larger command is rejected and counted
    params: {topic: cmd_vel, deadline: 0.5, max_u: 1.0, max_r: 2.0}
  pose_out:
    type: dds.pose_writer
    params: {topic: pose, frame_id: map}
  obstacles_out:
    type: dds.obstacle_writer
    sample_time: 0.1
    params: {topic: obstacles, margin: 0.5}
  wall:
    type: io.monotonic_clock
    sample_time: 0.01
wires:
  - cmd_vel.u -> base_limiter.command   # exp8's base_limiter.u -> robot.u stays
  - pose.pose -> pose_out.pose
  - pose.stale -> pose_out.stale
  - obstacles.obstacles -> obstacles_out.obstacles
log:
  period: 0.01
  signals: [wall.t, robot.pose, pose.pose, pose.stale, cmd_vel.u, base_limiter.u,
            cmd_vel.valid, cmd_vel.age, cmd_vel.rejected,
            obstacles_out.count, rows.clearance, rows.crossings, clearance.clearance]
