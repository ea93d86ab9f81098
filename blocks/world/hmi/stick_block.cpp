// hmi.stick: simulation model of the force-feedback side stick (Sec. IV-C, Table IV; docs/paper.md D13): per axis
// a mass-spring-damper pulled toward the mapped automatic input, overridden by the operator's hand.

#include <algorithm>
#include <cmath>

#include "blocks/world/hmi/force_feedback_stick.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class StickBlock final : public Block {
 public:
  StickBlock(const Params& p, Declarations& d) : initial_(p.vector("initial")) {
    for (const auto& f : laws::StickAxisParams::param_table()) {
      if (f.spec.name == "stiffness") continue;
      pitch_.*(f.member) = p.real(f.spec.name);
    }
    roll_ = pitch_;
    pitch_.stiffness = p.real("stiffness_pitch");
    roll_.stiffness = p.real("stiffness_roll");
    target_ = d.input("target", 2, "force-feedback target [u_m, r_m] (normalised), from shared.joystick_map",
                      Feedthrough::None);
    hand_ = d.optional_input("hand", 4,
                             "the operator's hand [grip_pitch, pitch, grip_roll, roll]: grip 0 = released .. 1 = firm, "
                             "and where the hand wants the stick; zeros (released) when unconnected",
                             Feedthrough::None);
    stick_ = d.output("stick", 2, "measured stick position [u_joy, r_joy], clamped to [-1, 1]");
    d.continuous_states(4);  // [q_pitch, dq_pitch, q_roll, dq_roll]
    d.sample_time(SampleTime::continuous(), /*user_may_override=*/false);
  }

  void initialize() override {
    auto x = state();
    x << initial_[0], 0.0, initial_[1], 0.0;
  }

  void output(const Tick&) override {
    const auto x = state();
    out<2>(stick_) = Eigen::Vector2d(laws::stick_axis_position({x[0], x[1]}), laws::stick_axis_position({x[2], x[3]}));
  }

  void derivatives(const Tick&) override {
    const auto x = state();
    const auto target = in<2>(target_);
    const auto hand = in<4>(hand_);
    const laws::StickAxisState dp = laws::stick_axis_derivative(
        {x[0], x[1]}, finite_or_rest(target[0]), hand_of(hand[0], hand[1]), pitch_);
    const laws::StickAxisState dr = laws::stick_axis_derivative(
        {x[2], x[3]}, finite_or_rest(target[1]), hand_of(hand[2], hand[3]), roll_);
    auto dx = derivative();
    dx << dp.q, dp.dq, dr.q, dr.dq;
  }

 private:
  // A lost command centres the stick, as the device does; a hand signal that is not finite lets go.
  static double finite_or_rest(double v) { return std::isfinite(v) ? v : 0.0; }
  static laws::OperatorHand hand_of(double grip, double target) {
    if (!std::isfinite(grip) || !std::isfinite(target)) return {};
    return laws::OperatorHand{std::clamp(grip, 0.0, 1.0), target};
  }

  std::vector<double> initial_;
  laws::StickAxisParams pitch_, roll_;
  InputPort target_, hand_;
  OutputPort stick_;
};

BlockType stick_type() {
  // The law's fields, shared by both axes, except the feedback spring, which each axis has of its own.
  std::vector<ParamSpec> params;
  for (const auto& f : laws::StickAxisParams::param_table()) {
    ParamSpec spec = f.spec;
    if (spec.name == "stiffness") {
      spec.name = "stiffness_pitch";
      spec.doc = "pitch feedback spring toward u_m (Table IV: 1000)";
      params.push_back(spec);
      spec.name = "stiffness_roll";
      spec.doc = "roll feedback spring toward r_m (Table IV: 1000)";
      params.push_back(std::move(spec));
      continue;
    }
    spec.doc += " (both axes)";
    params.push_back(std::move(spec));
  }
  params.push_back(param::vector("initial", {0.0, 0.0}, "", "initial deflection [u_joy, r_joy], at rest").size(2));
  return {"hmi.stick",
          "Force-feedback side stick model: follows the mapped automatic input unless the operator's hand overrides.",
          "Per axis, in normalised deflection q: q'' = -k_f (q - target) - b_f q' + g (-k_h (q - q_hand) - b_h q') + "
          "end stops beyond |q| = 1, b = 2 zeta sqrt(k), g = grip in [0, 1]; output clamp(q, -1, 1) (docs/paper.md "
          "D13; Table IV stiffness 1000 read as 1/s^2). Continuous, 4 states, integrated by the graph's solver. A "
          "firm grip makes the axis stiff (about 145 rad/s; the end stops 316 rad/s): use CVODE (adams or bdf, "
          "the default tolerances), erk, or RK4 with a step of at most 2 ms (solver.substeps >= 5 at a 0.01 s "
          "base period); docs/paper.md, Blocks. A non-finite target centres the stick; a non-finite hand lets go.",
          std::move(params), factory_of<StickBlock>()};
}

TRELLIS_REGISTER_BLOCK(stick_type());

}  // namespace
}  // namespace trellis
