// A plugin whose static registration (TRELLIS_REGISTER_BLOCK, run while it is loaded) takes a built-in type's name,
// beside a listed type of its own: the loader refuses the plugin and adds neither.
#include "runtime/plugin.h"

namespace {

using namespace trellis;

class PassThrough final : public Block {
 public:
  PassThrough(const Params&, Declarations& d) {
    u_ = d.input("u", kInheritedWidth, "input");
    y_ = d.output_like("y", u_, "u");
  }
  void output(const Tick&) override { out(y_) = in(u_); }

 private:
  InputPort u_;
  OutputPort y_;
};

BlockType named(const char* name) { return {name, "u", "y = u", {}, factory_of<PassThrough>()}; }

TRELLIS_REGISTER_BLOCK(named("math.gain"));

}  // namespace

TRELLIS_PLUGIN_BLOCKS(named("test.pass_through"));
