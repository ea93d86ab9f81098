# The robot of robot.yaml, with the operator station's stop request as a fourth stop reason of the velocity
# writer. The hardware operator stations (operator_drivers_gamepad.yaml, operator_drivers_can_stick.yaml) send
# Joy buttons [deadman, estop, stop]; button 2 is set while the station's e-stop is active (or its stick is lost
# with on_loss: stop). The robot stops while it is set, and keeps stopping if the link is lost while it is set
# (dds.remote_stick holds the last valid buttons). A station that sends no buttons (operator.yaml) reads 0 there.
# Replaces by name: stick (dds.remote_stick, reading 3 buttons), stop (a 4-input mux), robot (stop_width 4);
# their wires in robot.yaml stay. The parameters are robot.yaml's; keep them in step with it.
#   trellis deploy graphs/deploy/robot_drivers_estop.yaml -o out/robot
name: robot_drivers_estop
description: robot.yaml with the operator station's e-stop (Joy button 2) as a stop reason.
base: robot.yaml
blocks:
  stick:
    type: dds.remote_stick
    params: {topic: joy, deadline: 0.25, on_loss: release, before_first: stop, feedback_topic: trellis/force_feedback,
             axis_u: 1, axis_r: 0, max_delay: 0.5, max_future: 0.1, buttons: 3}
  stop:                        # bit 0 pose stale, bit 1 joystick stop, bit 2 obstacles stale, bit 3 station e-stop
    type: math.mux
    params: {widths: [1, 1, 1, 1]}
  robot:
    type: dds.cmd_vel_writer
    params: {topic: cmd_vel, max_u: 1.0, max_r: 2.0, max_du: 3.0, max_dr: 6.0, stop_width: 4}
wires:
  - "stick.buttons[2] -> stop.u4"
log:
  signals: [stick.buttons]
