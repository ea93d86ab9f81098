# The robot with a gamepad plugged into the robot itself (an operator walking with it between the rows) instead of
# the operator station's Joy over DDS: `stick` is drivers.evdev_joystick, which has dds.remote_stick's ports (stick,
# raw, valid, stale, age, released, stop, buttons, rejected), so it replaces it by name and robot.yaml's wires stay:
# controller.mapped -> stick.target, stick.stick -> controller.stick, stick.stop -> stop bit 1 (the pad's e-stop),
# the telemetry and the log. Hold the deadman (left shoulder) to take part; released, or unplugged, the stick reads
# as the force-feedback target and the blend gives u = u_a. docs/deploy.md, "Hardware drivers".
#   trellis deploy graphs/deploy/robot_drivers_gamepad.yaml -o out/robot
name: robot_drivers_gamepad
description: robot.yaml with a gamepad on the robot (evdev) as the operator's stick.
base: robot.yaml
blocks:
  stick:
    type: drivers.evdev_joystick
    params:
      device: /dev/input/trellis-gamepad
      axis_u: 1                      # ABS_Y
      axis_r: 0                      # ABS_X
      dead_zone_u: 0.08
      dead_zone_r: 0.08
      deadman_button: 310            # BTN_TL
      estop_button: 305              # BTN_EAST
      on_loss: release
log:
  signals: [stick.deadman, stick.estop, stick.link]
