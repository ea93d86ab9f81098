# The operator station with the force-feedback side stick on SocketCAN (the paper's Brunner CLS-P behind its CAN
# gateway, or another stick described by a message map) instead of the stick model and the scripted operator. The
# stick follows the force-feedback target the robot sends (the mapped automatic input u_m, r_m of Eqs. 34-35, with
# its stiffness) and its measured position goes out as Joy. Lost frames (older than 50 ms), bus-off and a drive
# fault are a lost link: the stick reads as the target (u = u_a on the robot). The message map below is an EXAMPLE
# layout: describe your stick's frames in a copy of it (docs/deploy.md, "Hardware drivers").
#   ip link set can0 up type can bitrate 500000
#   trellis deploy graphs/deploy/operator_drivers_can_stick.yaml -o out/operator
name: operator_drivers_can_stick
description: Operator station with the force-feedback side stick on SocketCAN; Joy out, target and stiffness to the stick.
base: operator.yaml
remove: [stick, operator, seen, obstacles]   # the human at the station sees the robot and the cones
blocks:
  stick:
    type: drivers.can_side_stick
    params:
      interface: can0
      message_map: ../../io/drivers/maps/side_stick_example.yaml
      deadline: 0.05
      on_loss: release
  joy:                               # operator.yaml's Joy writer, with the three buttons (replaced by name)
    type: dds.joy_writer
    sample_time: 0.01
    params: {topic: joy, axes: 2, axis_u: 1, axis_r: 0, buttons: 3}   # ROS layout: axes[1] forward, axes[0] yaw
wires:
  - feedback.target -> stick.target
  - feedback.stiffness -> stick.stiffness
  - feedback.enabled -> stick.enable
  - stick.stick -> joy.stick
  - stick.buttons -> joy.buttons
log:
  signals: [stick.stick, stick.raw, stick.link, stick.stale, stick.bus_off, stick.released, stick.stop, stick.age,
            stick.rejected, stick.error_frames]
