#include "runtime/settings_reader.h"

#include "runtime/param_convert.h"
#include "runtime/text_util.h"
#include "runtime/yaml_util.h"

namespace trellis {
namespace {

// What a missing required setting reads as, so that a caller that ignored the sink still gets its kind.
ParamValue placeholder(ParamKind kind) {
  switch (kind) {
    case ParamKind::Real: return 0.0;
    case ParamKind::Integer: return std::int64_t{0};
    case ParamKind::Boolean: return false;
    case ParamKind::Vector: return std::vector<double>{};
    case ParamKind::Matrix: return Eigen::MatrixXd();
    case ParamKind::Text:
    case ParamKind::Choice:
    case ParamKind::Path: return std::string();
    case ParamKind::Table: return TableRows{};
  }
  return 0.0;
}

}  // namespace

void check_keys(const YAML::Node& map, const std::string& file, const std::set<std::string>& allowed,
                const std::string& where, DiagnosticSink& sink) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (allowed.count(key)) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    sink.error(loc_of(it->first, file), "unknown key '" + excerpt(key) + "' in " + where + " (expected one of: " + list + ")");
  }
}

Params read_settings(const YAML::Node& map, const std::string& file, const std::vector<ParamSpec>& specs,
                     const std::set<std::string>& caller_keys, const std::string& where, DiagnosticSink& sink) {
  std::vector<ParamValue> values;
  if (!map.IsMap()) {
    sink.error(loc_of(map, file), where + " must be a map, found " + yaml_type_name(map));
    for (const ParamSpec& spec : specs) values.push_back(spec.default_value.value_or(placeholder(spec.kind)));
    return Params(&specs, std::move(values));
  }
  std::set<std::string> allowed = caller_keys;
  for (const ParamSpec& spec : specs) allowed.insert(spec.name);
  check_keys(map, file, allowed, where, sink);
  for (const ParamSpec& spec : specs) {
    const YAML::Node node = map[spec.name];
    if (!node) {
      if (spec.is_required()) sink.error(loc_of(map, file), where + " needs '" + spec.name + "': " + spec.doc);
      values.push_back(spec.default_value.value_or(placeholder(spec.kind)));
      continue;
    }
    std::string why;
    const std::optional<ParamValue> v = convert_param(spec, ValueSpec{node, loc_of(node, file)}, why);
    if (!v) sink.error(loc_of(node, file), why);
    values.push_back(v ? *v : spec.default_value.value_or(placeholder(spec.kind)));
  }
  return Params(&specs, std::move(values));
}

}  // namespace trellis
