#include "blocks/world/hmi/force_feedback_stick.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {

const ParamTable<StickAxisParams>& StickAxisParams::param_table() {
  static const ParamTable<StickAxisParams> table{
      real_field(&StickAxisParams::stiffness, "stiffness", "1/s^2", Interval::above(0),
                 "feedback spring toward the mapped automatic input (Table IV pitch/roll stiffness)"),
      real_field(&StickAxisParams::damping_ratio, "damping_ratio", "", Interval::above(0), "feedback damping ratio"),
      real_field(&StickAxisParams::hand_stiffness, "hand_stiffness", "1/s^2", Interval::at_least(0),
                 "operator hand spring of a full grip"),
      real_field(&StickAxisParams::hand_damping_ratio, "hand_damping_ratio", "", Interval::at_least(0),
                 "operator hand damping ratio"),
      real_field(&StickAxisParams::stop_stiffness, "stop_stiffness", "1/s^2", Interval::above(0), "end-stop spring"),
      real_field(&StickAxisParams::stop_damping_ratio, "stop_damping_ratio", "", Interval::at_least(0),
                 "end-stop damping ratio"),
  };
  return table;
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
