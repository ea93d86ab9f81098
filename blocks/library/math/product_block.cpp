// math.product: element-wise y = u1 * u2 / u3 ..., operations from a string such as "**/".

#include "runtime/registry.h"

namespace trellis {
namespace {

class ProductBlock final : public Block {
 public:
  ProductBlock(const Params& p, Declarations& d) {
    const std::string& ops = p.text("ops");
    std::vector<InputPort> group;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (ops[i] != '*' && ops[i] != '/') throw ParamError("ops", "must contain only '*' and '/', found '" + ops + "'");
      divide_.push_back(ops[i] == '/');
      inputs_.push_back(d.input("u" + std::to_string(i + 1), kInheritedWidth, ops[i] == '*' ? "factor" : "divisor"));
      group.push_back(inputs_.back());
    }
    y_ = d.output_like("y", inputs_.front(), "the element-wise product");
    d.same_width(group);
  }
  void output(const Tick&) override {
    auto y = out(y_);
    y.setOnes();
    for (std::size_t i = 0; i < inputs_.size(); ++i) {
      if (divide_[i]) y = y.cwiseQuotient(in(inputs_[i]));
      else y = y.cwiseProduct(in(inputs_[i]));
    }
  }

 private:
  std::vector<bool> divide_;
  std::vector<InputPort> inputs_;
  OutputPort y_;
};

BlockType product_type() {
  return {"math.product", "Element-wise product and quotient of its inputs u1, u2, ...",
          "All inputs have the same width. Division by zero follows IEEE arithmetic (inf or NaN).",
          {param::text("ops", "**", "one operation per input: '*' multiplies, '/' divides")},
          factory_of<ProductBlock>()};
}

TRELLIS_REGISTER_BLOCK(product_type());

}  // namespace
}  // namespace trellis
