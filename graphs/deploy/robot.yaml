# The robot: the controller of the field experiment (graphs/exp8.yaml, not copied) bound to DDS. What simulated
# the world in the experiment graph goes; DDS blocks take the places of the plant, the localisation, the stick and
# the obstacle source:
#   robot      plant.unicycle        -> dds.cmd_vel_writer   geometry_msgs/Twist on rt/cmd_vel (the Husky's base)
#   base_limiter plant.base_limiter  -> (removed)            the Husky's base controller limits the command itself
#   pose       estimation.pose_assembly -> dds.pose_reader      geometry_msgs/PoseStamped on rt/pose
#   stick      hmi.stick             -> dds.remote_stick     sensor_msgs/Joy on rt/joy in, ForceFeedbackTarget out
#   obstacles  world.obstacles     -> dds.obstacle_reader  trellis_msgs/ObstacleArray on rt/obstacles
# pose, stick and obstacles keep their names and ports, so the experiment's wires to the controller stay
# (replacement by name). The plant is removed and its writer re-added under the same name with one wire, so that
# the experiment's logs and plots of the true pose (which the robot cannot know) go with it; the monitors that
# watched the true pose (tracking, rows, clearance) are rewired to the measured pose.
#
# Fail-safes (docs/deploy.md): the velocity writer sends zero while any element of its stop input is set:
#   bit 0 pose older than 0.3 s, bit 1 joystick stop request, bit 2 obstacles older than 0.5 s;
# the joystick link (no valid Joy for 0.25 s) releases the human input (u = u_a; on_loss: stop to stop instead);
# non-finite and out-of-range messages are rejected and counted by every reader; SIGINT/SIGTERM send a zero
# command before exit. Domain and transport: $TRELLIS_DDS_DOMAIN and $CYCLONEDDS_URI (set by trellis launch).
#   trellis deploy graphs/deploy/robot.yaml -o out/robot [--rt-priority 80 --cpu 1 --lock-memory]
name: robot
description: Field experiment controller on the robot, bound to DDS (cmd_vel, pose, joy, obstacles, telemetry).
base: ../exp8.yaml
remove: [robot, base_limiter, gnss, imu, disturbance, operator]
clock: {base_period: 0.01, duration: forever}
blocks:
  robot:
    type: dds.cmd_vel_writer
    # the base's limits (plant.base_limiter of exp8: 1 m/s, 3 m/s^2, 2 rad/s, 6 rad/s^2): clamp, then ramp
    params: {topic: cmd_vel, max_u: 1.0, max_r: 2.0, max_du: 3.0, max_dr: 6.0, stop_width: 3}
  pose:
    type: dds.pose_reader
    params: {topic: pose, deadline: 0.3, initial_pose: [0, 0, 0]}
  stick:
    type: dds.remote_stick
    # ROS joy/teleop_twist_joy axes (axes[1] forward, axes[0] yaw, +1 forward and left); the stick link's defaults:
    # the writer of the first valid Joy is the operator, Joy stamped within [-0.5 s, +0.1 s] of this clock, at most
    # 32 axes and 32 buttons (docs/deploy.md, "The stick link").
    params: {topic: joy, deadline: 0.25, on_loss: release, before_first: stop, feedback_topic: trellis/force_feedback,
             axis_u: 1, axis_r: 0, max_delay: 0.5, max_future: 0.1}
  obstacles:
    type: dds.obstacle_reader
    params: {topic: obstacles, capacity: 4, margin: 0.5, deadline: 0.5, on_stale: hold}
  stop:                        # the stop requests of the velocity writer, one bit each
    type: math.mux
    params: {widths: [1, 1, 1]}
  rejected:                    # the readers' rejection counters, for the telemetry
    type: math.mux
    params: {widths: [1, 1, 1]}
  telemetry:
    type: dds.telemetry_writer
    params: {topic: trellis/telemetry, decimation: 5, rejected_width: 3}
  wall:                        # CLOCK_MONOTONIC, to align this log with the other processes'
    type: io.monotonic_clock
wires:
  - controller.u -> robot.u
  # The experiment's monitors watched the true pose; on the robot they watch the measured one.
  - pose.pose -> rows.pose
  - pose.pose[0:2] -> tracking.position, clearance.position
  - pose.stale -> stop.u1
  - stick.stop -> stop.u2
  - obstacles.stale -> stop.u3
  - stop.y -> robot.stop
  - pose.rejected -> rejected.u1
  - stick.rejected -> rejected.u2
  - obstacles.rejected -> rejected.u3
  - controller.error -> telemetry.error
  - controller.lambda -> telemetry.lambda
  - controller.V -> telemetry.V
  - controller.h -> telemetry.h
  - controller.epsilon -> telemetry.epsilon
  - controller.weights -> telemetry.weights
  - controller.cbf_active -> telemetry.cbf_active
  - controller.B -> telemetry.B
  - controller.I -> telemetry.I
  - controller.J -> telemetry.J
  - controller.u_a -> telemetry.u_a
  - robot.command -> telemetry.u
  - pose.stale -> telemetry.pose_stale
  - stick.stale -> telemetry.joy_stale
  - obstacles.stale -> telemetry.obstacles_stale
  - stick.released -> telemetry.released
  - robot.stopped -> telemetry.stopped
  - rejected.y -> telemetry.rejected
log:
  period: 0.01
  signals: [wall.t, robot.command, robot.stopped, robot.stop_reasons, robot.rejected, pose.pose, pose.stale,
            pose.age, pose.rejected, stick.stick, stick.raw, stick.valid, stick.age, stick.released, stick.stop,
            stick.rejected, obstacles.count, obstacles.stale, obstacles.age, obstacles.rejected, telemetry.flags,
            controller.u, controller.u_a, controller.mapped, controller.e_xy, controller.lambda, controller.epsilon,
            controller.weights, controller.cbf_active]
