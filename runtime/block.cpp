#include "runtime/block.h"

namespace trellis {

InputPort Declarations::input(std::string name, int width, std::string doc, Feedthrough ft) {
  inputs_.push_back({std::move(name), width, ft, false, std::move(doc)});
  return InputPort{static_cast<int>(inputs_.size()) - 1};
}

InputPort Declarations::optional_input(std::string name, int width, std::string doc, Feedthrough ft) {
  inputs_.push_back({std::move(name), width, ft, true, std::move(doc)});
  return InputPort{static_cast<int>(inputs_.size()) - 1};
}

OutputPort Declarations::output(std::string name, int width, std::string doc) {
  outputs_.push_back({std::move(name), width, -1, std::move(doc)});
  return OutputPort{static_cast<int>(outputs_.size()) - 1};
}

OutputPort Declarations::output_like(std::string name, InputPort same_width_as, std::string doc) {
  outputs_.push_back({std::move(name), kInheritedWidth, same_width_as.index, std::move(doc)});
  return OutputPort{static_cast<int>(outputs_.size()) - 1};
}

namespace {
int expected_width(const SignalLayout& expected) {
  return expected.fields.empty() || !expected.records.empty() ? expected.width() : kInheritedWidth;
}
}  // namespace

InputPort Declarations::input(std::string name, SignalLayout expected, std::string doc, Feedthrough ft) {
  const int width = expected_width(expected);
  inputs_.push_back({std::move(name), width, ft, false, std::move(doc), std::move(expected)});
  return InputPort{static_cast<int>(inputs_.size()) - 1};
}

InputPort Declarations::optional_input(std::string name, SignalLayout expected, std::string doc, Feedthrough ft) {
  const int width = expected_width(expected);
  inputs_.push_back({std::move(name), width, ft, true, std::move(doc), std::move(expected)});
  return InputPort{static_cast<int>(inputs_.size()) - 1};
}

OutputPort Declarations::output(std::string name, SignalLayout layout, std::string doc) {
  const int width = layout.width();
  outputs_.push_back({std::move(name), width, -1, std::move(doc), std::move(layout)});
  return OutputPort{static_cast<int>(outputs_.size()) - 1};
}

void BlockBinding::size_ports(Block& b, int inputs, int outputs) {
  b.io_.in.assign(inputs, nullptr);
  b.io_.in_width.assign(inputs, 0);
  b.io_.in_connected.assign(inputs, false);
  b.io_.in_layout.assign(inputs, SignalLayout{});
  b.io_.out.assign(outputs, nullptr);
  b.io_.out_width.assign(outputs, 0);
}

void BlockBinding::bind_input(Block& b, int index, const double* data, int width, bool connected) {
  b.io_.in[index] = data;
  b.io_.in_width[index] = width;
  b.io_.in_connected[index] = connected;
}

void BlockBinding::bind_input_layout(Block& b, int index, SignalLayout layout) {
  b.io_.in_layout[index] = std::move(layout);
}

void BlockBinding::bind_output(Block& b, int index, double* data, int width) {
  b.io_.out[index] = data;
  b.io_.out_width[index] = width;
}

void BlockBinding::bind_states(Block& b, double* xc, double* dxc, int nxc, double* xd, int nxd) {
  b.io_.xc = xc;
  b.io_.dxc = dxc;
  b.io_.nxc = nxc;
  b.io_.xd = xd;
  b.io_.nxd = nxd;
}

void BlockBinding::bind_name(Block& b, std::string name) { b.io_.name = std::move(name); }

void BlockBinding::bind_timing(Block& b, double period, std::uint64_t seed) {
  b.io_.period = period;
  b.io_.seed = seed;
}

}  // namespace trellis
