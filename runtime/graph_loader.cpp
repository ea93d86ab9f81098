// Reads graph YAML: blocks, wires, includes (subsystems) with their exported ports, and logging; then applies
// override files and --set values (graph_loader_overrides.cpp). Variants, metrics and plots are read in
// graph_loader_variants.cpp and graph_loader_outputs.cpp. Structural problems are reported here with
// file:line:column; what needs the block registry (types, parameters, ports) is checked by the compiler.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>

#include "runtime/checked_int.h"
#include "runtime/graph_loader.h"
#include "runtime/input_file.h"
#include "runtime/output_formats.h"
#include "runtime/text_util.h"
#include "runtime/yaml_document.h"

namespace trellis {
namespace fs = std::filesystem;

namespace {

const std::set<std::string> kReservedNames = {"clock", "solver", "log", "seed"};

// Letters, digits and '_'; '/' separates subsystem levels (a resolved graph.yaml names "controller/lyap").
bool valid_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') || s.back() == '/' ||
      s.find("//") != std::string::npos)
    return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'; });
}

// "(it exports: a, b) (did you mean 'a'?)" for a name a subsystem does not export.
template <class Map>
std::string exports_hint(const std::string& name, const Map& m) {
  std::string s;
  std::vector<std::string> names;
  for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + k, names.push_back(k);
  return " (it exports: " + (s.empty() ? std::string("none") : s) + ")" + did_you_mean(nearest_names(name, names));
}

}  // namespace

namespace loading {

std::string Loader::file_key(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? path : canonical.string();
}

void Loader::load_top(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  include_stack_.push_back(file_key(file));
  if (root.IsMap() && root["base"]) load_base(root, file, base_dir);
  parse_unit(root, file, base_dir, "", /*top=*/true, nullptr);
  // A variant is a graph of its own: without a name of its own it goes by its file's, not its base's, so that its
  // run folder (out/<name>) and metrics.json never pass for the base's.
  if (root.IsMap() && root["base"] && !root["name"]) g_.name = fs::path(file).stem().string();
  resolve_exported_refs();
}

void Loader::parse_unit(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                        const std::string& prefix, bool top, Exports* exports) {
  if (!root.IsMap()) {
    sink_.error(loc_of(root, file), std::string("a graph file must be a map with 'blocks' and 'wires', found ") +
                                        yaml_type_name(root));
    return;
  }
  static const std::set<std::string> top_keys = {"name", "description", "base", "remove", "splice", "clock", "solver", "seed",
                                                 "params", "blocks", "wires", "log", "metrics", "plots", "inputs",
                                                 "outputs", "plugins"};
  static const std::set<std::string> sub_keys = {"name", "description", "params", "blocks", "wires", "log", "inputs",
                                                 "outputs"};
  check_keys(root, file, top ? top_keys : sub_keys, top ? "a graph" : "a subsystem file (clock, solver, seed, metrics and plots belong to the top-level graph)");

  if (top) {
    if (root["name"]) g_.name = text_of(root["name"], file, "a name");
    if (root["description"]) g_.description = text_of(root["description"], file, "a description");
    if (root["clock"]) parse_settings(root["clock"], file, g_.clock, {"base_period", "duration"}, "clock");
    if (root["solver"])
      parse_settings(root["solver"], file, g_.solver, {"type", "method", "table", "rtol", "atol", "max_step", "substeps"}, "solver");
    if (root["seed"]) g_.seed = ValueSpec{root["seed"], loc_of(root["seed"], file)};
    if (root["plugins"]) parse_plugins(root["plugins"], file, base_dir);
  }
  for (const char* key : {"remove", "splice"})
    if (top && root[key] && !root["base"])
      sink_.error(loc_of(root[key], file), std::string("'") + key + "' changes a base graph; this file names none ('base:')");
  if (root["params"]) parse_params(root["params"], file, prefix);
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
  check_params_used(file, prefix);
}

std::optional<YAML::Node> Loader::read_yaml(const std::string& path, const SourceLoc& referenced_at, const char* what) {
  return load_yaml_file(path, referenced_at, what, sink_);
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
  // The blocks a base graph (or an earlier include) left, looked up once per block of this map.
  std::set<std::string> earlier;
  if (prefix.empty())
    for (const BlockSpec& b : g_.blocks) earlier.insert(b.name);
  for (auto it = blocks.begin(); it != blocks.end(); ++it) {
    const std::string name = it->first.Scalar();
    const SourceLoc key_loc = loc_of(it->first, file);
    const YAML::Node spec = it->second;
    if (!valid_name(name)) {
      sink_.error(key_loc, "invalid block name '" + excerpt(name) + "' (letters, digits and '_', not starting with a digit; '/' only between subsystem levels)");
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
    if (prefix.empty() && (earlier.count(name) || instances_.count(name)))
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
          const std::string param = p->first.Scalar();
          b.params.emplace_back(param, ValueSpec{literal(p->second), loc_of(p->second, file)});
          if (const auto ref = reference_in(p->second)) bind(b.name + "." + param, *ref, prefix, b.params.back().second.loc);
        }
      }
    }
    if (const YAML::Node st = spec["sample_time"]) {
      b.sample_time = ValueSpec{literal(st), loc_of(st, file)};
      if (const auto ref = reference_in(st)) bind(b.name + ".sample_time", *ref, prefix, b.sample_time->loc);
    }
    if (b.type.empty()) continue;
    g_.blocks.push_back(std::move(b));
  }
}

void Loader::parse_include(const std::string& name, const YAML::Node& spec, const std::string& file,
                           const std::string& base_dir, const std::string& prefix) {
  check_keys(spec, file, {"include", "params", "doc"}, "subsystem '" + name + "'");
  const std::string rel = text_of(spec["include"], file, "the path of a graph file");
  if (rel.empty()) {
    if (spec["include"].IsScalar()) sink_.error(loc_of(spec["include"], file), "'include' names no file (empty path)");
    return;
  }
  const SourceLoc include_loc = loc_of(spec["include"], file);
  // `prefix` holds one "name/" per enclosing subsystem.
  if (std::count(prefix.begin(), prefix.end(), '/') >= kMaxSubsystemDepth) {
    sink_.error(include_loc, "subsystem '" + prefix + name + "' is nested more than " +
                                 std::to_string(kMaxSubsystemDepth) + " levels deep; flatten the includes");
    return;
  }
  const fs::path path = fs::path(base_dir) / rel;
  const std::string key = file_key(path.string());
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

  // Instance parameters: its declared parameters "name: value", or "inner_block.param: value" or
  // "inner_block: {param: value}"; a value may be `$name`, a parameter of this file.
  if (const YAML::Node params = spec["params"]) {
    if (!params.IsMap()) {
      sink_.error(loc_of(params, file), "'params' of subsystem '" + name + "' must be a map of 'parameter: value' or 'block.param: value'");
      return;
    }
    const std::string instance = prefix + name;
    for (auto p = params.begin(); p != params.end(); ++p) {
      const std::string k = p->first.Scalar();
      const std::string target = split_element_selector(k).first;  // "w" of "w[0]"
      const ValueSpec value{p->second, loc_of(p->second, file)};
      if (target.find('.') != std::string::npos) {
        apply_override(inner_prefix + k, value, &prefix);
      } else if (params_.count(instance + "." + target)) {
        apply_override(instance + "." + k, value, &prefix);
      } else if (p->second.IsMap()) {
        for (auto q = p->second.begin(); q != p->second.end(); ++q) {
          apply_override(inner_prefix + k + "." + q->first.Scalar(), {q->second, loc_of(q->second, file)}, &prefix);
        }
      } else {
        sink_.error(loc_of(p->first, file), unknown_target_message(instance + "." + k, instance, k));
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
        sink_.error(loc, "a wire is written 'source.port -> destination.port[, more.ports]', found '" + excerpt(text, 120) + "'");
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
  // A fresh handle for the list: assigning to a handle of `log` would overwrite the document's node.
  const YAML::Node signals = log.IsMap() ? log["signals"] : log;
  if (log.IsMap()) {
    check_keys(log, file, {"signals", "period", "formats"}, "'log'");
    if (const YAML::Node formats = log["formats"]) {
      if (!prefix.empty()) {
        sink_.error(loc_of(formats, file), "the log formats belong to the top-level graph");
      } else if (auto list = formats_of(formats, file, kLogFormats, "'log' formats")) {
        if (std::find(list->begin(), list->end(), "csv") == list->end()) {
          sink_.error(loc_of(formats, file), "'log' formats: signals.csv is always written (plots and sweeps read "
                                             "it); list csv too, e.g. [csv, mcap]");
        } else {
          g_.log_formats = *list;
        }
      }
    }
    if (log["period"]) {
      if (!prefix.empty()) {
        sink_.error(loc_of(log["period"], file), "the log period belongs to the top-level graph");
      } else {
        g_.log_period = ValueSpec{log["period"], loc_of(log["period"], file)};
      }
    }
    if (!signals) return;
  }
  if (signals.IsScalar()) {  // `log: all`, `log: {signals: "robot.*"}`
    add_log_entry(signals.Scalar(), loc_of(signals, file), prefix);
    return;
  }
  if (!signals.IsSequence()) {
    sink_.error(loc_of(signals, file), std::string("'log' lists signals 'block.port' (or patterns such as 'robot.*', "
                                                   "or all), found ") + yaml_type_name(signals));
    return;
  }
  for (const YAML::Node& s : signals) {
    if (s.IsScalar()) add_log_entry(s.Scalar(), loc_of(s, file), prefix);
    else text_of(s, file, "a signal 'block.port' or a pattern such as 'robot.*'");
  }
}

// One signal 'block.port', or a pattern the compiler expands: "all", or any entry with a '*'.
void Loader::add_log_entry(const std::string& text, const SourceLoc& loc, const std::string& prefix) {
  if (text == "all" || text.find('*') != std::string::npos) {
    g_.log_patterns.push_back({prefix + (text == "all" ? "*" : text), loc});
    return;
  }
  std::string why;
  auto ref = parse_port_ref(text, loc, why);
  if (!ref) {
    sink_.error(loc, why);
    return;
  }
  ref->block = prefix + ref->block;
  g_.logged.push_back(*ref);
}

void Loader::apply_log_selector(const std::string& selector) {
  add_log_entry(selector, SourceLoc{"--log " + selector, 0, 0}, "");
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
  if (depth >= kMaxSubsystemDepth) {  // parse_include() refuses deeper nesting; this is a guard, not a limit
    sink_.error(ref.loc, "'" + ref.str() + "' passes through more than " + std::to_string(kMaxSubsystemDepth) +
                             " subsystem exports");
    return false;
  }
  const auto exp = inst->second.outputs.find(ref.port);
  if (exp == inst->second.outputs.end()) {
    sink_.error(ref.loc, "subsystem '" + ref.block + "' exports no output '" + excerpt(ref.port) + "'" +
                             exports_hint(ref.port, inst->second.outputs));
    return false;
  }
  PortRef inner = exp->second;
  if (inner.named() && (ref.sliced || ref.named())) {
    sink_.error(ref.loc, "'" + ref.str() + "' selects within '" + inner.str() +
                             "', an exported selection by name; export the whole port to select within it");
    return false;
  }
  if (ref.named()) {  // names are resolved by the compiler, within the (sliced) exported port
    inner.record = ref.record;
    inner.field = ref.field;
  }
  if (ref.sliced) {
    const PortRef& exported = exp->second;
    const auto begin = checked_add(exported.begin, ref.begin);
    const auto end = ref.end < 0 ? std::optional<int>(exported.end) : checked_add(exported.begin, ref.end);
    const bool beyond_export =
        exported.sliced && exported.end >= 0 && begin && end && (*begin >= exported.end || *end > exported.end);
    if (!begin || !end || *begin > kMaxElementIndex || beyond_export) {
      sink_.error(ref.loc, "element selection '" + ref.str() + "' is outside '" + ref.block + "." + ref.port +
                               "', which exports '" + exported.str() + "'");
      return false;
    }
    inner.begin = *begin;
    inner.end = *end;
    inner.sliced = true;
  }
  inner.loc = ref.loc;
  ref = inner;
  return resolve_output(ref, depth + 1);
}

void Loader::resolve_input(const PortRef& ref, std::vector<PortRef>& out, int depth) {
  const auto inst = instances_.find(ref.block);
  if (inst == instances_.end()) {
    out.push_back(ref);
    return;
  }
  if (depth >= kMaxSubsystemDepth) {  // parse_include() refuses deeper nesting; this is a guard, not a limit
    sink_.error(ref.loc, "'" + ref.str() + "' passes through more than " + std::to_string(kMaxSubsystemDepth) +
                             " subsystem exports");
    return;
  }
  const auto exp = inst->second.inputs.find(ref.port);
  if (exp == inst->second.inputs.end()) {
    sink_.error(ref.loc, "subsystem '" + ref.block + "' exports no input '" + excerpt(ref.port) + "'" +
                             exports_hint(ref.port, inst->second.inputs));
    return;
  }
  for (PortRef inner : exp->second) {
    inner.loc = ref.loc;
    resolve_input(inner, out, depth + 1);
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
  for (MetricSpec& m : g_.metrics) {
    resolve_output(m.signal);
    if (m.gate) resolve_output(m.gate->signal);
  }
  for (PlotSpec& p : g_.plots) {
    for (PanelSpec& panel : p.panels) {
      for (SeriesSpec& s : panel.series) {
        resolve_output(s.y);
        if (s.x) resolve_output(*s.x);
      }
      for (BandSpec& b : panel.bands) resolve_output(b.signal);
      if (panel.obstacles) resolve_output(*panel.obstacles);
    }
  }
}

}  // namespace loading

namespace {

GraphSpec load_root(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                    const LoadOptions& options, DiagnosticSink& sink) {
  GraphSpec g;
  g.file = file;
  g.files_read.push_back(file);
  loading::Loader loader(g, sink);
  loader.load_top(root, file, base_dir);
  for (const auto& f : options.override_files) loader.apply_override_file(f);
  for (const auto& s : options.sets) loader.apply_set(s);
  for (const auto& s : options.log_selectors) loader.apply_log_selector(s);
  loader.resolve_params();
  sink.throw_if_any();
  if (g.name.empty()) g.name = fs::path(file).stem().string();
  return g;
}

}  // namespace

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
  std::string why;
  const std::optional<std::string> text = read_input_file(path, why);
  if (!text) throw GraphError({path, 0, 0}, "cannot read graph file: " + why);
  const fs::path p(path);
  return load_graph_text(*text, path, p.parent_path().string(), options);
}

GraphSpec load_graph_text(const std::string& text, const std::string& name, const std::string& base_dir,
                          const LoadOptions& options) {
  DiagnosticSink sink;
  const std::optional<YAML::Node> root = parse_yaml_document(text, name, sink);
  sink.throw_if_any();
  return load_root(*root, name, base_dir.empty() ? "." : base_dir, options, sink);
}

}  // namespace trellis
