// A plugin that lists a type another plugin (the example plugin, examples/plugin) registers.
#include "runtime/plugin.h"

namespace {

using namespace trellis;

class Zero final : public Block {
 public:
  Zero(const Params&, Declarations& d) { y_ = d.output("y", 1, "0"); }
  void output(const Tick&) override { out(y_).setZero(); }

 private:
  OutputPort y_;
};

}  // namespace

TRELLIS_PLUGIN_BLOCKS(BlockType{"example.deadband", "0", "y = 0", {}, factory_of<Zero>()});
