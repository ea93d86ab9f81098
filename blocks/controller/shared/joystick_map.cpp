#include "blocks/controller/shared/joystick_map.h"

#include <algorithm>

namespace trellis::laws {

const ParamTable<JoystickMapParams>& JoystickMapParams::param_table() {
  static const ParamTable<JoystickMapParams> table{
      real_field(&JoystickMapParams::k_jx, "k_jx", "m/s", Interval::above(0), "surge speed of a full pitch deflection"),
      real_field(&JoystickMapParams::k_jpsi, "k_jpsi", "rad/s", Interval::above(0),
                 "yaw rate of a full roll deflection"),
  };
  return table;
}

// Eqs. (34), (35)
MappedCommand map_to_joystick(const VelocityCommand& u_a, const JoystickMapParams& params) {
  const double um = u_a.u / params.k_jx;
  const double rm = u_a.r / params.k_jpsi;
  MappedCommand out;
  out.saturated = um > 1.0 || um < -1.0 || rm > 1.0 || rm < -1.0;
  if (params.clamp) {
    out.target = StickPosition{std::clamp(um, -1.0, 1.0), std::clamp(rm, -1.0, 1.0)};
  } else {
    out.target = StickPosition{um, rm};
  }
  return out;
}

VelocityCommand stick_to_velocity(const StickPosition& stick, const JoystickMapParams& params) {
  return VelocityCommand{params.k_jx * stick.pitch, params.k_jpsi * stick.roll};
}

}  // namespace trellis::laws
