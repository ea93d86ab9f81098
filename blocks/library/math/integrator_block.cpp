// math.integrator: continuous, x' = u, y = x.

#include "runtime/registry.h"

namespace trellis {
namespace {

class IntegratorBlock final : public Block {
 public:
  IntegratorBlock(const Params& p, Declarations& d) : x0_(p.vector("x0")) {
    const int n = static_cast<int>(x0_.size());
    u_ = d.input("u", n, "rate of change", Feedthrough::None);
    y_ = d.output("y", n, "the integral");
    d.continuous_states(n);
    d.sample_time(SampleTime::continuous(), /*user_may_override=*/false);
  }
  void initialize() override { state() = Eigen::Map<const Eigen::VectorXd>(x0_.data(), state().size()); }
  void output(const Tick&) override { out(y_) = state(); }
  void derivatives(const Tick&) override { derivative() = in(u_); }

 private:
  std::vector<double> x0_;
  InputPort u_;
  OutputPort y_;
};

BlockType integrator_type() {
  return {"math.integrator", "Continuous integrator: y(t) = x0 + integral of u.",
          "Its width is the length of x0. Integrated by the graph's solver (solver.type: cvode, erk or rk4).",
          {param::vector("x0", {0.0}, "", "initial value").at_least_size(1)}, factory_of<IntegratorBlock>()};
}

TRELLIS_REGISTER_BLOCK(integrator_type());

}  // namespace
}  // namespace trellis
