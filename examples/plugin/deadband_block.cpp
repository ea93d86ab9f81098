// example.deadband, a block in a plugin: y = 0 where |u| <= width, else u moved toward 0 by width, element-wise
// (a stick's dead zone without the jump at its edge). Built outside trellis against the installed package
// (CMakeLists.txt here), loaded by `trellis` from a graph's plugins: list or TRELLIS_PLUGINS.

#include <cmath>

#include "runtime/plugin.h"

namespace example {
namespace {

using namespace trellis;

// y = sign(u) max(|u| - width, 0)
double deadbanded(double u, double width) { return std::copysign(std::fmax(std::fabs(u) - width, 0.0), u); }

class DeadbandBlock final : public Block {
 public:
  DeadbandBlock(const Params& p, Declarations& d) : width_(p.real("width")) {
    u_ = d.input("u", kInheritedWidth, "the signal");
    y_ = d.output_like("y", u_, "the signal with its dead zone removed");
  }
  void output(const Tick&) override {
    const auto u = in(u_);
    auto y = out(y_);
    for (Eigen::Index i = 0; i < u.size(); ++i) y[i] = deadbanded(u[i], width_);
  }

 private:
  double width_;
  InputPort u_;
  OutputPort y_;
};

BlockType deadband_type() {
  return {"example.deadband",
          "Removes a dead zone around 0 (an example plugin block).",
          "y = sign(u) max(|u| - width, 0) element-wise: inputs within width of 0 give 0, larger ones are moved "
          "toward 0 by width, so that the output is continuous.",
          {param::real("width", 0.1, "", "half width of the dead zone, in units of the signal").in(Interval::at_least(0))},
          factory_of<DeadbandBlock>()};
}

}  // namespace
}  // namespace example

TRELLIS_PLUGIN_BLOCKS(example::deadband_type());
