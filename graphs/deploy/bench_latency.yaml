# Joystick to velocity command through the runtime, for trellis_deploy_latency_bench (io/dds/bench): a Joy on
# rt/trellis_bench/joy enters through dds.remote_stick, the shared controller computes its tick (its pose and
# obstacles are constants here, its command is not used), and the stick position goes out through
# dds.cmd_vel_writer on rt/trellis_bench/cmd_vel unchanged, so that the benchmark can tell which Joy a command
# answers. The writer runs after the controller, so every tick's latency includes the controller's compute.
name: bench_latency
description: Joy -> graph tick (with the shared controller) -> cmd_vel, for the latency benchmark.
clock: {base_period: 0.01, duration: forever}
blocks:
  pose:
    type: sources.constant
    sample_time: 0.01
    params: {value: [0, 0.2, 0]}
  obstacles:
    type: sources.constant
    sample_time: 0.01
    params: {value: [3, 0.5, 0, 0, 0.6]}
  controller:
    include: ../subsystems/shared_controller.yaml
    params:
      tracker/reference.waypoints: [[0, 0], [30, 0]]
  stick:
    type: dds.remote_stick
    # The benchmark carries its sequence code in axes[0] of unstamped Joys: that axis is read as u, and the stamp
    # window is off (the stamp check itself costs a comparison).
    params: {topic: trellis_bench/joy, feedback_topic: "", deadline: 1.0, before_first: release, on_loss: release,
             axis_u: 0, axis_r: 1, max_delay: 0, max_future: 0}
  robot:
    type: dds.cmd_vel_writer
    params: {topic: trellis_bench/cmd_vel, max_u: 1.0, max_r: 2.0, max_du: 0, max_dr: 0}   # no ramp: the value is the code
wires:
  - pose.y -> controller.pose
  - obstacles.y -> controller.obstacles
  - controller.mapped -> stick.target
  - stick.stick -> controller.stick, robot.u
