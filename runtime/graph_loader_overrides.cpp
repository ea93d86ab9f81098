// Parameter overrides after loading: -p files and --set block.param=value (also subsystem parameters
// instance.param, clock.*, solver.*, log.period, seed), each reported at the override's own file:line:column.
// An element of a list parameter is set with a selector after its path: block.param[i], block.param[i][j],
// block.param[i].field; the compiler applies it, where the parameter's declaration is known.
// The params of an include come here too, with the scope their `$name` values refer to.

#include <filesystem>
#include <sstream>

#include "runtime/graph_loader.h"
#include "runtime/text_util.h"

namespace trellis::loading {
namespace fs = std::filesystem;

void Loader::apply_override(const std::string& key, const ValueSpec& value, const std::string* scope) {
  // "obstacles.path_motion[0].speed": the parameter, and the element of its value that the override sets.
  const auto [target, selector] = split_element_selector(key);
  std::optional<ElementSelector> element;
  if (!selector.empty()) {
    std::string why;
    element = parse_element_selector(selector, why);
    if (!element) {
      sink_.error(value.loc, "override of '" + excerpt(key) + "': " + why);
      return;
    }
    if (reference_in(value.node)) {
      sink_.error(value.loc,
                  "override of '" + excerpt(key) + "': an element takes a value; '$name' sets a whole parameter");
      return;
    }
  }
  // A subsystem parameter, or a block parameter one of them feeds (which sets that one: the blocks it feeds
  // stay equal).
  if (params_.count(target) || bindings_.count(target)) {
    if (element) set_param_element(target, *element, value);
    else set_param(target, value, scope);
    return;
  }
  if (reference_in(value.node) && scope == nullptr) {
    sink_.error(value.loc, "'" + excerpt(value.node.Scalar()) + "' refers to a parameter of a graph file; -p files and --set give values");
    return;
  }
  const auto dot = target.rfind('.');
  const std::string block = dot == std::string::npos ? std::string() : target.substr(0, dot);
  const bool setting = target == "seed" || block == "clock" || block == "solver" || target == "log.period";
  if (element && setting) {
    sink_.error(value.loc,
                "override of '" + excerpt(key) + "': '" + target + "' is a graph setting, which has no elements");
    return;
  }
  if (target == "seed") {
    g_.seed = value;
    return;
  }
  if (dot == std::string::npos || dot == 0 || dot + 1 == target.size()) {
    std::vector<std::string> top;
    for (const auto& [path, p] : params_) {
      if (path.find_first_of("./") == std::string::npos) top.push_back(path);
    }
    sink_.error(value.loc, "an override names 'block.param', 'subsystem.param' or a parameter of the graph (or "
                           "clock.*, solver.*, log.period, seed), found '" + excerpt(key) + "'" +
                           did_you_mean(nearest_names(target, top)));
    return;
  }
  const std::string param = target.substr(dot + 1);
  if (block == "clock" || block == "solver") {
    auto& settings = block == "clock" ? g_.clock : g_.solver;
    static const std::set<std::string> clock_keys = {"base_period", "duration"};
    static const std::set<std::string> solver_keys = {"type", "method", "table", "rtol", "atol", "max_step", "substeps"};
    if (!(block == "clock" ? clock_keys : solver_keys).count(param)) {
      sink_.error(value.loc, "'" + block + "' has no setting '" + param + "'");
      return;
    }
    settings[param] = value;
    return;
  }
  if (block == "log" && param == "period") {
    g_.log_period = value;
    return;
  }
  BlockSpec* b = g_.find_block(block);
  if (b == nullptr) {
    sink_.error(value.loc, unknown_target_message(key, block, param));
    return;
  }
  const ValueSpec given{literal(value.node), value.loc};
  if (param == "sample_time" && element) {
    sink_.error(value.loc, "override of '" + excerpt(key) + "': a sample time has no elements; override it whole");
    return;
  }
  if (element) {
    b->element_overrides.push_back({param, *element, given});
    return;
  }
  if (const auto ref = reference_in(value.node)) bind(target, *ref, *scope, value.loc);
  if (param == "sample_time") {  // "--set controller/tracker/pose_in.sample_time=0.02"
    replace_value(b->sample_time, given);
    return;
  }
  // A whole value replaces what earlier overrides set of its elements.
  std::erase_if(b->element_overrides, [&](const ElementOverride& e) { return e.param == param; });
  for (auto& [name, v] : b->params) {
    if (name == param) {
      v = given;
      return;
    }
  }
  b->params.emplace_back(param, given);
}

void Loader::apply_override_file(const std::string& path) {
  const auto loaded = read_yaml(path, {path, 0, 0}, "parameter file");
  if (!loaded) return;
  const YAML::Node root = *loaded;
  g_.files_read.push_back(fs::weakly_canonical(path).string());
  if (root.IsNull()) return;
  if (!root.IsMap()) {
    sink_.error(loc_of(root, path), "a parameter file is a map of 'block.param: value' (or 'block: {param: value}')");
    return;
  }
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string target = split_element_selector(key).first;
    if (target.find('.') == std::string::npos && target != "seed" && !params_.count(target)) {
      if (!it->second.IsMap()) {
        sink_.error(loc_of(it->first, path), "'" + key + "' needs a map of parameters, or write '" + key + ".param: value'");
        continue;
      }
      for (auto p = it->second.begin(); p != it->second.end(); ++p) {
        apply_override(key + "." + p->first.Scalar(), {p->second, loc_of(p->second, path)});
      }
    } else {
      apply_override(key, {it->second, loc_of(it->second, path)});
    }
  }
}

void Loader::apply_set(const std::string& assignment) {
  const SourceLoc loc{"--set " + assignment, 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    sink_.error(loc, "--set takes 'block.param=value'");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    sink_.error(loc, "the value is not valid YAML: " + e.msg);
    return;
  }
  apply_override(assignment.substr(0, eq), {value, loc});
}

}  // namespace trellis::loading
