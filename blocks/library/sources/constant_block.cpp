// sources.constant: y = value, computed once.

#include "runtime/registry.h"

namespace trellis {
namespace {

class ConstantBlock final : public Block {
 public:
  ConstantBlock(const Params& p, Declarations& d) : value_(p.vector("value")) {
    y_ = d.output("y", static_cast<int>(value_.size()), "the value");
    d.sample_time(SampleTime::constant());
  }
  void output(const Tick&) override { out(y_) = Eigen::Map<const Eigen::VectorXd>(value_.data(), width(y_)); }

 private:
  std::vector<double> value_;
  OutputPort y_;
};

BlockType constant_type() {
  return {"sources.constant",
          "A constant vector.",
          "Outputs `value` (its length is the output width). Its sample time is constant: computed once, before "
          "tick 0.",
          {param::vector("value", {0.0}, "", "the output value").at_least_size(1)},
          factory_of<ConstantBlock>()};
}

TRELLIS_REGISTER_BLOCK(constant_type());

}  // namespace
}  // namespace trellis
