// reference.time_scale: the time parameter h of the reference and its rate epsilon, Eqs. (42)-(43), with the
// speed-up case of open point 5 (docs/paper.md D14). Discrete: epsilon and h are computed in update(), so that
// the error input has no direct feedthrough and the loop h -> reference -> error -> time scale is not algebraic.

#include <cmath>
#include <stdexcept>

#include "blocks/controller/reference/time_scaling.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class TimeScaleBlock final : public Block {
 public:
  TimeScaleBlock(const Params& p, Declarations& d)
      : enabled_(p.boolean("enabled")),
        reference_frame_(p.text("frame") == "reference"),
        h0_(p.real("h0")),
        tolerance_(p.real("active_tolerance")) {
    read_fields(p, params_);
    params_.mode = p.text("mode") == "printed" ? laws::SpeedUpMode::printed : laws::SpeedUpMode::lead_aware;
    throw_first(params_.validate());
    error_ = d.input("error", 3, "body-frame tracking error [x~_b (m), y~_b (m), psi~_b (rad)] of Eq. (7)",
                     Feedthrough::None);
    h_ = d.output("h", 1, "time parameter h_k of Eq. (42) [s]; never decreases");
    epsilon_ = d.output("epsilon", 1, "epsilon by which h reached h_k: h_k = h_{k-1} + epsilon T (Eqs. (42), (43))");
    active_ = d.output("active", 1, "1 while |epsilon - 1| > active_tolerance (time scaling acts), else 0");
    d.discrete_states(2);  // [h, epsilon]
  }

  void check() const override {
    if (!(sample_period() > 0.0))
      throw std::invalid_argument(
          "reference.time_scale needs a periodic sample time (it advances h by epsilon T each period); give the "
          "block a 'sample_time' or drive it from a periodic block such as a math.zero_order_hold of the pose");
  }

  void initialize() override {
    auto x = discrete_state();
    x[0] = h0_;
    x[1] = 1.0;
    write();
  }

  void output(const Tick&) override { write(); }

  void update(const Tick&) override {
    auto x = discrete_state();
    double eps = 1.0;
    if (enabled_) {
      const auto e = in<3>(error_);
      laws::BodyError err{e[0], e[1], e[2]};
      if (reference_frame_) {  // rotate by -psi~: the error seen along the reference (same norm)
        const double c = std::cos(e[2]), s = std::sin(e[2]);
        err = laws::BodyError{c * e[0] + s * e[1], -s * e[0] + c * e[1], e[2]};
      }
      eps = laws::time_scale_factor(err, params_);
      if (!std::isfinite(eps)) eps = 0.0;  // unknown error: freeze the reference
    }
    x[1] = eps;
    x[0] = laws::advance_time_parameter(x[0], eps, sample_period());
  }

 private:
  void write() {
    const auto x = discrete_state();
    out(h_)[0] = x[0];
    out(epsilon_)[0] = x[1];
    out(active_)[0] = std::abs(x[1] - 1.0) > tolerance_ ? 1.0 : 0.0;
  }

  laws::TimeScalingParams params_;
  bool enabled_, reference_frame_;
  double h0_, tolerance_;
  InputPort error_;
  OutputPort h_, epsilon_, active_;
};

BlockType time_scale_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::TimeScalingParams>(params);
  params.push_back(param::choice("mode", "lead_aware", {"lead_aware", "printed"},
                                 "lead_aware: Eq. (43) while the reference is ahead, speed-up to eps_max while the "
                                 "robot is ahead (open point 5); printed: Eq. (43) of ||e|| everywhere"));
  params.push_back(param::choice("frame", "reference", {"reference", "body"},
                                 "frame in which 'ahead' is judged: reference (error rotated by -psi~, so a robot "
                                 "facing the wrong way is not mistaken for one ahead) or body (x~_b as printed)"));
  params.push_back(param::boolean("enabled", true, "false: epsilon = 1 always, h advances at rate 1 (Exp 1A)"));
  params.push_back(param::real("h0", 0.0, "s", "initial time parameter h_0"));
  params.push_back(param::real("active_tolerance", 1e-3, "", "epsilon counts as active when |epsilon - 1| exceeds this")
                       .in(Interval{0.0, 1.0, true, true}));
  return {"reference.time_scale",
          "Reference time scaling h, epsilon of Eqs. (42)-(43), with the speed-up case (open point 5).",
          "At each sample hit k the outputs are h_k and the epsilon that brought h there; in update() epsilon_k = "
          "epsilon(error_k) (Eq. (43), lead_aware speed-up for a robot ahead of the reference, bounded by eps_max) "
          "and h_{k+1} = h_k + epsilon_k T (Eq. (42)), T the block's sample period; h never decreases. The error "
          "input has no direct feedthrough, so h can drive the reference whose error feeds back here; the price is "
          "that the epsilon output (the feed-forward scale of reference.waypoints) is the rate of the last period, "
          "one sample behind the error. A non-finite error freezes the reference (epsilon = 0). The block needs a "
          "periodic rate (inherited from its input, or its own sample_time). Initial epsilon: 1.",
          std::move(params), factory_of<TimeScaleBlock>()};
}

TRELLIS_REGISTER_BLOCK(time_scale_type());

}  // namespace
}  // namespace trellis
