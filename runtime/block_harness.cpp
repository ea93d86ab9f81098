#include "runtime/block_harness.h"

#include <algorithm>
#include <stdexcept>

#include "runtime/diagnostics.h"
#include "runtime/param_convert.h"
#include "runtime/yaml_util.h"

namespace trellis {

BlockHarness::BlockHarness(const std::string& type, const std::string& params_yaml, HarnessOptions options) {
  const std::string source = "params of " + type;
  type_ = Registry::global().find(type);
  if (type_ == nullptr) throw GraphError({source, 0, 0}, "unknown block type '" + type + "'");
  YAML::Node given;
  try {
    given = YAML::Load(params_yaml);
  } catch (const YAML::Exception& e) {
    throw GraphError({source, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
  DiagnosticSink sink;
  if (given.IsMap()) {
    for (auto it = given.begin(); it != given.end(); ++it) {
      const std::string name = it->first.Scalar();
      bool declared = false;
      for (const auto& p : type_->params) declared = declared || p.name == name;
      if (!declared) sink.error(loc_of(it->first, source), "block type '" + type + "' has no parameter '" + name + "'");
    }
  }
  for (const ParamSpec& p : type_->params) {
    const YAML::Node v = given.IsMap() ? given[p.name] : YAML::Node();
    if (!v) {
      if (p.is_required()) sink.error({source, 0, 0}, "needs parameter '" + p.name + "': " + p.describe_expected());
      values_.push_back(p.default_value.value_or(ParamValue{0.0}));
      continue;
    }
    std::string why;
    if (auto value = convert_param(p, {v, loc_of(v, source)}, why)) values_.push_back(*value);
    else {
      sink.error(loc_of(v, source), why);
      values_.emplace_back(0.0);
    }
  }
  sink.throw_if_any();
  params_ = Params(&type_->params, values_);
  try {
    block_ = type_->make(params_, decl_);
  } catch (const ParamError& e) {
    throw GraphError({source, 0, 0}, (e.param().empty() ? "" : "parameter '" + e.param() + "': ") + e.what());
  }

  const int n_in = static_cast<int>(decl_.inputs().size());
  const int n_out = static_cast<int>(decl_.outputs().size());
  BlockBinding::size_ports(*block_, n_in, n_out);
  std::vector<int> in_width(n_in);
  for (int i = 0; i < n_in; ++i) {
    const InputDecl& in = decl_.inputs()[i];
    const bool unwired =
        std::find(options.unconnected.begin(), options.unconnected.end(), in.name) != options.unconnected.end();
    if (unwired && !in.optional) throw std::invalid_argument("input '" + in.name + "' is not optional: it must be wired");
    in_width[i] = in.width;
    if (in.width == kInheritedWidth) {
      const auto w = options.input_widths.find(in.name);
      if (w != options.input_widths.end()) in_width[i] = w->second;
      else if (unwired) in_width[i] = 0;  // as in a graph: an absent optional input of inherited width is 0 wide
      else throw std::invalid_argument("input '" + in.name + "' has an inherited width: give it in input_widths");
    }
    inputs_.emplace_back(in_width[i], 0.0);
    BlockBinding::bind_input(*block_, i, inputs_.back().data(), in_width[i], !unwired);
  }
  outputs_.reserve(n_out);
  for (int o = 0; o < n_out; ++o) {
    const OutputDecl& out = decl_.outputs()[o];
    const int w = out.width_of_input >= 0 ? in_width[out.width_of_input] : out.width;
    outputs_.emplace_back(w, 0.0);
    BlockBinding::bind_output(*block_, o, outputs_.back().data(), w);
  }
  xc_.assign(decl_.continuous_states(), 0.0);
  dxc_.assign(decl_.continuous_states(), 0.0);
  xd_.assign(decl_.discrete_states_of_input() >= 0 ? in_width[decl_.discrete_states_of_input()] : decl_.discrete_states(),
             0.0);
  BlockBinding::bind_states(*block_, xc_.data(), dxc_.data(), static_cast<int>(xc_.size()), xd_.data(),
                            static_cast<int>(xd_.size()));
  BlockBinding::bind_timing(*block_, options.period, options.seed);
  BlockBinding::bind_name(*block_, type);
}

BlockHarness::~BlockHarness() = default;

int BlockHarness::input_index(const std::string& name) const {
  for (std::size_t i = 0; i < decl_.inputs().size(); ++i)
    if (decl_.inputs()[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("block type '" + type_->name + "' has no input '" + name + "'");
}

int BlockHarness::output_index(const std::string& name) const {
  for (std::size_t i = 0; i < decl_.outputs().size(); ++i)
    if (decl_.outputs()[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("block type '" + type_->name + "' has no output '" + name + "'");
}

void BlockHarness::set_input(const std::string& name, const std::vector<double>& value) {
  std::vector<double>& in = inputs_[input_index(name)];
  if (value.size() != in.size())
    throw std::invalid_argument("input '" + name + "' is " + std::to_string(in.size()) + " wide, got " +
                                std::to_string(value.size()) + " values");
  std::copy(value.begin(), value.end(), in.begin());
}

Eigen::VectorXd BlockHarness::output(const std::string& name) const {
  const std::vector<double>& out = outputs_[output_index(name)];
  return Eigen::Map<const Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size()));
}

Eigen::VectorXd BlockHarness::derivatives(double t) {
  block_->derivatives(Tick{t, 0, false});
  return Eigen::Map<const Eigen::VectorXd>(dxc_.data(), static_cast<Eigen::Index>(dxc_.size()));
}

}  // namespace trellis
