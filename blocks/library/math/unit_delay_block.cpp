// math.unit_delay: y[k] = u[k-1] at its sample rate; y[0] = initial.

#include "runtime/registry.h"

namespace trellis {
namespace {

class UnitDelayBlock final : public Block {
 public:
  UnitDelayBlock(const Params& p, Declarations& d) : initial_(p.vector("initial")) {
    const int n = static_cast<int>(initial_.size());
    u_ = d.input("u", n, "input", Feedthrough::None);
    y_ = d.output("y", n, "the input of the previous sample hit");
    d.discrete_states(n);
  }
  void initialize() override {
    discrete_state() = Eigen::Map<const Eigen::VectorXd>(initial_.data(), discrete_state().size());
    out(y_) = discrete_state();
  }
  void output(const Tick&) override { out(y_) = discrete_state(); }
  void update(const Tick&) override { discrete_state() = in(u_); }

 private:
  std::vector<double> initial_;
  InputPort u_;
  OutputPort y_;
};

BlockType unit_delay_type() {
  return {"math.unit_delay", "Delays its input by one sample period.",
          "Has no direct feedthrough, so it breaks algebraic loops. Width: the length of 'initial'. Set "
          "sample_time, or it inherits the rate of its input.",
          {param::vector("initial", {0.0}, "", "output before the first update").at_least_size(1)},
          factory_of<UnitDelayBlock>()};
}

TRELLIS_REGISTER_BLOCK(unit_delay_type());

}  // namespace
}  // namespace trellis
