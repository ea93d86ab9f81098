# The operator station. In the loopback demo the field experiment's scripted operator (graphs/exp8.yaml's
# `operator`: its stops and manual manoeuvres) and the force-feedback stick model (`stick`) stand in for the human
# and the Brunner stick: the stick follows the force-feedback target the robot publishes (rt/trellis/force_feedback)
# unless the scripted hand overrides it, and its position goes out as sensor_msgs/Joy on rt/joy at 100 Hz. The
# robot's telemetry (rt/trellis/telemetry) is the station's view, logged with the rest.
# With the real stick, replace `stick` and `operator` by its driver (or read its ROS 2 Joy directly on the robot).
#   trellis deploy graphs/deploy/operator.yaml -o out/operator
name: operator
description: "Operator station (scripted operator and stick model on loopback): Joy out, force-feedback target in."
base: ../exp8.yaml
remove: [robot, gnss, imu, pose, disturbance, obstacles, controller, tracking, rows, clearance, limits]
clock: {base_period: 0.01, duration: forever}
blocks:
  feedback:
    type: dds.force_feedback_reader
    params: {topic: trellis/force_feedback, deadline: 0.25, on_stale: centre}
  joy:
    type: dds.joy_writer
    sample_time: 0.01
    params: {topic: joy, axes: 2, axis_u: 0, axis_r: 1}
  view:
    type: dds.telemetry_reader
    sample_time: 0.01
    params: {topic: trellis/telemetry, deadline: 0.5}
  wall:
    type: io.monotonic_clock
    sample_time: 0.01
wires:
  - feedback.target -> stick.target
  - stick.stick -> joy.stick
log:
  period: 0.01
  signals: [wall.t, operator.hand, stick.stick, feedback.target, feedback.valid, feedback.age, view.u, view.u_a,
            view.lambda, view.epsilon, view.weights, view.mode, view.flags, view.valid, view.age]
