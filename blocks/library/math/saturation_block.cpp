// math.saturation: y = min(max(u, lower), upper), element-wise.

#include <algorithm>

#include "runtime/registry.h"

namespace trellis {
namespace {

class SaturationBlock final : public Block {
 public:
  SaturationBlock(const Params& p, Declarations& d) : lower_(p.vector("lower")), upper_(p.vector("upper")) {
    if (lower_.size() != upper_.size())
      throw ParamError("upper", "has " + std::to_string(upper_.size()) + " elements but 'lower' has " +
                                    std::to_string(lower_.size()));
    for (std::size_t i = 0; i < lower_.size(); ++i)
      if (!(lower_[i] <= upper_[i])) throw ParamError("upper", "element " + std::to_string(i) + " is below 'lower'");
    const int width = lower_.size() == 1 ? kInheritedWidth : static_cast<int>(lower_.size());
    u_ = d.input("u", width, "input");
    y_ = d.output_like("y", u_, "u limited to [lower, upper]");
  }
  void output(const Tick&) override {
    const auto u = in(u_);
    auto y = out(y_);
    const bool broadcast = lower_.size() == 1;
    for (int i = 0; i < u.size(); ++i) {
      const std::size_t j = broadcast ? 0 : static_cast<std::size_t>(i);
      y[i] = std::clamp(u[i], lower_[j], upper_[j]);
    }
  }

 private:
  std::vector<double> lower_, upper_;
  InputPort u_;
  OutputPort y_;
};

BlockType saturation_type() {
  return {"math.saturation", "Limits each element to [lower, upper].",
          "lower and upper have one element (for any width) or one per element.",
          {param::vector("lower", {-1.0}, "", "lower limits").at_least_size(1),
           param::vector("upper", {1.0}, "", "upper limits").at_least_size(1)},
          factory_of<SaturationBlock>()};
}

TRELLIS_REGISTER_BLOCK(saturation_type());

}  // namespace
}  // namespace trellis
