// Subsystem parameters: a graph file declares `params:` (name, default, unit, doc, optionally kind and range), its
// blocks take their values as `$name` (in params, sample_time, and the params of an include), and whoever
// includes it sets them (`params: {c: 0.7}`, -p files, --set controller.c=0.7). A value that several blocks share
// is so written once. docs/yaml-reference.md, "Subsystem parameters".
//
// The value is checked where it ends up, by the block parameter's declaration (or the sample-time rules), with
// the error at the place the value was written; a range declared here is checked here, once, and must lie inside
// the ranges of the block parameters it feeds.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "runtime/graph_loader.h"
#include "runtime/registry.h"
#include "runtime/text_util.h"

namespace trellis::loading {
namespace {

const std::set<std::string> kKinds = {"real", "integer", "boolean", "text", "choice", "vector", "matrix", "path",
                                      "sample_time"};

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string range_text(const std::pair<double, double>& r) {
  return "[" + number_text(r.first) + ", " + number_text(r.second) + "]";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

// "controller/map.k_jx" -> {"controller/map", "k_jx"}
std::pair<std::string, std::string> split_target(const std::string& target) {
  const auto dot = target.rfind('.');
  return {target.substr(0, dot), target.substr(dot + 1)};
}

}  // namespace

std::string Loader::param_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix.substr(0, prefix.size() - 1) + "." + name;
}

// `$name` refers to a parameter; `$$text` is the literal text "$text".
std::optional<std::string> Loader::reference_in(const YAML::Node& value) {
  if (!value.IsScalar()) return std::nullopt;
  const std::string& s = value.Scalar();
  if (s.size() < 2 || s[0] != '$' || s[1] == '$') return std::nullopt;
  return s.substr(1);
}

// yaml-cpp's Node::operator= writes through to every Node that shares the same data (a value and the default it
// was copied from): values are replaced by rebinding instead.
void replace_value(std::optional<ValueSpec>& into, const ValueSpec& value) {
  into.reset();
  into.emplace(value);
}

YAML::Node Loader::literal(const YAML::Node& value) {
  if (value.IsScalar() && value.Scalar().rfind("$$", 0) == 0) return YAML::Node(value.Scalar().substr(1));
  return value;
}

std::vector<std::string> Loader::params_of(const std::string& prefix) const {
  const std::string start = param_path(prefix, "");
  std::vector<std::string> names;
  for (const auto& [path, spec] : params_) {
    if (path.rfind(start, 0) == 0 && path.find_first_of("./", start.size()) == std::string::npos)
      names.push_back(path.substr(start.size()));
  }
  return names;
}

void Loader::parse_params(const YAML::Node& params, const std::string& file, const std::string& prefix) {
  if (!params.IsMap()) {
    sink_.error(loc_of(params, file), "'params' declares parameters: 'name: {default, unit, doc}', found " +
                                          std::string(yaml_type_name(params)));
    return;
  }
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string name = it->first.Scalar();
    const SourceLoc at = loc_of(it->first, file);
    const YAML::Node d = it->second;
    const bool plain = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                       std::all_of(name.begin(), name.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                       });
    if (!plain) {
      sink_.error(at, "invalid parameter name '" + excerpt(name) + "' (letters, digits and '_', not starting with a digit)");
      continue;
    }
    if (!d.IsMap()) {
      sink_.error(loc_of(d, file), "parameter '" + name + "' is declared as {default, unit, doc, kind, range}, found " +
                                       std::string(yaml_type_name(d)));
      continue;
    }
    check_keys(d, file, {"default", "unit", "doc", "kind", "range"}, "the declaration of parameter '" + name + "'");
    SubsystemParamSpec p;
    p.path = param_path(prefix, name);
    p.loc = at;
    if (d["default"]) {
      p.default_value = ValueSpec{d["default"], loc_of(d["default"], file)};
      if (reference_in(d["default"]))
        sink_.error(p.default_value->loc, "the default of parameter '" + name + "' is a value, not a reference");
      p.value = p.default_value;
    }
    if (d["unit"]) p.unit = text_of(d["unit"], file, "a unit such as 'm/s' (\"\" for none)");
    if (d["doc"]) p.doc = text_of(d["doc"], file, "a line of documentation");
    if (d["kind"]) {
      p.kind = text_of(d["kind"], file, "a parameter kind");
      if (!p.kind.empty() && !kKinds.count(p.kind)) {
        std::vector<std::string> kinds(kKinds.begin(), kKinds.end());
        sink_.error(loc_of(d["kind"], file), "unknown kind '" + excerpt(p.kind) + "' (expected one of: " + joined(kinds) + ")");
      }
    }
    if (const YAML::Node r = d["range"]) {
      try {
        if (!r.IsSequence() || r.size() != 2) throw YAML::Exception(r.Mark(), "");
        const double lo = r[0].as<double>(), hi = r[1].as<double>();
        if (!(lo <= hi)) throw YAML::Exception(r.Mark(), "");
        p.range = std::make_pair(lo, hi);
      } catch (const YAML::Exception&) {
        sink_.error(loc_of(r, file), "the range of parameter '" + name +
                                         "' is a closed interval [lo, hi] with lo <= hi (.inf for no bound)");
      }
    }
    if (params_.count(p.path) && params_[p.path].loc.file == file) {
      sink_.error(at, "parameter '" + name + "' is declared twice");
      continue;
    }
    params_[p.path] = std::move(p);  // a variant (base:) may declare a parameter of its base anew
  }
}

void Loader::check_params_used(const std::string& file, const std::string& prefix) {
  for (const std::string& name : params_of(prefix)) {
    const SubsystemParamSpec& p = params_.at(param_path(prefix, name));
    if (p.loc.file == file && !used_params_.count(p.path))
      sink_.error(p.loc, "parameter '" + name + "' is declared but nothing in the file refers to it as '$" + name + "'");
  }
}

bool Loader::bind(const std::string& target, const std::string& name, const std::string& prefix, const SourceLoc& at) {
  const std::string path = param_path(prefix, name);
  if (!params_.count(path)) {
    const auto declared = params_of(prefix);
    sink_.error(at, "'$" + name + "' names no parameter of this file (declared in its 'params': " + joined(declared) +
                        ")" + did_you_mean(nearest_names(name, declared)));
    return false;
  }
  used_params_.insert(path);
  if (root_of(path) == target) return true;  // `c: $c` of the parameter itself: nothing changes
  bindings_[target] = path;
  return true;
}

std::string Loader::root_of(const std::string& key) const {
  std::string at = key;
  for (auto it = bindings_.find(at); it != bindings_.end(); it = bindings_.find(at)) at = it->second;
  return at;
}

void Loader::set_param(const std::string& path, const ValueSpec& value, const std::string* scope) {
  const std::string root = root_of(path);
  params_.at(root).element_overrides.clear();  // a whole value replaces what earlier overrides set of its elements
  if (const auto name = reference_in(value.node)) {
    if (scope == nullptr) {
      sink_.error(value.loc, "'$" + *name + "' refers to a parameter of a graph file; -p files and --set give values");
      return;
    }
    bind(root, *name, *scope, value.loc);
    return;
  }
  replace_value(params_.at(root).value, ValueSpec{literal(value.node), value.loc});
}

void Loader::set_param_element(const std::string& path, const ElementSelector& element, const ValueSpec& value) {
  const std::string root = root_of(path);
  params_.at(root).element_overrides.push_back({root, element, ValueSpec{literal(value.node), value.loc}});
}

void Loader::erase_params(const std::string& name) {
  auto inside = [&](const std::string& key) { return key.rfind(name + ".", 0) == 0 || key.rfind(name + "/", 0) == 0; };
  for (auto it = params_.begin(); it != params_.end();) it = inside(it->first) ? params_.erase(it) : std::next(it);
  for (auto it = bindings_.begin(); it != bindings_.end();) it = inside(it->first) ? bindings_.erase(it) : std::next(it);
}

void Loader::resolve_params() {
  // Blocks by name, looked up once per binding (nothing adds or removes blocks from here on).
  block_index_.clear();
  for (BlockSpec& b : g_.blocks) block_index_[b.name] = &b;
  std::set<std::string> reported;
  for (const auto& [target, source] : bindings_) {
    const std::string root = root_of(target);
    SubsystemParamSpec& p = params_.at(root);
    if (!p.value) {
      if (reported.insert(root).second)
        sink_.error(p.loc, "parameter '" + root + "' has no default and was not set (set it in the include's params, "
                           "a -p file or --set " + root + "=VALUE)");
      continue;
    }
    if (const auto sub = params_.find(target); sub != params_.end()) {
      sub->second.from = source;
      replace_value(sub->second.value, *p.value);
      sub->second.element_overrides = p.element_overrides;
      continue;
    }
    const auto [block_name, param] = split_target(target);
    BlockSpec* b = block_named(block_name);
    if (b == nullptr) continue;  // removed by a variant
    b->bound[param] = root;
    for (auto at = bindings_.find(target); at != bindings_.end(); at = bindings_.find(at->second))
      params_.at(at->second).feeds.push_back(target);  // every parameter on the way, for its own kind and range
    if (param == "sample_time") {
      if (!p.element_overrides.empty())
        sink_.error(p.element_overrides.front().value.loc, "override of '" + p.element_overrides.front().path() +
                                                              "': it feeds " + target + ", which has no elements");
      replace_value(b->sample_time, *p.value);
      continue;
    }
    for (auto& [name, v] : b->params) {
      if (name == param) v.node.reset(p.value->node), v.loc = p.value->loc;
    }
    for (ElementOverride e : p.element_overrides) {
      e.param = param;
      b->element_overrides.push_back(std::move(e));
    }
  }
  for (const auto& [path, p] : params_) {
    check_param_declaration(p);
    check_param_range(p);
  }
  for (const auto& [path, p] : params_) g_.parameters.push_back(p);
}

// A declared kind and range must agree with the block parameters the value feeds: both check it.
void Loader::check_param_declaration(const SubsystemParamSpec& p) {
  for (const std::string& target : p.feeds) {
    const auto [block_name, param] = split_target(target);
    if (param == "sample_time") {
      if (!p.kind.empty() && p.kind != "sample_time")
        sink_.error(p.loc, "parameter '" + p.path + "' is declared of kind '" + p.kind + "' but feeds " + target);
      continue;
    }
    const BlockSpec* b = block_named(block_name);
    const BlockType* type = b == nullptr ? nullptr : Registry::global().find(b->type);
    if (type == nullptr) continue;  // the compiler reports an unknown type
    const auto spec = std::find_if(type->params.begin(), type->params.end(), [&](const ParamSpec& s) { return s.name == param; });
    if (spec == type->params.end()) continue;  // and an unknown parameter
    if (!p.kind.empty() && p.kind != to_string(spec->kind))
      sink_.error(p.loc, "parameter '" + p.path + "' is declared of kind '" + p.kind + "' but feeds " + target + ", a " +
                             to_string(spec->kind));
    const bool numeric = spec->kind == ParamKind::Real || spec->kind == ParamKind::Integer ||
                         spec->kind == ParamKind::Vector || spec->kind == ParamKind::Matrix;
    if (p.range && numeric && !(spec->range.contains(p.range->first) && spec->range.contains(p.range->second)))
      sink_.error(p.loc, "the range " + range_text(*p.range) + " of parameter '" + p.path + "' is not inside that of " +
                             target + ", " + spec->range.str());
  }
}

// The declared range, checked once here (the block parameters' own ranges contain it): the value, and each
// element an override set.
void Loader::check_param_range(const SubsystemParamSpec& p) {
  if (!p.range || !p.value) return;
  if (!check_in_param_range(p, p.path, *p.value)) return;
  for (const ElementOverride& e : p.element_overrides)
    if (!check_in_param_range(p, e.path(), e.value)) return;
}

bool Loader::check_in_param_range(const SubsystemParamSpec& p, const std::string& what, const ValueSpec& value) {
  std::vector<YAML::Node> numbers;
  if (value.node.IsSequence()) {
    for (const YAML::Node& n : value.node) numbers.push_back(n);
  } else {
    numbers.push_back(value.node);
  }
  for (const YAML::Node& n : numbers) {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      sink_.error(value.loc, "parameter '" + what + "' has a range, so its value is a number (or a list of "
                             "numbers); found " + (n.IsScalar() ? "'" + excerpt(n.Scalar()) + "'" : yaml_type_name(n)));
      return false;
    }
    if (!(v >= p.range->first && v <= p.range->second)) {
      sink_.error(value.loc, "parameter '" + what + "' = " + number_text(v) + " is out of its range " +
                                 range_text(*p.range) + " (it feeds " + joined(p.feeds) + ")");
      return false;
    }
  }
  return true;
}

// For an override of something that does not exist: what the user most likely meant.
std::string Loader::unknown_target_message(const std::string& key, const std::string& block, const std::string& param) {
  if (instances_.count(block)) {
    const auto declared = params_of(block + "/");
    return "'" + block + "' is a subsystem; name a block inside it, e.g. '" + block + "/<block>." + param +
           "', or one of its parameters (" + joined(declared) + ")" + did_you_mean(nearest_names(param, declared));
  }
  std::vector<std::string> names;
  for (const auto& b : g_.blocks) names.push_back(b.name);
  for (const auto& [instance, exports] : instances_) names.push_back(instance);
  return "override of '" + key + "': the graph has no block '" + block + "'" + did_you_mean(nearest_names(block, names));
}

}  // namespace trellis::loading
