// sources.step: y = initial before step_time, final from step_time on.

#include "runtime/registry.h"

namespace trellis {
namespace {

class StepBlock final : public Block {
 public:
  StepBlock(const Params& p, Declarations& d)
      : step_time_(p.real("step_time")), initial_(p.vector("initial")), final_(p.vector("final")) {
    if (initial_.size() != final_.size())
      throw ParamError("final", "has " + std::to_string(final_.size()) + " elements but 'initial' has " +
                                    std::to_string(initial_.size()));
    y_ = d.output("y", static_cast<int>(initial_.size()), "initial before step_time, final after");
  }
  void output(const Tick& tick) override {
    const std::vector<double>& v = tick.t >= step_time_ ? final_ : initial_;
    out(y_) = Eigen::Map<const Eigen::VectorXd>(v.data(), width(y_));
  }

 private:
  double step_time_;
  std::vector<double> initial_, final_;
  OutputPort y_;
};

BlockType step_type() {
  return {"sources.step",
          "A step from `initial` to `final` at `step_time`.",
          "With the default inherited sample time it runs at the base rate, so the step lands exactly on the first "
          "major step at or after step_time, and the continuous solver is restarted there.",
          {param::real("step_time", 1.0, "s", "time of the step"),
           param::vector("initial", {0.0}, "", "value before the step").at_least_size(1),
           param::vector("final", {1.0}, "", "value from the step on").at_least_size(1)},
          factory_of<StepBlock>()};
}

TRELLIS_REGISTER_BLOCK(step_type());

}  // namespace
}  // namespace trellis
