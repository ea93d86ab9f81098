// math.mux and math.demux: concatenate inputs into one vector, and split one vector into parts.

#include "runtime/checked_int.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

// The widths (each in [1, 1e6] by the parameter's range), checked to be whole and to sum to a width that an int
// holds; their sum in `total`.
std::vector<int> widths_of(const Params& p, int& total) {
  std::vector<int> widths;
  total = 0;
  for (double w : p.vector("widths")) {
    if (w != static_cast<int>(w)) throw ParamError("widths", "must be whole numbers");
    widths.push_back(static_cast<int>(w));
    const auto sum = checked_add(total, widths.back());
    if (!sum) throw ParamError("widths", "sum to more elements than a port can hold");
    total = *sum;
  }
  return widths;
}

class MuxBlock final : public Block {
 public:
  MuxBlock(const Params& p, Declarations& d) {
    int total = 0;
    for (int w : widths_of(p, total))
      inputs_.push_back(d.input("u" + std::to_string(inputs_.size() + 1), w, "part " + std::to_string(inputs_.size() + 1)));
    y_ = d.output("y", total, "the inputs, one after the other");
  }
  void output(const Tick&) override {
    auto y = out(y_);
    int at = 0;
    for (const InputPort u : inputs_) {
      y.segment(at, width(u)) = in(u);
      at += width(u);
    }
  }

 private:
  std::vector<InputPort> inputs_;
  OutputPort y_;
};

class DemuxBlock final : public Block {
 public:
  DemuxBlock(const Params& p, Declarations& d) {
    int total = 0;
    for (int w : widths_of(p, total))
      outputs_.push_back(d.output("y" + std::to_string(outputs_.size() + 1), w, "part " + std::to_string(outputs_.size() + 1)));
    u_ = d.input("u", total, "the vector to split");
  }
  void output(const Tick&) override {
    const auto u = in(u_);
    int at = 0;
    for (const OutputPort y : outputs_) {
      out(y) = u.segment(at, width(y));
      at += width(y);
    }
  }

 private:
  InputPort u_;
  std::vector<OutputPort> outputs_;
};

ParamSpec widths_param(const char* doc) {
  return param::vector("widths", {1.0, 1.0}, "", doc).at_least_size(1).in(Interval::closed(1, 1e6));
}

TRELLIS_REGISTER_BLOCK((BlockType{"math.mux", "Concatenates inputs u1, u2, ... into y.",
                                  "Input i has widths[i] elements; y has their sum.",
                                  {widths_param("width of each input")}, factory_of<MuxBlock>()}));
TRELLIS_REGISTER_BLOCK((BlockType{"math.demux", "Splits u into outputs y1, y2, ...",
                                  "Output i has widths[i] elements; u has their sum. (A wire can also select "
                                  "elements directly: 'block.port[1:3]'.)",
                                  {widths_param("width of each output")}, factory_of<DemuxBlock>()}));

}  // namespace
}  // namespace trellis
