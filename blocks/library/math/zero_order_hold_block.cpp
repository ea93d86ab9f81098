// math.zero_order_hold: samples its input at its sample hits and holds it in between.

#include "runtime/registry.h"

namespace trellis {
namespace {

class ZeroOrderHoldBlock final : public Block {
 public:
  ZeroOrderHoldBlock(const Params&, Declarations& d) {
    u_ = d.input("u", kInheritedWidth, "input");
    y_ = d.output_like("y", u_, "the input at the last sample hit");
  }
  void output(const Tick&) override { out(y_) = in(u_); }

 private:
  InputPort u_;
  OutputPort y_;
};

BlockType zero_order_hold_type() {
  return {"math.zero_order_hold", "Samples and holds its input.",
          "Set its sample_time (e.g. 0.01) to turn a continuous signal into a discrete one: every block it drives "
          "then inherits that rate.",
          {}, factory_of<ZeroOrderHoldBlock>()};
}

TRELLIS_REGISTER_BLOCK(zero_order_hold_type());

}  // namespace
}  // namespace trellis
