// Reads graph YAML: blocks, wires, includes (subsystems), logging, metrics and plots; then applies override
// files and --set values. Structural problems are reported here with file:line:column; what needs the block
// registry (types, parameters, ports) is checked by the compiler.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "runtime/graph_spec.h"
#include "runtime/yaml_util.h"

namespace trellis {
namespace fs = std::filesystem;

namespace {

const std::set<std::string> kReservedNames = {"clock", "solver", "log", "seed"};

struct Exports {
  std::map<std::string, std::vector<PortRef>> inputs;
  std::map<std::string, PortRef> outputs;
  SourceLoc loc;
};

// Letters, digits and '_'; '/' separates subsystem levels (a resolved graph.yaml names "controller/lyap").
bool valid_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') || s.back() == '/' ||
      s.find("//") != std::string::npos)
    return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'; });
}

std::string keys_of(const std::map<std::string, std::vector<PortRef>>& m) {
  std::string s;
  for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "none" : s;
}
std::string keys_of(const std::map<std::string, PortRef>& m) {
  std::string s;
  for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "none" : s;
}

class Loader {
 public:
  Loader(GraphSpec& graph, DiagnosticSink& sink) : g_(graph), sink_(sink) {}

  void load_top(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(file, ec);
    include_stack_.push_back(ec ? file : canonical.string());
    if (root.IsMap() && root["base"]) load_base(root, file, base_dir);
    parse_unit(root, file, base_dir, "", /*top=*/true, nullptr);
    resolve_exported_refs();
  }

  void apply_override(const std::string& key, const ValueSpec& value);
  void apply_override_file(const std::string& path);
  void apply_set(const std::string& assignment);

 private:
  std::string text_of(const YAML::Node& n, const std::string& file, const char* what) {
    if (!n.IsDefined() || !n.IsScalar()) {
      sink_.error(loc_of(n, file), std::string("expected ") + what + ", found " + yaml_type_name(n));
      return {};
    }
    return n.Scalar();
  }

  std::optional<PortRef> ref_of(const YAML::Node& n, const std::string& file, const std::string& prefix) {
    const std::string text = text_of(n, file, "a port reference 'block.port'");
    if (text.empty()) return std::nullopt;
    std::string why;
    auto ref = parse_port_ref(text, loc_of(n, file), why);
    if (!ref) {
      sink_.error(loc_of(n, file), why);
      return std::nullopt;
    }
    ref->block = prefix + ref->block;
    return ref;
  }

  void check_keys(const YAML::Node& map, const std::string& file, const std::set<std::string>& allowed,
                  const std::string& where) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        sink_.error(loc_of(it->first, file), "unknown key '" + key + "' in " + where + " (expected one of: " + list + ")");
      }
    }
  }

  void parse_unit(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                  const std::string& prefix, bool top, Exports* exports);
  void load_base(const YAML::Node& root, const std::string& file, const std::string& base_dir);
  void erase_blocks(const std::string& name, bool keep_wires_to_name);
  void remove_output(const YAML::Node& entry, const std::string& file);
  std::optional<YAML::Node> read_yaml(const std::string& path, const SourceLoc& referenced_at, const char* what);
  void parse_blocks(const YAML::Node& blocks, const std::string& file, const std::string& base_dir,
                    const std::string& prefix);
  void parse_include(const std::string& name, const YAML::Node& spec, const std::string& file,
                     const std::string& base_dir, const std::string& prefix);
  void parse_wires(const YAML::Node& wires, const std::string& file, const std::string& prefix);
  void parse_log(const YAML::Node& log, const std::string& file, const std::string& prefix);
  void parse_metrics(const YAML::Node& metrics, const std::string& file);
  void parse_plots(const YAML::Node& plots, const std::string& file, const std::string& base_dir);
  void parse_exports(const YAML::Node& root, const std::string& file, const std::string& prefix, Exports& out);
  void parse_settings(const YAML::Node& node, const std::string& file, std::map<std::string, ValueSpec>& into,
                      const std::set<std::string>& allowed, const std::string& where);

  void resolve_exported_refs();
  bool resolve_output(PortRef& ref, int depth = 0);
  void resolve_input(const PortRef& ref, std::vector<PortRef>& out, int depth = 0);

  GraphSpec& g_;
  DiagnosticSink& sink_;
  std::vector<std::string> include_stack_;
  std::map<std::string, Exports> instances_;  // subsystem instance name -> its exported ports
};

void Loader::parse_unit(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                        const std::string& prefix, bool top, Exports* exports) {
  if (!root.IsMap()) {
    sink_.error(loc_of(root, file), std::string("a graph file must be a map with 'blocks' and 'wires', found ") +
                                        yaml_type_name(root));
    return;
  }
  static const std::set<std::string> top_keys = {"name", "description", "base", "remove", "clock", "solver", "seed",
                                                 "blocks", "wires", "log", "metrics", "plots", "inputs", "outputs"};
  static const std::set<std::string> sub_keys = {"name", "description", "blocks", "wires", "log", "inputs", "outputs"};
  check_keys(root, file, top ? top_keys : sub_keys, top ? "a graph" : "a subsystem file (clock, solver, seed, metrics and plots belong to the top-level graph)");

  if (top) {
    if (root["name"]) g_.name = text_of(root["name"], file, "a name");
    if (root["description"]) g_.description = text_of(root["description"], file, "a description");
    if (root["clock"]) parse_settings(root["clock"], file, g_.clock, {"base_period", "duration"}, "clock");
    if (root["solver"])
      parse_settings(root["solver"], file, g_.solver, {"type", "method", "rtol", "atol", "max_step", "substeps"}, "solver");
    if (root["seed"]) g_.seed = ValueSpec{root["seed"], loc_of(root["seed"], file)};
  }
  if (!root["blocks"]) {
    if (!top || !root["base"]) sink_.error(loc_of(root, file), "the graph has no 'blocks' map");
  } else {
    parse_blocks(root["blocks"], file, base_dir, prefix);
  }
  if (root["wires"]) parse_wires(root["wires"], file, prefix);
  if (root["log"]) parse_log(root["log"], file, prefix);
  if (top && root["metrics"]) parse_metrics(root["metrics"], file);
  if (top && root["plots"]) parse_plots(root["plots"], file, base_dir);
  if (exports != nullptr) parse_exports(root, file, prefix, *exports);
}

// A deployment (or variant) file names a base graph, removes some of its blocks, and adds or replaces others:
//   base: ../exp8.yaml
//   remove: [stick, operator]      # blocks or subsystem instances, with every wire, log entry, metric and
//                                  # plot series that touches them; {plot: FILE} and {metric: NAME} entries
//                                  # drop one figure or metric of the base
//   blocks: {robot: {type: dds.robot_bridge, ...}}   # same name as a base block: replaces it, wires kept
// The base's clock, solver and seed stay unless this file sets them.
void Loader::load_base(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  const std::string rel = text_of(root["base"], file, "the path of the base graph");
  if (rel.empty()) return;
  const SourceLoc at = loc_of(root["base"], file);
  const fs::path path = fs::path(base_dir) / rel;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const std::string key = ec ? path.string() : canonical.string();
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
        sink_.error(loc_of(n, file), "cannot remove '" + name + "': the base graph has no block or subsystem of that name");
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
      sink_.error(loc_of(plot, file), "cannot remove plot '" + name + "': the base graph has no plot of that file");
  } else if (const YAML::Node metric = n["metric"]) {
    const std::string name = text_of(metric, file, "the name of a metric of the base graph");
    if (std::erase_if(g_.metrics, [&](const MetricSpec& m) { return m.name == name; }) == 0)
      sink_.error(loc_of(metric, file), "cannot remove metric '" + name + "': the base graph has no metric of that name");
  }
}

// Erases a block, or a subsystem instance with everything inside it. Wires, log entries, metrics and plot series
// inside an instance always go; those naming `name` itself go too unless they are kept for a replacement.
void Loader::erase_blocks(const std::string& name, bool keep_wires_to_name) {
  const std::string inner = name + "/";
  auto inside = [&](const std::string& block) { return block.rfind(inner, 0) == 0; };
  auto gone = [&](const PortRef& r) { return inside(r.block) || (!keep_wires_to_name && r.block == name); };
  std::erase_if(g_.blocks, [&](const BlockSpec& b) { return b.name == name || inside(b.name); });
  for (auto it = instances_.begin(); it != instances_.end();)
    it = it->first == name || inside(it->first) ? instances_.erase(it) : std::next(it);
  std::erase_if(g_.wires, [&](const WireSpec& w) { return gone(w.from) || gone(w.to); });
  std::erase_if(g_.logged, gone);
  std::erase_if(g_.metrics, [&](const MetricSpec& m) { return gone(m.signal); });
  for (PlotSpec& p : g_.plots) {
    for (PanelSpec& panel : p.panels) {
      std::erase_if(panel.series, [&](const SeriesSpec& x) { return gone(x.y) || (x.x && gone(*x.x)); });
      std::erase_if(panel.bands, [&](const BandSpec& b) { return gone(b.signal); });
    }
  }
}

std::optional<YAML::Node> Loader::read_yaml(const std::string& path, const SourceLoc& referenced_at, const char* what) {
  std::ifstream in(path);
  if (!in) {
    sink_.error(referenced_at, std::string("cannot read ") + what + " '" + path + "'");
    return std::nullopt;
  }
  std::stringstream text;
  text << in.rdbuf();
  try {
    return YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    sink_.error({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    return std::nullopt;
  }
}

void Loader::parse_settings(const YAML::Node& node, const std::string& file, std::map<std::string, ValueSpec>& into,
                            const std::set<std::string>& allowed, const std::string& where) {
  if (!node.IsMap()) {
    sink_.error(loc_of(node, file), "'" + where + "' must be a map, found " + yaml_type_name(node));
    return;
  }
  check_keys(node, file, allowed, "'" + where + "'");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (allowed.count(key)) into[key] = ValueSpec{it->second, loc_of(it->second, file)};
  }
}

void Loader::parse_blocks(const YAML::Node& blocks, const std::string& file, const std::string& base_dir,
                          const std::string& prefix) {
  if (!blocks.IsMap()) {
    sink_.error(loc_of(blocks, file), std::string("'blocks' must be a map of block name to block, found ") +
                                          yaml_type_name(blocks));
    return;
  }
  std::set<std::string> seen;
  for (auto it = blocks.begin(); it != blocks.end(); ++it) {
    const std::string name = it->first.Scalar();
    const SourceLoc key_loc = loc_of(it->first, file);
    const YAML::Node spec = it->second;
    if (!valid_name(name)) {
      sink_.error(key_loc, "invalid block name '" + name + "' (letters, digits and '_', not starting with a digit; '/' only between subsystem levels)");
      continue;
    }
    if (kReservedNames.count(name)) {
      sink_.error(key_loc, "'" + name + "' is reserved for graph settings; choose another block name");
      continue;
    }
    if (!seen.insert(name).second) {
      sink_.error(key_loc, "block '" + name + "' is defined twice");
      continue;
    }
    if (!spec.IsMap()) {
      sink_.error(loc_of(spec, file), "block '" + name + "' must be a map with 'type' (or 'include'), found " +
                                          yaml_type_name(spec));
      continue;
    }
    // A block named like one of the base graph's replaces it (and its wires stay); see load_base().
    if (prefix.empty() && (g_.find_block(name) != nullptr || instances_.count(name)))
      erase_blocks(name, /*keep_wires_to_name=*/true);
    if (spec["include"]) {
      parse_include(name, spec, file, base_dir, prefix);
      continue;
    }
    check_keys(spec, file, {"type", "params", "sample_time", "doc"}, "block '" + name + "'");
    if (!spec["type"]) {
      sink_.error(key_loc, "block '" + name + "' has no 'type' (or 'include' for a subsystem)");
      continue;
    }
    BlockSpec b;
    b.name = prefix + name;
    b.loc = key_loc;
    b.type = text_of(spec["type"], file, "a block type such as 'math.gain'");
    b.type_loc = loc_of(spec["type"], file);
    if (const YAML::Node params = spec["params"]) {
      if (!params.IsMap()) {
        sink_.error(loc_of(params, file), "'params' of block '" + name + "' must be a map, found " + yaml_type_name(params));
      } else {
        for (auto p = params.begin(); p != params.end(); ++p) {
          b.params.emplace_back(p->first.Scalar(), ValueSpec{p->second, loc_of(p->second, file)});
        }
      }
    }
    if (const YAML::Node st = spec["sample_time"]) b.sample_time = ValueSpec{st, loc_of(st, file)};
    if (b.type.empty()) continue;
    g_.blocks.push_back(std::move(b));
  }
}

void Loader::parse_include(const std::string& name, const YAML::Node& spec, const std::string& file,
                           const std::string& base_dir, const std::string& prefix) {
  check_keys(spec, file, {"include", "params", "doc"}, "subsystem '" + name + "'");
  const std::string rel = text_of(spec["include"], file, "the path of a graph file");
  if (rel.empty()) return;
  const SourceLoc include_loc = loc_of(spec["include"], file);
  const fs::path path = fs::path(base_dir) / rel;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const std::string key = ec ? path.string() : canonical.string();
  if (std::find(include_stack_.begin(), include_stack_.end(), key) != include_stack_.end()) {
    std::string chain;
    for (const auto& f : include_stack_) chain += f + " -> ";
    sink_.error(include_loc, "include cycle: " + chain + key);
    return;
  }
  const auto loaded = read_yaml(path.string(), include_loc, "included file");
  if (!loaded) return;
  const YAML::Node root = *loaded;
  g_.files_read.push_back(key);
  include_stack_.push_back(key);
  const std::string inner_prefix = prefix + name + "/";
  Exports exports;
  exports.loc = include_loc;
  parse_unit(root, path.string(), path.parent_path().string(), inner_prefix, /*top=*/false, &exports);
  include_stack_.pop_back();
  instances_[prefix + name] = std::move(exports);

  // Instance parameters: "inner_block.param: value" or "inner_block: {param: value}".
  if (const YAML::Node params = spec["params"]) {
    if (!params.IsMap()) {
      sink_.error(loc_of(params, file), "'params' of subsystem '" + name + "' must be a map of 'block.param: value'");
      return;
    }
    for (auto p = params.begin(); p != params.end(); ++p) {
      const std::string k = p->first.Scalar();
      if (k.find('.') == std::string::npos && p->second.IsMap()) {
        for (auto q = p->second.begin(); q != p->second.end(); ++q) {
          apply_override(inner_prefix + k + "." + q->first.Scalar(), {q->second, loc_of(q->second, file)});
        }
      } else {
        apply_override(inner_prefix + k, {p->second, loc_of(p->second, file)});
      }
    }
  }
}

void Loader::parse_wires(const YAML::Node& wires, const std::string& file, const std::string& prefix) {
  if (!wires.IsSequence()) {
    sink_.error(loc_of(wires, file), std::string("'wires' must be a list of 'a.out -> b.in', found ") + yaml_type_name(wires));
    return;
  }
  for (const YAML::Node& w : wires) {
    std::optional<PortRef> from;
    std::vector<PortRef> to;
    if (w.IsScalar()) {
      const std::string text = w.Scalar();
      const SourceLoc loc = loc_of(w, file);
      const auto arrow = text.find("->");
      if (arrow == std::string::npos) {
        sink_.error(loc, "a wire is written 'source.port -> destination.port[, more.ports]', found '" + text + "'");
        continue;
      }
      auto trim = [](std::string s) {
        const auto b = s.find_first_not_of(" \t");
        const auto e = s.find_last_not_of(" \t");
        return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
      };
      std::string why;
      from = parse_port_ref(trim(text.substr(0, arrow)), loc, why);
      if (!from) {
        sink_.error(loc, why);
        continue;
      }
      from->block = prefix + from->block;
      std::stringstream rest(text.substr(arrow + 2));
      std::string item;
      while (std::getline(rest, item, ',')) {
        auto ref = parse_port_ref(trim(item), loc, why);
        if (!ref) {
          sink_.error(loc, why);
          continue;
        }
        ref->block = prefix + ref->block;
        to.push_back(*ref);
      }
    } else if (w.IsMap()) {
      check_keys(w, file, {"from", "to"}, "a wire");
      if (!w["from"] || !w["to"]) {
        sink_.error(loc_of(w, file), "a wire map needs 'from' and 'to'");
        continue;
      }
      from = ref_of(w["from"], file, prefix);
      if (w["to"].IsSequence()) {
        for (const YAML::Node& t : w["to"]) {
          if (auto r = ref_of(t, file, prefix)) to.push_back(*r);
        }
      } else if (auto r = ref_of(w["to"], file, prefix)) {
        to.push_back(*r);
      }
      if (!from) continue;
    } else {
      sink_.error(loc_of(w, file), std::string("a wire is a string 'a.out -> b.in' or a map {from, to}, found ") +
                                       yaml_type_name(w));
      continue;
    }
    for (const PortRef& t : to) {
      if (t.sliced) {
        sink_.error(t.loc, "the destination of a wire is a whole input port; use a math.mux block to assemble '" +
                               t.str() + "'");
        continue;
      }
      g_.wires.push_back({*from, t});
    }
  }
}

void Loader::parse_log(const YAML::Node& log, const std::string& file, const std::string& prefix) {
  YAML::Node signals = log;
  if (log.IsMap()) {
    check_keys(log, file, {"signals", "period"}, "'log'");
    if (log["period"]) {
      if (!prefix.empty()) {
        sink_.error(loc_of(log["period"], file), "the log period belongs to the top-level graph");
      } else {
        g_.log_period = ValueSpec{log["period"], loc_of(log["period"], file)};
      }
    }
    signals = log["signals"];
    if (!signals) return;
  }
  if (!signals.IsSequence()) {
    sink_.error(loc_of(signals, file), std::string("'log' lists signals 'block.port', found ") + yaml_type_name(signals));
    return;
  }
  for (const YAML::Node& s : signals) {
    if (auto r = ref_of(s, file, prefix)) g_.logged.push_back(*r);
  }
}

void Loader::parse_metrics(const YAML::Node& metrics, const std::string& file) {
  if (!metrics.IsMap()) {
    sink_.error(loc_of(metrics, file), "'metrics' must be a map of name to {signal, reduce}");
    return;
  }
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    const YAML::Node m = it->second;
    MetricSpec spec;
    spec.name = it->first.Scalar();
    spec.loc = loc_of(it->first, file);
    if (!m.IsMap() || !m["signal"] || !m["reduce"]) {
      sink_.error(loc_of(m, file), "metric '" + spec.name + "' needs 'signal' and 'reduce'");
      continue;
    }
    check_keys(m, file, {"signal", "reduce", "from", "until"}, "metric '" + spec.name + "'");
    auto ref = ref_of(m["signal"], file, "");
    if (!ref) continue;
    spec.signal = *ref;
    spec.reduce = text_of(m["reduce"], file, "a reduction");
    try {
      if (m["from"]) spec.from_time = m["from"].as<double>();
      if (m["until"]) spec.until_time = m["until"].as<double>();
    } catch (const YAML::Exception&) {
      sink_.error(loc_of(m, file), "metric '" + spec.name + "': 'from' and 'until' are times in seconds");
      continue;
    }
    // A variant (base:) redefines a metric by giving it the same name.
    std::erase_if(g_.metrics, [&](const MetricSpec& old) { return old.name == spec.name; });
    g_.metrics.push_back(std::move(spec));
  }
}

void Loader::parse_plots(const YAML::Node& plots, const std::string& file, const std::string& base_dir) {
  if (!plots.IsSequence()) {
    sink_.error(loc_of(plots, file), "'plots' must be a list of figures {file, panels}");
    return;
  }
  for (const YAML::Node& p : plots) {
    if (!p.IsMap() || !p["file"] || !p["panels"] || !p["panels"].IsSequence()) {
      sink_.error(loc_of(p, file), "a plot needs 'file' (a PNG name) and a list of 'panels'");
      continue;
    }
    check_keys(p, file, {"file", "title", "panels"}, "a plot");
    PlotSpec plot;
    plot.loc = loc_of(p, file);
    plot.file = text_of(p["file"], file, "a PNG file name");
    if (p["title"]) plot.title = text_of(p["title"], file, "a title");
    for (const YAML::Node& q : p["panels"]) {
      if (!q.IsMap()) {
        sink_.error(loc_of(q, file), "a panel is a map {title, series, ...}");
        continue;
      }
      check_keys(q, file, {"title", "xlabel", "ylabel", "xy", "scene", "height", "series", "bands"}, "a panel");
      PanelSpec panel;
      panel.loc = loc_of(q, file);
      if (q["title"]) panel.title = text_of(q["title"], file, "a title");
      if (q["xlabel"]) panel.xlabel = text_of(q["xlabel"], file, "a label");
      if (q["ylabel"]) panel.ylabel = text_of(q["ylabel"], file, "a label");
      try {
        if (q["xy"]) panel.xy = q["xy"].as<bool>();
        if (q["height"]) panel.height_scale = q["height"].as<double>();
      } catch (const YAML::Exception&) {
        sink_.error(loc_of(q, file), "panel 'xy' is true/false and 'height' a number (a multiple of the default)");
      }
      if (q["scene"]) panel.scene = (fs::path(base_dir) / text_of(q["scene"], file, "a scene file path")).lexically_normal().string();
      if (const YAML::Node series = q["series"]) {
        for (const YAML::Node& s : series) {
          SeriesSpec spec;
          if (s.IsScalar()) {
            auto r = ref_of(s, file, "");
            if (!r) continue;
            spec.y = *r;
            spec.label = s.Scalar();
          } else if (s.IsMap() && s["y"]) {
            check_keys(s, file, {"x", "y", "label", "style"}, "a series");
            auto y = ref_of(s["y"], file, "");
            if (!y) continue;
            spec.y = *y;
            if (s["x"]) spec.x = ref_of(s["x"], file, "");
            spec.label = s["label"] ? text_of(s["label"], file, "a label") : s["y"].Scalar();
            if (s["style"]) {
              spec.style = text_of(s["style"], file, "a line style");
              if (spec.style != "solid" && spec.style != "dashed" && spec.style != "dotted" && spec.style != "markers")
                sink_.error(loc_of(s["style"], file), "line style is one of: solid, dashed, dotted, markers");
            }
          } else {
            sink_.error(loc_of(s, file), "a series is 'block.port[i]' or a map {y, x, label, style}");
            continue;
          }
          panel.series.push_back(std::move(spec));
        }
      }
      if (const YAML::Node bands = q["bands"]) {
        for (const YAML::Node& b : bands) {
          if (!b.IsMap() || !b["signal"]) {
            sink_.error(loc_of(b, file), "a band is a map {signal, label}: shaded where the signal is non-zero");
            continue;
          }
          auto r = ref_of(b["signal"], file, "");
          if (!r) continue;
          panel.bands.push_back({*r, b["label"] ? text_of(b["label"], file, "a label") : b["signal"].Scalar()});
        }
      }
      plot.panels.push_back(std::move(panel));
    }
    // A variant (base:) redefines a figure by giving it the same file name.
    std::erase_if(g_.plots, [&](const PlotSpec& x) { return x.file == plot.file; });
    g_.plots.push_back(std::move(plot));
  }
}

void Loader::parse_exports(const YAML::Node& root, const std::string& file, const std::string& prefix, Exports& out) {
  if (const YAML::Node inputs = root["inputs"]) {
    if (!inputs.IsMap()) {
      sink_.error(loc_of(inputs, file), "'inputs' maps an exported name to internal input ports");
    } else {
      for (auto it = inputs.begin(); it != inputs.end(); ++it) {
        std::vector<PortRef> refs;
        if (it->second.IsSequence()) {
          for (const YAML::Node& r : it->second) {
            if (auto ref = ref_of(r, file, prefix)) refs.push_back(*ref);
          }
        } else if (auto ref = ref_of(it->second, file, prefix)) {
          refs.push_back(*ref);
        }
        out.inputs[it->first.Scalar()] = std::move(refs);
      }
    }
  }
  if (const YAML::Node outputs = root["outputs"]) {
    if (!outputs.IsMap()) {
      sink_.error(loc_of(outputs, file), "'outputs' maps an exported name to one internal output port");
    } else {
      for (auto it = outputs.begin(); it != outputs.end(); ++it) {
        if (auto ref = ref_of(it->second, file, prefix)) out.outputs[it->first.Scalar()] = *ref;
      }
    }
  }
}

// A reference to a subsystem instance's exported output becomes a reference to the internal port (slices compose).
bool Loader::resolve_output(PortRef& ref, int depth) {
  const auto inst = instances_.find(ref.block);
  if (inst == instances_.end()) return true;
  const auto exp = inst->second.outputs.find(ref.port);
  if (exp == inst->second.outputs.end()) {
    sink_.error(ref.loc, "subsystem '" + ref.block + "' exports no output '" + ref.port + "' (it exports: " +
                             keys_of(inst->second.outputs) + ")");
    return false;
  }
  PortRef inner = exp->second;
  if (ref.sliced) {
    inner.begin = exp->second.begin + ref.begin;
    inner.end = ref.end < 0 ? exp->second.end : exp->second.begin + ref.end;
    inner.sliced = true;
  }
  inner.loc = ref.loc;
  ref = inner;
  return depth < 64 ? resolve_output(ref, depth + 1) : false;
}

void Loader::resolve_input(const PortRef& ref, std::vector<PortRef>& out, int depth) {
  const auto inst = instances_.find(ref.block);
  if (inst == instances_.end()) {
    out.push_back(ref);
    return;
  }
  const auto exp = inst->second.inputs.find(ref.port);
  if (exp == inst->second.inputs.end()) {
    sink_.error(ref.loc, "subsystem '" + ref.block + "' exports no input '" + ref.port + "' (it exports: " +
                             keys_of(inst->second.inputs) + ")");
    return;
  }
  for (PortRef inner : exp->second) {
    inner.loc = ref.loc;
    if (depth < 64) resolve_input(inner, out, depth + 1);
  }
}

void Loader::resolve_exported_refs() {
  // Exported outputs stay reachable under their instance name ("controller.u") for tools and tests.
  for (const auto& [instance, exports] : instances_) {
    for (const auto& [port, ref] : exports.outputs) {
      PortRef resolved{instance, port, 0, -1, false, ref.loc};
      if (resolve_output(resolved)) g_.output_aliases[instance + "." + port] = resolved;
    }
  }
  std::vector<WireSpec> wires;
  for (WireSpec w : g_.wires) {
    if (!resolve_output(w.from)) continue;
    std::vector<PortRef> destinations;
    resolve_input(w.to, destinations);
    for (const PortRef& d : destinations) wires.push_back({w.from, d});
  }
  g_.wires = std::move(wires);
  for (PortRef& r : g_.logged) resolve_output(r);
  for (MetricSpec& m : g_.metrics) resolve_output(m.signal);
  for (PlotSpec& p : g_.plots) {
    for (PanelSpec& panel : p.panels) {
      for (SeriesSpec& s : panel.series) {
        resolve_output(s.y);
        if (s.x) resolve_output(*s.x);
      }
      for (BandSpec& b : panel.bands) resolve_output(b.signal);
    }
  }
}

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

GraphSpec load_root(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                    const LoadOptions& options, DiagnosticSink& sink) {
  GraphSpec g;
  g.file = file;
  g.files_read.push_back(file);
  Loader loader(g, sink);
  loader.load_top(root, file, base_dir);
  for (const auto& f : options.override_files) loader.apply_override_file(f);
  for (const auto& s : options.sets) loader.apply_set(s);
  sink.throw_if_any();
  if (g.name.empty()) g.name = fs::path(file).stem().string();
  return g;
}

}  // namespace

std::string PortRef::str() const {
  std::string s = block + "." + port;
  if (sliced) {
    if (end == begin + 1) s += "[" + std::to_string(begin) + "]";
    else s += "[" + std::to_string(begin) + ":" + (end < 0 ? std::string() : std::to_string(end)) + "]";
  }
  return s;
}

std::optional<PortRef> parse_port_ref(const std::string& text, const SourceLoc& loc, std::string& why) {
  PortRef ref;
  ref.loc = loc;
  std::string body = text;
  const auto bracket = body.find('[');
  if (bracket != std::string::npos) {
    if (body.back() != ']') {
      why = "bad element selection in '" + text + "': write [i] or [begin:end]";
      return std::nullopt;
    }
    const std::string sel = body.substr(bracket + 1, body.size() - bracket - 2);
    body = body.substr(0, bracket);
    const auto colon = sel.find(':');
    try {
      std::size_t used = 0;
      if (colon == std::string::npos) {
        ref.begin = std::stoi(sel, &used);
        if (used != sel.size()) throw std::invalid_argument(sel);
        ref.end = ref.begin + 1;
      } else {
        const std::string a = sel.substr(0, colon);
        const std::string b = sel.substr(colon + 1);
        ref.begin = a.empty() ? 0 : std::stoi(a, &used);
        if (!a.empty() && used != a.size()) throw std::invalid_argument(a);
        ref.end = b.empty() ? -1 : std::stoi(b, &used);
        if (!b.empty() && used != b.size()) throw std::invalid_argument(b);
      }
    } catch (const std::exception&) {
      why = "bad element selection in '" + text + "': write [i] or [begin:end] with non-negative integers";
      return std::nullopt;
    }
    if (ref.begin < 0 || (ref.end >= 0 && ref.end <= ref.begin)) {
      why = "empty or negative element selection in '" + text + "'";
      return std::nullopt;
    }
    ref.sliced = true;
  }
  const auto dot = body.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == body.size()) {
    why = "expected 'block.port', found '" + text + "'";
    return std::nullopt;
  }
  ref.block = body.substr(0, dot);
  ref.port = body.substr(dot + 1);
  return ref;
}

const BlockSpec* GraphSpec::find_block(const std::string& n) const {
  for (const auto& b : blocks) {
    if (b.name == n) return &b;
  }
  return nullptr;
}

BlockSpec* GraphSpec::find_block(const std::string& n) {
  for (auto& b : blocks) {
    if (b.name == n) return &b;
  }
  return nullptr;
}

GraphSpec load_graph(const std::string& path, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw GraphError({path, 0, 0}, "cannot read graph file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path p(path);
  return load_graph_text(text.str(), path, p.parent_path().string(), options);
}

GraphSpec load_graph_text(const std::string& text, const std::string& name, const std::string& base_dir,
                          const LoadOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw GraphError({name, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
  DiagnosticSink sink;
  return load_root(root, name, base_dir.empty() ? "." : base_dir, options, sink);
}

}  // namespace trellis
