// consumer.offset, a block of the consumer project's own: y = u + offset. It registers itself like a built-in
// block (TRELLIS_REGISTER_BLOCK), from an object file of the consumer's program.
#include "runtime/registry.h"

namespace consumer {
namespace {

using namespace trellis;

class OffsetBlock final : public Block {
 public:
  OffsetBlock(const Params& p, Declarations& d) : offset_(p.real("offset")) {
    u_ = d.input("u", kInheritedWidth, "the signal");
    y_ = d.output_like("y", u_, "u + offset");
  }
  void output(const Tick&) override { out(y_) = in(u_).array() + offset_; }

 private:
  double offset_;
  InputPort u_;
  OutputPort y_;
};

BlockType offset_type() {
  return {"consumer.offset", "y = u + offset.", "Adds offset to every element.",
          {param::real("offset", 0.0, "", "what is added")}, factory_of<OffsetBlock>()};
}

TRELLIS_REGISTER_BLOCK(offset_type());

}  // namespace
}  // namespace consumer
