// sources.clock: y = t.

#include "runtime/registry.h"

namespace trellis {
namespace {

class ClockBlock final : public Block {
 public:
  ClockBlock(const Params&, Declarations& d) { y_ = d.output("t", 1, "simulation time [s]"); }
  void output(const Tick& tick) override { out(y_)[0] = tick.t; }

 private:
  OutputPort y_;
};

BlockType clock_type() {
  return {"sources.clock", "The simulation time.", "Outputs t in seconds at its sample hits (the base rate unless set).",
          {}, factory_of<ClockBlock>()};
}

TRELLIS_REGISTER_BLOCK(clock_type());

}  // namespace
}  // namespace trellis
