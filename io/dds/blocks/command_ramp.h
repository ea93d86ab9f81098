// The velocity command's ramp at the robot's side of the link (dds.cmd_vel_writer): what the writer sends may rise
// no faster than the base's acceleration limits, so that commands resuming after a stall (the robot process
// stopped and continued, the joystick link back, a stop request cleared) ramp up from what the base is doing
// instead of jumping. docs/deploy.md, "The command ramp" (R1, R2).
#pragma once

namespace trellis::dds::blocks {

// (R1) One axis, one tick of dt: the command v limited against the value the base holds, v_base,
//   v_out = clamp(v, min(0, v_base) - a dt, max(0, v_base) + a dt).
// Anything between 0 and v_base is reached at once (slowing down and stopping are never delayed: the base brakes
// within its own limits); beyond that, including a reversal through zero, the change is at most a dt. a <= 0:
// no ramp (v_out = v).
double ramp_axis(double v, double v_base, double max_accel, double dt) noexcept;

// (R2) What the base holds: the last command sent while it is younger than the base's command timeout, else 0
// (the base zeroed it). since_last_send_s is monotonic time, +inf before the first send.
double base_holds(double last_sent, double since_last_send_s, double base_timeout_s) noexcept;

}  // namespace trellis::dds::blocks
