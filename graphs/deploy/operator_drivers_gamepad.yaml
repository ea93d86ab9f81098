# The operator station with a common gamepad (a Linux input device) instead of the stick model and the scripted
# operator. Hold the deadman (left shoulder, BTN_TL) to take part: the stick then asks for a velocity (centred =
# stop), blended with the automatic command by the operator's intent (Eqs. 36-41). Let go and the stick reads as
# the force-feedback target the robot sends, so the blend gives u = u_a: the robot drives on automatically. B
# (BTN_EAST) is the e-stop: latched until released and the deadman is pressed again; it goes out as Joy button 2
# (buttons = [deadman, estop, stop]), which the robot stops on with robot_drivers_estop.yaml (or
# robot_drivers_gnss_imu.yaml). An unplugged gamepad is a lost link: the stick reads as the target (on_loss:
# release) and the device is reopened when it comes back.
# Codes, ranges and inversion fit an Xbox-style pad with the left stick (ABS_Y surge, ABS_X yaw rate); check yours
# with evtest. Permissions and a udev rule for /dev/input/trellis-gamepad: docs/deploy.md, "Hardware drivers".
#   trellis deploy graphs/deploy/operator_drivers_gamepad.yaml -o out/operator
name: operator_drivers_gamepad
description: Operator station with a gamepad (evdev) driving the operator's stick input; Joy out, target in.
base: operator.yaml
remove: [stick, operator, seen, obstacles]   # the human at the station sees the robot and the cones
blocks:
  stick:
    type: drivers.evdev_joystick
    params:
      device: /dev/input/trellis-gamepad
      axis_u: 1                      # ABS_Y, left stick forward/back
      axis_r: 0                      # ABS_X, left stick left/right
      invert_u: true                 # forward is negative in evdev
      invert_r: true                 # right is positive in evdev; r > 0 turns left
      dead_zone_u: 0.08
      dead_zone_r: 0.08
      deadman_button: 310            # BTN_TL
      estop_button: 305              # BTN_EAST (B)
      estop_latch: true
      on_loss: release
  joy:                               # operator.yaml's Joy writer, with the three buttons (replaced by name)
    type: dds.joy_writer
    sample_time: 0.01
    params: {topic: joy, axes: 2, axis_u: 1, axis_r: 0, buttons: 3}   # ROS layout: axes[1] forward, axes[0] yaw
wires:
  - feedback.target -> stick.target
  - stick.stick -> joy.stick
  - stick.buttons -> joy.buttons
log:
  signals: [stick.stick, stick.raw, stick.deadman, stick.estop, stick.released, stick.stop, stick.link, stick.rejected]
