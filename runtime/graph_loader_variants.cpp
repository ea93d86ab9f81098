// Variants: a graph file that starts from a base graph (base:), takes parts of it out (remove:) and replaces
// blocks by name. docs/yaml-reference.md, "Variants".

#include <algorithm>
#include <filesystem>

#include "runtime/graph_loader.h"
#include "runtime/text_util.h"

namespace trellis::loading {
namespace fs = std::filesystem;

// A deployment (or variant) file names a base graph, removes some of its blocks, and adds or replaces others:
//   base: ../exp8.yaml
//   remove: [stick, operator]      # blocks or subsystem instances, with every wire, log entry, metric and
//                                  # plot series that touches them; {plot: FILE} and {metric: NAME} entries
//                                  # drop one figure or metric of the base
//   blocks: {robot: {type: dds.robot_bridge, ...}}   # same name as a base block: replaces it, wires kept
// The base's clock, solver and seed stay unless this file sets them.
void Loader::load_base(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  const std::string rel = text_of(root["base"], file, "the path of the base graph");
  if (rel.empty()) {
    if (root["base"].IsScalar()) sink_.error(loc_of(root["base"], file), "'base' names no file (empty path)");
    return;
  }
  const SourceLoc at = loc_of(root["base"], file);
  const fs::path path = fs::path(base_dir) / rel;
  const std::string key = file_key(path.string());
  if (std::find(include_stack_.begin(), include_stack_.end(), key) != include_stack_.end()) {
    sink_.error(at, "base cycle: '" + key + "' is already being loaded");
    return;
  }
  const auto base_root = read_yaml(path.string(), at, "base graph");
  if (!base_root) return;
  g_.files_read.push_back(key);
  include_stack_.push_back(key);
  if (base_root->IsMap() && (*base_root)["base"]) load_base(*base_root, path.string(), path.parent_path().string());
  parse_unit(*base_root, path.string(), path.parent_path().string(), "", /*top=*/true, nullptr);
  include_stack_.pop_back();
  if (const YAML::Node remove = root["remove"]) {
    if (!remove.IsSequence()) {
      sink_.error(loc_of(remove, file), "'remove' lists what to take out of the base graph: block names, {plot: FILE}, {metric: NAME}");
      return;
    }
    for (const YAML::Node& n : remove) {
      if (n.IsMap()) {
        remove_output(n, file);
        continue;
      }
      const std::string name = text_of(n, file, "a block name, {plot: FILE} or {metric: NAME}");
      if (g_.find_block(name) == nullptr && !instances_.count(name)) {
        sink_.error(loc_of(n, file), "cannot remove '" + excerpt(name) + "': the base graph has no block or subsystem of that name");
        continue;
      }
      erase_blocks(name, /*keep_wires_to_name=*/false);
    }
  }
}

// `remove:` entry {plot: FILE} or {metric: NAME}: a figure or a metric of the base graph the variant does not want
// (its own of the same name would replace it instead; see parse_metrics and parse_plots).
void Loader::remove_output(const YAML::Node& n, const std::string& file) {
  if (n.size() != 1) {
    sink_.error(loc_of(n, file), "a 'remove' entry names one block, {plot: FILE} or {metric: NAME}");
    return;
  }
  check_keys(n, file, {"plot", "metric"}, "a 'remove' entry");
  if (const YAML::Node plot = n["plot"]) {
    const std::string name = text_of(plot, file, "the file name of a plot of the base graph");
    if (std::erase_if(g_.plots, [&](const PlotSpec& p) { return p.file == name; }) == 0)
      sink_.error(loc_of(plot, file), "cannot remove plot '" + excerpt(name) + "': the base graph has no plot of that file");
  } else if (const YAML::Node metric = n["metric"]) {
    const std::string name = text_of(metric, file, "the name of a metric of the base graph");
    if (std::erase_if(g_.metrics, [&](const MetricSpec& m) { return m.name == name; }) == 0)
      sink_.error(loc_of(metric, file), "cannot remove metric '" + excerpt(name) + "': the base graph has no metric of that name");
  }
}

// Erases a block, or a subsystem instance with everything inside it. Wires, log entries, metrics and plot series
// inside an instance always go; those naming `name` itself go too unless they are kept for a replacement.
void Loader::erase_blocks(const std::string& name, bool keep_wires_to_name) {
  const std::string inner = name + "/";
  auto inside = [&](const std::string& block) { return block.rfind(inner, 0) == 0; };
  auto gone = [&](const PortRef& r) { return inside(r.block) || (!keep_wires_to_name && r.block == name); };
  std::erase_if(g_.blocks, [&](const BlockSpec& b) { return b.name == name || inside(b.name); });
  erase_params(name);
  for (auto it = instances_.begin(); it != instances_.end();)
    it = it->first == name || inside(it->first) ? instances_.erase(it) : std::next(it);
  std::erase_if(g_.wires, [&](const WireSpec& w) { return gone(w.from) || gone(w.to); });
  std::erase_if(g_.logged, gone);
  std::erase_if(g_.metrics, [&](const MetricSpec& m) { return gone(m.signal) || (m.gate && gone(m.gate->signal)); });
  for (PlotSpec& p : g_.plots) {
    for (PanelSpec& panel : p.panels) {
      std::erase_if(panel.series, [&](const SeriesSpec& x) { return gone(x.y) || (x.x && gone(*x.x)); });
      std::erase_if(panel.bands, [&](const BandSpec& b) { return gone(b.signal); });
      if (panel.obstacles && gone(*panel.obstacles)) panel.obstacles.reset();
    }
  }
}

}  // namespace trellis::loading
