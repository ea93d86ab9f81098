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
//                                  # drop one figure or metric of the base, {wire: "a.y -> b.u"} one wire
//   splice:                        # a block of this file inserted into a wire of the base: a.y -> lim.u and
//     - {wire: "smooth.y -> robot.u", block: lim, in: u, out: y}   # lim.y -> robot.u (in/out default u and y)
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
      sink_.error(loc_of(remove, file), "'remove' lists what to take out of the base graph: block names, {plot: FILE}, "
                                        "{metric: NAME}, {wire: \"a.y -> b.u\"}");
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
  if (const YAML::Node splices = root["splice"]) {
    if (!splices.IsSequence()) {
      sink_.error(loc_of(splices, file), "'splice' lists {wire: \"a.y -> b.u\", block: NAME, in: PORT, out: PORT} entries");
      return;
    }
    for (const YAML::Node& n : splices) splice(n, file);
  }
}

// "a.y -> b.u" (one source, one destination), as a base graph's wire is written; nullopt after an error.
std::optional<WireSpec> Loader::wire_of(const YAML::Node& n, const std::string& file) {
  const std::string text = text_of(n, file, "a wire \"a.y -> b.u\"");
  if (text.empty()) return std::nullopt;
  const SourceLoc loc = loc_of(n, file);
  const auto arrow = text.find("->");
  if (arrow == std::string::npos || text.find(',') != std::string::npos) {
    sink_.error(loc, "a wire of the base graph is named 'source.port -> destination.port' (one destination), found '" +
                         excerpt(text, 120) + "'");
    return std::nullopt;
  }
  auto trim = [](const std::string& t) {
    const auto b = t.find_first_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, t.find_last_not_of(" \t") - b + 1);
  };
  std::string why;
  const auto from = parse_port_ref(trim(text.substr(0, arrow)), loc, why);
  const auto to = from ? parse_port_ref(trim(text.substr(arrow + 2)), loc, why) : std::nullopt;
  if (!to) {
    sink_.error(loc, why);
    return std::nullopt;
  }
  return WireSpec{*from, *to};
}

// The base's wires written as `wire` (compared as written, before subsystem exports are followed); an error, with
// the wires into the same input, when there is none.
std::vector<WireSpec>::iterator Loader::find_wire(const WireSpec& wire, const SourceLoc& at) {
  const auto same = [&](const WireSpec& w) { return w.from.str() == wire.from.str() && w.to.str() == wire.to.str(); };
  const auto it = std::find_if(g_.wires.begin(), g_.wires.end(), same);
  if (it != g_.wires.end()) return it;
  std::string into;
  for (const WireSpec& w : g_.wires)
    if (w.to.str() == wire.to.str()) into += (into.empty() ? "" : ", ") + ("'" + w.from.str() + " -> " + w.to.str() + "'");
  sink_.error(at, "the base graph has no wire '" + wire.from.str() + " -> " + wire.to.str() + "'" +
                      (into.empty() ? " (nothing is wired into " + wire.to.str() + ")" : " (wired into it: " + into + ")"));
  return g_.wires.end();
}

// {wire: "a.y -> b.u", block: lim, in: u, out: y}: a.y -> lim.u and lim.y -> b.u instead of the wire. The block
// is one of this file's (the compiler reports it, at the splice, when there is none).
void Loader::splice(const YAML::Node& n, const std::string& file) {
  if (!n.IsMap()) {
    sink_.error(loc_of(n, file), std::string("a 'splice' entry is {wire: \"a.y -> b.u\", block: NAME, in: PORT, out: PORT}, found ") +
                                     yaml_type_name(n));
    return;
  }
  check_keys(n, file, {"wire", "block", "in", "out"}, "a 'splice' entry");
  if (!n["wire"] || !n["block"]) {
    sink_.error(loc_of(n, file), "a 'splice' entry needs 'wire' (the base's \"a.y -> b.u\") and 'block' (inserted into it)");
    return;
  }
  const auto wire = wire_of(n["wire"], file);
  const std::string block = text_of(n["block"], file, "the name of a block of this file");
  const std::string in = n["in"] ? text_of(n["in"], file, "an input port name") : "u";
  const std::string out = n["out"] ? text_of(n["out"], file, "an output port name") : "y";
  if (!wire || block.empty() || in.empty() || out.empty()) return;
  const auto it = find_wire(*wire, loc_of(n["wire"], file));
  if (it == g_.wires.end()) return;
  const SourceLoc at = loc_of(n["block"], file);
  PortRef block_in{block, in, 0, -1, false, at};
  PortRef block_out{block, out, 0, -1, false, at};
  const PortRef destination = it->to;
  it->to = block_in;
  g_.wires.push_back({block_out, destination});
}

// `remove:` entry {plot: FILE}, {metric: NAME} or {wire: "a.y -> b.u"}: a figure, a metric or a wire of the base
// graph the variant does not want (its own of the same name would replace it instead; see parse_metrics and
// parse_plots).
void Loader::remove_output(const YAML::Node& n, const std::string& file) {
  if (n.size() != 1) {
    sink_.error(loc_of(n, file),
                "a 'remove' entry names one block, {plot: FILE} or {metric: NAME}, or one wire {wire: \"a.y -> b.u\"}");
    return;
  }
  check_keys(n, file, {"plot", "metric", "wire"}, "a 'remove' entry");
  if (const YAML::Node wire = n["wire"]) {
    if (const auto w = wire_of(wire, file)) {
      const auto it = find_wire(*w, loc_of(wire, file));
      if (it != g_.wires.end()) g_.wires.erase(it);
    }
  } else if (const YAML::Node plot = n["plot"]) {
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
  // Patterns of the block's or the instance's own outputs ("stick.*", "controller/*"); wider ones stay.
  std::erase_if(g_.log_patterns, [&](const LogPattern& p) {
    return p.pattern.rfind(inner, 0) == 0 || (!keep_wires_to_name && p.pattern.rfind(name + ".", 0) == 0);
  });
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
