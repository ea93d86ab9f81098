// Human command and intent, Eqs. (36)-(38) (open point 4 settled), and exponential blending, Eqs. (39)-(41).
#pragma once

#include "runtime/param_table.h"
#include "blocks/library/types.h"
#include "blocks/controller/shared/joystick_map.h"

namespace trellis::laws {

// What the human command u_h of Eq. (36) is (PAPER-NOTES open point 4; docs/paper.md).
enum class HumanInputMode {
  // Default. The velocity the stick position asks for, through the same Table IV mapping that puts the
  // automatic command on the stick: u_h = k_jx u_joy, r_h = k_jpsi r_joy. Stick at rest = stop.
  stick_velocity,
  // Same, with Table III's k_hx, k_hpsi as stick-to-velocity gains: u_h = k_hx u_joy, r_h = k_hpsi r_joy.
  stick_velocity_human_gains,
  // Eq. (36) as printed: u_h = k_hx (u_m - u_joy), r_h = k_hpsi (r_m - r_joy). Kept for comparison only:
  // a stick held at rest commands forward motion (erratum, docs/paper.md).
  printed_error,
};

// Table III.
struct HumanInputParams {
  double k_hx = 1.0;    // human surge gain [m/s]; used by the two non-default modes
  double k_hpsi = 0.5;  // human yaw-rate gain [rad/s]; used by the two non-default modes
  double k_s = 5.0;     // spring constant of the intent storage functions (37), (38) [-]
  HumanInputMode mode = HumanInputMode::stick_velocity;

  static const ParamTable<HumanInputParams>& param_table();  // every field's declaration (runtime/param_table.h)
  ParamErrors validate() const;  // the cross-field checks
};

struct HumanIntent {
  double x_h = 0.0;     // x~_h = u_m - u_joy [-]
  double psi_h = 0.0;   // psi~_h = r_m - r_joy [-]
  double V_hx = 0.0;    // Eq. (37)
  double V_hpsi = 0.0;  // Eq. (38)
};

// Eq. (33): the automatic input u_a = u_lambda + u_o (tracking law (18) plus collision avoidance (32)).
inline VelocityCommand automatic_input(const VelocityCommand& u_lambda, const VelocityCommand& u_o) {
  return VelocityCommand{u_lambda.u + u_o.u, u_lambda.r + u_o.r};
}

// Eqs. (37), (38): V_hx = k_s x~_h^2 / 2, V_hpsi = k_s psi~_h^2 / 2, x~_h = u_m - u_joy, psi~_h = r_m - r_joy.
HumanIntent human_intent(const StickPosition& target, const StickPosition& stick, double k_s);

// Eq. (36) in the selected mode (see HumanInputMode).
VelocityCommand human_command(const StickPosition& target, const StickPosition& stick,
                              const HumanInputParams& params, const JoystickMapParams& map);

// Blending weights, Eqs. (40), (41): K_h = 1 - exp(-V_h), K_c = exp(-V_h), per axis.
struct BlendWeights {
  double K_hx = 0.0;
  double K_hpsi = 0.0;
  double K_cx = 1.0;
  double K_cpsi = 1.0;
};
BlendWeights blend_weights(const HumanIntent& intent);

// Eq. (39): u = K_h u_h + K_c u_a, per axis.
VelocityCommand exponential_blend(const VelocityCommand& u_h, const VelocityCommand& u_a, const BlendWeights& w);

struct SharedControlOutput {
  VelocityCommand u;    // Eq. (39)
  VelocityCommand u_h;  // Eq. (36)
  HumanIntent intent;   // Eqs. (37), (38)
  BlendWeights weights; // Eqs. (40), (41)
};

// Eqs. (36)-(41) in one call: target = (u_m, r_m) of Eqs. (34)-(35), stick = (u_joy, r_joy).
SharedControlOutput shared_control(const VelocityCommand& u_a, const StickPosition& target,
                                   const StickPosition& stick, const HumanInputParams& params,
                                   const JoystickMapParams& map);

}  // namespace trellis::laws
