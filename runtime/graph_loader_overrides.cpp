// Parameter overrides after loading: -p files and --set block.param=value (also clock.*, solver.*, log.period,
// seed), each reported at the override's own file:line:column.

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/graph_loader.h"

namespace trellis::loading {
namespace fs = std::filesystem;

void Loader::apply_override(const std::string& key, const ValueSpec& value) {
  if (key == "seed") {
    g_.seed = value;
    return;
  }
  const auto dot = key.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
    sink_.error(value.loc, "an override names 'block.param' (or clock.*, solver.*, log.period, seed), found '" + key + "'");
    return;
  }
  const std::string block = key.substr(0, dot);
  const std::string param = key.substr(dot + 1);
  if (block == "clock" || block == "solver") {
    auto& settings = block == "clock" ? g_.clock : g_.solver;
    static const std::set<std::string> clock_keys = {"base_period", "duration"};
    static const std::set<std::string> solver_keys = {"type", "method", "rtol", "atol", "max_step", "substeps"};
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
    if (instances_.count(block)) {
      sink_.error(value.loc, "'" + block + "' is a subsystem; name a block inside it, e.g. '" + block + "/<block>." + param + "'");
    } else {
      sink_.error(value.loc, "override of '" + key + "': the graph has no block '" + block + "'");
    }
    return;
  }
  if (param == "sample_time") {  // "--set controller/tracker/pose_in.sample_time=0.02"
    b->sample_time = value;
    return;
  }
  for (auto& [name, v] : b->params) {
    if (name == param) {
      v = value;
      return;
    }
  }
  b->params.emplace_back(param, value);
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
    if (key.find('.') == std::string::npos && key != "seed") {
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
