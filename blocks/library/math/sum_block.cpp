// math.sum: y = s1 u1 + s2 u2 + ..., signs from a string such as "+-".

#include "runtime/registry.h"

namespace trellis {
namespace {

class SumBlock final : public Block {
 public:
  SumBlock(const Params& p, Declarations& d) {
    const std::string& signs = p.text("signs");
    std::vector<InputPort> group;
    for (std::size_t i = 0; i < signs.size(); ++i) {
      if (signs[i] != '+' && signs[i] != '-')
        throw ParamError("signs", "must contain only '+' and '-', found '" + signs + "'");
      signs_.push_back(signs[i] == '+' ? 1.0 : -1.0);
      inputs_.push_back(d.input("u" + std::to_string(i + 1), kInheritedWidth, std::string("input with sign ") + signs[i]));
      group.push_back(inputs_.back());
    }
    y_ = d.output_like("y", inputs_.front(), "the signed sum");
    d.same_width(group);
  }
  void output(const Tick&) override {
    auto y = out(y_);
    y = signs_[0] * in(inputs_[0]);
    for (std::size_t i = 1; i < inputs_.size(); ++i) y += signs_[i] * in(inputs_[i]);
  }

 private:
  std::vector<double> signs_;
  std::vector<InputPort> inputs_;
  OutputPort y_;
};

BlockType sum_type() {
  ParamSpec signs = param::text("signs", "++", "one sign per input, e.g. \"+-\" for u1 - u2");
  return {"math.sum", "Element-wise signed sum of its inputs u1, u2, ...",
          "All inputs have the same width, which the output takes.", {signs}, factory_of<SumBlock>()};
}

TRELLIS_REGISTER_BLOCK(sum_type());

}  // namespace
}  // namespace trellis
