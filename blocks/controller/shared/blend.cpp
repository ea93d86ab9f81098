#include "blocks/controller/shared/blend.h"

#include <cmath>

namespace trellis::laws {

const ParamTable<HumanInputParams>& HumanInputParams::param_table() {
  static const ParamTable<HumanInputParams> table{
      real_field(&HumanInputParams::k_hx, "k_hx", "m/s", Interval::above(0), "human surge gain, Eq. (36)"),
      real_field(&HumanInputParams::k_hpsi, "k_hpsi", "rad/s", Interval::above(0), "human yaw-rate gain, Eq. (36)"),
      real_field(&HumanInputParams::k_s, "k_s", "", Interval::above(0), "spring constant of Eqs. (37), (38)"),
  };
  return table;
}

ParamErrors HumanInputParams::validate() const {
  ParamErrors errors;
  if (mode != HumanInputMode::stick_velocity && mode != HumanInputMode::stick_velocity_human_gains &&
      mode != HumanInputMode::printed_error) {
    errors.emplace_back("mode", "mode must be stick_velocity, stick_velocity_human_gains or printed_error");
  }
  return errors;
}

// Eqs. (37), (38)
HumanIntent human_intent(const StickPosition& target, const StickPosition& stick, double k_s) {
  HumanIntent h;
  h.x_h = target.pitch - stick.pitch;
  h.psi_h = target.roll - stick.roll;
  h.V_hx = 0.5 * k_s * h.x_h * h.x_h;
  h.V_hpsi = 0.5 * k_s * h.psi_h * h.psi_h;
  return h;
}

// Eq. (36), open point 4: the default mode reads the stick as a velocity command.
VelocityCommand human_command(const StickPosition& target, const StickPosition& stick,
                              const HumanInputParams& params, const JoystickMapParams& map) {
  switch (params.mode) {
    case HumanInputMode::stick_velocity_human_gains:
      return VelocityCommand{params.k_hx * stick.pitch, params.k_hpsi * stick.roll};
    case HumanInputMode::printed_error:
      return VelocityCommand{params.k_hx * (target.pitch - stick.pitch), params.k_hpsi * (target.roll - stick.roll)};
    case HumanInputMode::stick_velocity:
    default:
      return stick_to_velocity(stick, map);
  }
}

// Eqs. (40), (41). 1 - exp(-V) is computed as -expm1(-V): exact 0 at V = 0, full precision for small V.
BlendWeights blend_weights(const HumanIntent& intent) {
  BlendWeights w;
  w.K_hx = -std::expm1(-intent.V_hx);
  w.K_hpsi = -std::expm1(-intent.V_hpsi);
  w.K_cx = std::exp(-intent.V_hx);
  w.K_cpsi = std::exp(-intent.V_hpsi);
  return w;
}

// Eq. (39)
VelocityCommand exponential_blend(const VelocityCommand& u_h, const VelocityCommand& u_a, const BlendWeights& w) {
  return VelocityCommand{w.K_hx * u_h.u + w.K_cx * u_a.u, w.K_hpsi * u_h.r + w.K_cpsi * u_a.r};
}

SharedControlOutput shared_control(const VelocityCommand& u_a, const StickPosition& target,
                                   const StickPosition& stick, const HumanInputParams& params,
                                   const JoystickMapParams& map) {
  SharedControlOutput out;
  out.intent = human_intent(target, stick, params.k_s);
  out.u_h = human_command(target, stick, params, map);
  out.weights = blend_weights(out.intent);
  out.u = exponential_blend(out.u_h, u_a, out.weights);
  return out;
}

}  // namespace trellis::laws
