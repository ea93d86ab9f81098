// The speed limiter of a differential-drive base controller: what the robot's own base does to every velocity
// command before the wheels see it. It mirrors ros2_control's diff_drive_controller (SpeedLimiter, which
// delegates to control_toolbox::RateLimiter): once per update period dt of the base controller, each axis (surge
// u, yaw rate r) is limited on its own, against the limited command of the previous period,
//
//   v = v0 + clamp(v_cmd - v0, -a_max dt, a_max dt)     acceleration first (RateLimiter::limit_first_derivative)
//   v = clamp(v, -v_max, v_max)                          then velocity (RateLimiter::limit_value)
//
// in that order, as RateLimiter::limit applies them (jerk before both; the Husky configures no jerk limit, so
// none is modelled). The defaults are Clearpath's Husky A200 configuration, husky_control/config/control.yaml of
// husky/husky (ROS 1 branches indigo-devel to noetic-devel): linear.x max_velocity 1.0 m/s, max_acceleration
// 3.0 m/s^2, angular.z max_velocity 2.0 rad/s, max_acceleration 6.0 rad/s^2; min_* unset, so -max_*.
// docs/paper.md D23.
#pragma once

#include "blocks/library/types.h"
#include "runtime/param_table.h"

namespace trellis::laws {

struct BaseLimits {
  double max_u = 1.0;   // linear.x.max_velocity [m/s]
  double max_du = 3.0;  // linear.x.max_acceleration [m/s^2]
  double max_r = 2.0;   // angular.z.max_velocity [rad/s]
  double max_dr = 6.0;  // angular.z.max_acceleration [rad/s^2]

  static const ParamTable<BaseLimits>& param_table();  // every field's declaration (runtime/param_table.h)
};

// One axis, one period: `command` limited against `previous` (the limited value of the period before) by the
// change max_change = a_max dt, then by |v| <= max_value. Both limits > 0.
double limit_axis(double command, double previous, double max_value, double max_change) noexcept;

// Both axes for one update period dt > 0 of the base controller.
VelocityCommand limit_base_command(const VelocityCommand& command, const VelocityCommand& previous,
                                   const BaseLimits& limits, double dt) noexcept;

}  // namespace trellis::laws
