// sources.sine: y = bias + amplitude * sin(2 pi frequency t + phase), element-wise.

#include <cmath>
#include <numbers>

#include "runtime/registry.h"

namespace trellis {
namespace {

class SineBlock final : public Block {
 public:
  SineBlock(const Params& p, Declarations& d)
      : amplitude_(p.vector("amplitude")), frequency_(p.vector("frequency")), phase_(p.vector("phase")),
        bias_(p.vector("bias")) {
    const std::size_t n = amplitude_.size();
    const std::pair<const char*, std::vector<double>*> broadcast[] = {
        {"frequency", &frequency_}, {"phase", &phase_}, {"bias", &bias_}};
    for (const auto& [name, v] : broadcast) {
      if (v->size() == 1 && n > 1) v->assign(n, v->front());
      if (v->size() != n)
        throw ParamError(name, "has " + std::to_string(v->size()) + " elements; give 1 or as many as 'amplitude' (" +
                                   std::to_string(n) + ")");
    }
    y_ = d.output("y", static_cast<int>(n), "the sine wave");
  }
  void output(const Tick& tick) override {
    auto y = out(y_);
    for (int i = 0; i < y.size(); ++i)
      y[i] = bias_[i] + amplitude_[i] * std::sin(2.0 * std::numbers::pi * frequency_[i] * tick.t + phase_[i]);
  }

 private:
  std::vector<double> amplitude_, frequency_, phase_, bias_;
  OutputPort y_;
};

BlockType sine_type() {
  return {"sources.sine",
          "A sine wave (one per element).",
          "y_i = bias_i + amplitude_i sin(2 pi frequency_i t + phase_i). frequency, phase and bias may have one "
          "element, which applies to all. Inherited sample time means the base rate; set sample_time: continuous "
          "for a smooth input to the continuous solver.",
          {param::vector("amplitude", {1.0}, "", "amplitude").at_least_size(1),
           param::vector("frequency", {1.0}, "Hz", "frequency").at_least_size(1),
           param::vector("phase", {0.0}, "rad", "phase at t = 0").at_least_size(1),
           param::vector("bias", {0.0}, "", "offset").at_least_size(1)},
          factory_of<SineBlock>()};
}

TRELLIS_REGISTER_BLOCK(sine_type());

}  // namespace
}  // namespace trellis
