#pragma once
// The graph loader's internals, shared by its source files: graph_loader.cpp (graph files, blocks, wires,
// includes, logs, exports), graph_loader_variants.cpp (base: and remove:), graph_loader_outputs.cpp (metrics and
// plots), graph_loader_overrides.cpp (-p files and --set) and graph_loader_params.cpp (subsystem parameters). The interface for users is graph_spec.h.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "runtime/graph_spec.h"
#include "runtime/settings_reader.h"
#include "runtime/yaml_util.h"

namespace trellis::loading {

// Replaces a value without writing through to the YAML it was copied from (see graph_loader_params.cpp).
void replace_value(std::optional<ValueSpec>& into, const ValueSpec& value);

// How deeply subsystems may nest (an include inside an include ...): deeper is an error at the include.
inline constexpr int kMaxSubsystemDepth = 64;

// A subsystem instance's exported ports.
struct Exports {
  std::map<std::string, std::vector<PortRef>> inputs;
  std::map<std::string, PortRef> outputs;
  SourceLoc loc;
};

class Loader {
 public:
  Loader(GraphSpec& graph, DiagnosticSink& sink) : g_(graph), sink_(sink) {}

  // The graph file itself (with its base, if any), then the references to subsystem exports resolved.
  void load_top(const YAML::Node& root, const std::string& file, const std::string& base_dir);

  // `scope`: the subsystem prefix a `$name` in the value refers to (the include's params:); none for -p and --set.
  void apply_override(const std::string& key, const ValueSpec& value, const std::string* scope = nullptr);
  void apply_override_file(const std::string& path);
  void apply_set(const std::string& assignment);
  void apply_log_selector(const std::string& selector);  // --log: a 'log:' entry of the top-level graph
  // After every override: each `$name` takes its parameter's value, which is checked against a declared range.
  void resolve_params();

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
    trellis::check_keys(map, file, allowed, where, sink_);
  }

  void parse_unit(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                  const std::string& prefix, bool top, Exports* exports);
  void load_base(const YAML::Node& root, const std::string& file, const std::string& base_dir);
  void erase_blocks(const std::string& name, bool keep_wires_to_name);
  void remove_output(const YAML::Node& entry, const std::string& file);
  void splice(const YAML::Node& entry, const std::string& file);
  std::optional<WireSpec> wire_of(const YAML::Node& n, const std::string& file);
  std::vector<WireSpec>::iterator find_wire(const WireSpec& wire, const SourceLoc& at);
  // The name a file goes by in include_stack_: its canonical path, or the path as given when it has none.
  static std::string file_key(const std::string& path);
  std::optional<YAML::Node> read_yaml(const std::string& path, const SourceLoc& referenced_at, const char* what);
  void parse_blocks(const YAML::Node& blocks, const std::string& file, const std::string& base_dir,
                    const std::string& prefix);
  void parse_include(const std::string& name, const YAML::Node& spec, const std::string& file,
                     const std::string& base_dir, const std::string& prefix);
  void parse_wires(const YAML::Node& wires, const std::string& file, const std::string& prefix);
  void parse_log(const YAML::Node& log, const std::string& file, const std::string& prefix);
  void add_log_entry(const std::string& text, const SourceLoc& loc, const std::string& prefix);
  void parse_metrics(const YAML::Node& metrics, const std::string& file);
  std::optional<MetricGateSpec> parse_metric_gate(const YAML::Node& gate, const std::string& file,
                                                  const std::string& metric);
  void parse_plots(const YAML::Node& plots, const std::string& file, const std::string& base_dir);
  // `formats: [a, b]` (graph_loader_outputs.cpp): each one of `allowed`, none twice, at least one.
  std::optional<std::vector<std::string>> formats_of(const YAML::Node& list, const std::string& file,
                                                     const std::vector<std::string>& allowed, const std::string& what);
  void parse_exports(const YAML::Node& root, const std::string& file, const std::string& prefix, Exports& out);
  void parse_plugins(const YAML::Node& list, const std::string& file, const std::string& base_dir);
  void parse_settings(const YAML::Node& node, const std::string& file, std::map<std::string, ValueSpec>& into,
                      const std::set<std::string>& allowed, const std::string& where);

  // Subsystem parameters (graph_loader_params.cpp). A path is "instance.name", or "name" at the top level.
  static std::string param_path(const std::string& prefix, const std::string& name);
  static std::optional<std::string> reference_in(const YAML::Node& value);
  static YAML::Node literal(const YAML::Node& value);  // `$$text` -> "$text"; anything else as it is
  void parse_params(const YAML::Node& params, const std::string& file, const std::string& prefix);
  void check_params_used(const std::string& file, const std::string& prefix);
  // Records that `target` ("block.param", "block.sample_time" or a parameter path) takes the value of parameter
  // `name` of the unit at `prefix`; false (and an error) when there is no such parameter.
  bool bind(const std::string& target, const std::string& name, const std::string& prefix, const SourceLoc& at);
  std::string root_of(const std::string& key) const;
  // Sets a parameter (the one it takes its value from, if it is bound) to a value or a `$name` of `scope`.
  void set_param(const std::string& path, const ValueSpec& value, const std::string* scope);
  // Sets an element of that parameter's value, for the block parameters it feeds to apply.
  void set_param_element(const std::string& path, const ElementSelector& element, const ValueSpec& value);
  std::vector<std::string> params_of(const std::string& prefix) const;  // declared names at one level
  void erase_params(const std::string& name);
  void check_param_range(const SubsystemParamSpec& p);
  // `value` (the parameter's, or an element an override set) within p's declared range; `what` names it.
  bool check_in_param_range(const SubsystemParamSpec& p, const std::string& what, const ValueSpec& value);
  void check_param_declaration(const SubsystemParamSpec& p);
  std::string unknown_target_message(const std::string& key, const std::string& block, const std::string& param);

  void resolve_exported_refs();
  bool resolve_output(PortRef& ref, int depth = 0);
  void resolve_input(const PortRef& ref, std::vector<PortRef>& out, int depth = 0);

  GraphSpec& g_;
  DiagnosticSink& sink_;
  std::vector<std::string> include_stack_;
  std::map<std::string, Exports> instances_;  // subsystem instance name -> its exported ports
  std::map<std::string, SubsystemParamSpec> params_;  // parameter path -> its declaration and value
  // "block.param", "block.sample_time" or a parameter path -> the parameter path it takes its value from.
  std::map<std::string, std::string> bindings_;
  std::set<std::string> used_params_;  // parameter paths some `$name` refers to
  std::map<std::string, BlockSpec*> block_index_;  // filled by resolve_params()
  BlockSpec* block_named(const std::string& name) const {
    const auto it = block_index_.find(name);
    return it == block_index_.end() ? nullptr : it->second;
  }
};

}  // namespace trellis::loading
