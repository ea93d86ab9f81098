// shared.joystick_map: the automatic command mapped onto the normalised joystick axes, Eqs. (34)-(35) (D11).

#include "blocks/controller/shared/joystick_map.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class JoystickMapBlock final : public Block {
 public:
  JoystickMapBlock(const Params& p, Declarations& d) {
    read_fields(p, params_);
    params_.clamp = p.boolean("clamp");
    u_a_ = d.input("u_a", 2, "automatic command [u (m/s), r (rad/s)], Eq. (33)");
    mapped_ = d.output("mapped", 2, "[u_m, r_m] = [u / k_jx, r / k_jpsi] (normalised, [-1, 1] when clamped): the "
                                    "force-feedback target of the stick");
    saturated_ = d.output("saturated", 1, "1 when the unclamped value was outside [-1, 1] on some axis");
  }

  void output(const Tick&) override {
    const auto u = in<2>(u_a_);
    const laws::MappedCommand m = laws::map_to_joystick(laws::VelocityCommand{u[0], u[1]}, params_);
    out<2>(mapped_) = Eigen::Vector2d(m.target.pitch, m.target.roll);
    out(saturated_)[0] = m.saturated ? 1.0 : 0.0;
  }

 private:
  laws::JoystickMapParams params_;
  InputPort u_a_;
  OutputPort mapped_, saturated_;
};

BlockType joystick_map_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::JoystickMapParams>(params);
  params.push_back(param::boolean("clamp", true,
                                  "clamp u_m, r_m to [-1, 1], where the stick's end stops are (docs/paper.md D11)"));
  return {"shared.joystick_map",
          "Maps the automatic command onto the joystick axes, Eqs. (34)-(35).",
          "u_m = u_a / k_jx (pitch), r_m = r_a / k_jpsi (roll), clamped to [-1, 1] by default: an unclamped target "
          "beyond the end stop would leave a stick error that the blend reads as human intent (D11). Table IV: "
          "k_jx = 1.5 m/s, k_jpsi = 2 rad/s. Stateless; NaN passes through.",
          std::move(params), factory_of<JoystickMapBlock>()};
}

TRELLIS_REGISTER_BLOCK(joystick_map_type());

}  // namespace
}  // namespace trellis
