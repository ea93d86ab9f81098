#include "blocks/world/hmi/force_feedback_stick.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {

ParamErrors StickAxisParams::validate() const {
  ParamErrors errors;
  check_fields(*this, kStickAxisFields, errors);
  return errors;
}

// Sec. IV-C, Table IV (model in the header).
StickAxisState stick_axis_derivative(const StickAxisState& state, double target, const OperatorHand& hand,
                                     const StickAxisParams& params) {
  const double g = std::clamp(hand.grip, 0.0, 1.0);
  const double b_f = 2.0 * params.damping_ratio * std::sqrt(params.stiffness);
  const double b_h = 2.0 * params.hand_damping_ratio * std::sqrt(params.hand_stiffness);
  double acc = -params.stiffness * (state.q - target) - b_f * state.dq;
  acc += g * (-params.hand_stiffness * (state.q - hand.target) - b_h * state.dq);
  const double b_s = 2.0 * params.stop_damping_ratio * std::sqrt(params.stop_stiffness);
  if (state.q > 1.0) {
    acc += -params.stop_stiffness * (state.q - 1.0) - b_s * state.dq;
  } else if (state.q < -1.0) {
    acc += -params.stop_stiffness * (state.q + 1.0) - b_s * state.dq;
  }
  return StickAxisState{state.dq, acc};
}

double stick_axis_position(const StickAxisState& state) { return std::clamp(state.q, -1.0, 1.0); }

double stick_axis_equilibrium(double target, const OperatorHand& hand, const StickAxisParams& params) {
  const double g = std::clamp(hand.grip, 0.0, 1.0);
  return (params.stiffness * target + g * params.hand_stiffness * hand.target) /
         (params.stiffness + g * params.hand_stiffness);
}

}  // namespace trellis::laws
