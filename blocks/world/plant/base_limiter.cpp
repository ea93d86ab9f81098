#include "blocks/world/plant/base_limiter.h"

#include <algorithm>

namespace trellis::laws {

const ParamTable<BaseLimits>& BaseLimits::param_table() {
  static const ParamTable<BaseLimits> table{
      real_field(&BaseLimits::max_u, "max_u", "m/s", Interval::above(0),
                 "largest |surge speed| the base executes (linear.x.max_velocity)"),
      real_field(&BaseLimits::max_du, "max_du", "m/s^2", Interval::above(0),
                 "largest |change of surge speed| per second (linear.x.max_acceleration)"),
      real_field(&BaseLimits::max_r, "max_r", "rad/s", Interval::above(0),
                 "largest |yaw rate| the base executes (angular.z.max_velocity)"),
      real_field(&BaseLimits::max_dr, "max_dr", "rad/s^2", Interval::above(0),
                 "largest |change of yaw rate| per second (angular.z.max_acceleration)"),
  };
  return table;
}

double limit_axis(double command, double previous, double max_value, double max_change) noexcept {
  const double changed = previous + std::clamp(command - previous, -max_change, max_change);
  return std::clamp(changed, -max_value, max_value);
}

VelocityCommand limit_base_command(const VelocityCommand& command, const VelocityCommand& previous,
                                   const BaseLimits& limits, double dt) noexcept {
  return {limit_axis(command.u, previous.u, limits.max_u, limits.max_du * dt),
          limit_axis(command.r, previous.r, limits.max_r, limits.max_dr * dt)};
}

}  // namespace trellis::laws
