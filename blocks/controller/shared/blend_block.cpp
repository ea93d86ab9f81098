// shared.blend: human command and intent, Eqs. (36)-(38) (open point 4: docs/paper.md D12), and the exponential
// blend of human and automatic input, Eqs. (39)-(41); default k_s: docs/paper.md D17.

#include "blocks/controller/shared/blend.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

constexpr double kDefaultKs = 50.0;  // docs/paper.md D17: Table III's 5 on normalised stick errors only slows

laws::HumanInputMode mode_of(const std::string& s) {
  if (s == "stick_velocity_human_gains") return laws::HumanInputMode::stick_velocity_human_gains;
  if (s == "printed_error") return laws::HumanInputMode::printed_error;
  return laws::HumanInputMode::stick_velocity;
}

class BlendBlock final : public Block {
 public:
  BlendBlock(const Params& p, Declarations& d) {
    read_fields(p, human_);
    human_.mode = mode_of(p.text("human_command"));
    read_fields(p, map_);
    throw_first(human_.validate());
    mapped_ = d.input("mapped", 2, "force-feedback target [u_m, r_m] of Eqs. (34)-(35)");
    stick_ = d.input("stick", 2, "measured stick position [u_joy, r_joy]");
    u_a_ = d.input("u_a", 2, "automatic command [u (m/s), r (rad/s)], Eq. (33)");
    u_ = d.output("u", 2, "blended command [u (m/s), r (rad/s)], Eq. (39)");
    V_h_ = d.output("V_h", 2, "human intent [V_hx, V_hpsi] of Eqs. (37), (38)");
    weights_ = d.output("weights", 2, "automatic shares [e^{-V_hx}, e^{-V_hpsi}] = [K_cx, K_cpsi] of Eqs. (40), (41)");
    u_h_ = d.output("u_h", 2, "human command [u_h (m/s), r_h (rad/s)] of Eq. (36) in the chosen human_command mode");
  }

  void output(const Tick&) override {
    const auto m = in<2>(mapped_);
    const auto s = in<2>(stick_);
    const auto a = in<2>(u_a_);
    const laws::SharedControlOutput r = laws::shared_control(
        laws::VelocityCommand{a[0], a[1]}, laws::StickPosition{m[0], m[1]}, laws::StickPosition{s[0], s[1]}, human_, map_);
    out<2>(u_) = Eigen::Vector2d(r.u.u, r.u.r);
    out<2>(V_h_) = Eigen::Vector2d(r.intent.V_hx, r.intent.V_hpsi);
    out<2>(weights_) = Eigen::Vector2d(r.weights.K_cx, r.weights.K_cpsi);
    out<2>(u_h_) = Eigen::Vector2d(r.u_h.u, r.u_h.r);
  }

 private:
  laws::HumanInputParams human_;
  laws::JoystickMapParams map_;
  InputPort mapped_, stick_, u_a_;
  OutputPort u_, V_h_, weights_, u_h_;
};

BlockType blend_type() {
  std::vector<ParamSpec> params;
  laws::HumanInputParams defaults;
  defaults.k_s = kDefaultKs;
  append_param_specs(params, defaults);
  append_param_specs<laws::JoystickMapParams>(params);
  params.push_back(param::choice(
      "human_command", "stick_velocity", {"stick_velocity", "stick_velocity_human_gains", "printed_error"},
      "what u_h of Eq. (36) is: stick_velocity = [k_jx u_joy, k_jpsi r_joy], the velocity the stick position stands "
      "for (a stick at rest means stop); stick_velocity_human_gains = [k_hx u_joy, k_hpsi r_joy]; printed_error = "
      "[k_hx (u_m - u_joy), k_hpsi (r_m - r_joy)] as printed, which drives on when the stick is held at rest (D12)"));
  return {"shared.blend",
          "Human command and intent (36)-(38) and exponential blending (39)-(41) of human and automatic input.",
          "x~_h = u_m - u_joy, psi~_h = r_m - r_joy; V_hx = k_s x~_h^2 / 2, V_hpsi = k_s psi~_h^2 / 2 (Eqs. (37), "
          "(38)); u = (1 - e^{-V_hx}) u_h + e^{-V_hx} u_a per axis (Eqs. (39)-(41)). A released stick that follows its "
          "target gives u = u_a exactly. k_hx, k_hpsi are used only by the two non-default human_command modes; "
          "k_jx, k_jpsi must equal those of shared.joystick_map. Default k_s = 50, not Table III's 5: with normalised "
          "stick errors, k_s = 5 keeps e^{-V} >= 0.08 and an operator holding the stick at rest only slows the robot "
          "(docs/paper.md D17). Stateless; NaN passes through.",
          std::move(params), factory_of<BlendBlock>()};
}

TRELLIS_REGISTER_BLOCK(blend_type());

}  // namespace
}  // namespace trellis
