# The operator station. In the loopback demo the field experiment's operator model (graphs/exp8.yaml's
# `operator`, hmi.operator_model: its manual manoeuvre and its stop) and the force-feedback stick model (`stick`)
# stand in for the human and the Brunner stick: the stick follows the force-feedback target the robot publishes
# (rt/trellis/force_feedback) unless the model's hand overrides it, and its position goes out as sensor_msgs/Joy on
# rt/joy at 100 Hz. What the human would see: the robot's pose as published on rt/pose (`seen`), and the cones
# where the experiment's scene puts them (`obstacles`, kept from exp8). The robot's telemetry
# (rt/trellis/telemetry) is the station's view, logged with the rest.
# With the real stick, replace `stick` and `operator` by its driver (or read its ROS 2 Joy directly on the robot).
#   trellis deploy graphs/deploy/operator.yaml -o out/operator
name: operator
description: "Operator station (operator model and stick model on loopback): Joy out, pose and force-feedback target in."
base: ../exp8.yaml
remove: [robot, base_limiter, gnss, imu, pose, disturbance, controller, tracking, rows, clearance, limits]
clock: {base_period: 0.01, duration: forever}
blocks:
  seen:                        # the robot's pose as the station receives it (in place of the operator's eyes)
    type: dds.pose_reader
    params: {topic: pose, deadline: 0.3, initial_pose: [0, 0, 0]}
  feedback:
    type: dds.force_feedback_reader
    params: {topic: trellis/force_feedback, deadline: 0.25, on_stale: centre}
  joy:
    type: dds.joy_writer
    sample_time: 0.01
    params: {topic: joy, axes: 2, axis_u: 1, axis_r: 0}   # ROS joy/teleop_twist_joy: axes[1] forward, axes[0] yaw
  view:
    type: dds.telemetry_reader
    sample_time: 0.01
    params: {topic: trellis/telemetry, deadline: 0.5}
  wall:
    type: io.monotonic_clock
    sample_time: 0.01
wires:
  - seen.pose -> operator.pose
  - feedback.target -> stick.target
  - stick.stick -> joy.stick
log:
  period: 0.01
  signals: [wall.t, operator.hand, stick.stick, feedback.target, feedback.valid, feedback.age, view.u, view.u_a,
            view.lambda, view.epsilon, view.weights, view.mode, view.flags, view.valid, view.age]
