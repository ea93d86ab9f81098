// Mapping of the automatic command to the normalised joystick axes, Eqs. (34)-(35).
#pragma once

#include "runtime/param_table.h"
#include "blocks/library/types.h"

namespace trellis::laws {

// Normalised stick coordinates, both in [-1, 1], 0 = rest: pitch <-> surge, roll <-> yaw rate.
struct StickPosition {
  double pitch = 0.0;  // u_m (target) or u_joy (measured)
  double roll = 0.0;   // r_m (target) or r_joy (measured); > 0 commands a left (counter-clockwise) turn
};

// Table IV. k_jx, k_jpsi are the speeds a full deflection stands for.
struct JoystickMapParams {
  double k_jx = 1.5;    // surge speed at full pitch [m/s]
  double k_jpsi = 2.0;  // yaw rate at full roll [rad/s]
  bool clamp = true;    // clamp u_m, r_m to [-1, 1] (docs/paper.md: why this is the default)

  static const ParamTable<JoystickMapParams>& param_table();  // every field's declaration (runtime/param_table.h)
};

struct MappedCommand {
  StickPosition target;    // (u_m, r_m)
  bool saturated = false;  // the unclamped value was outside [-1, 1] on some axis
};

// Eqs. (34), (35): u_m = u_a / k_jx, r_m = r_a / k_jpsi, clamped to [-1, 1] when params.clamp.
MappedCommand map_to_joystick(const VelocityCommand& u_a, const JoystickMapParams& params);

// Inverse of (34), (35): the velocity a stick position stands for, (k_jx u_joy, k_jpsi r_joy).
VelocityCommand stick_to_velocity(const StickPosition& stick, const JoystickMapParams& params);

}  // namespace trellis::laws
