#pragma once
// A graph as written: blocks with their parameter values, wires, clock, solver, logging, metrics and plots,
// after subsystem includes are flattened and override files and --set values are applied, but before any
// block is built. Every value keeps the place it was written, so later checks can point at it.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "runtime/diagnostics.h"
#include "runtime/rational.h"

namespace trellis {

// A YAML value and where it came from.
struct ValueSpec {
  YAML::Node node;
  SourceLoc loc;
};

// "block.port", "block.port[2]" or "block.port[0:2]" (elements begin..end-1), and on structured ports
// (runtime/signal_layout.h) by name: "block.port[Moving2]" (a record), "block.port[Moving2].x" (its field),
// "block.port.psi" (a header field). Block names may hold '/' for subsystem paths ("controller/lyap.u"). Names
// are resolved by the compiler, which knows the layouts; a subsystem's exported output may be sliced by
// elements and then selected by name.
// The largest element index a port reference may write; index + 1 and the sum of two of them stay within int.
inline constexpr int kMaxElementIndex = 1'000'000'000;

// An element slice [begin, end) as a wire carries it (end -1: to the end of the port) that can lie in a port.
inline bool valid_slice(int begin, int end) {
  return begin >= 0 && begin <= kMaxElementIndex && (end == -1 || (end > begin && end <= kMaxElementIndex + 1));
}

struct PortRef {
  std::string block;
  std::string port;
  int begin = 0;
  int end = -1;  // -1: to the end of the port
  bool sliced = false;
  SourceLoc loc;
  std::string record;  // a record's name, "" for none
  std::string field;   // a field's name (of `record`, or of the header), "" for none

  bool named() const { return !record.empty() || !field.empty(); }
  std::string str() const;
};

// Parses the text of a port reference; on failure returns nothing and says why in `why`.
std::optional<PortRef> parse_port_ref(const std::string& text, const SourceLoc& loc, std::string& why);

// One element of a list parameter, as an override names it after the parameter: "[i]" (element or row i),
// "[i][j]" (column j of row i) or "[i].field" (a named field of row i). Indices are checked when the selector is
// parsed (0 to kMaxElementIndex) and against the value's size where the parameter's declaration is known (the
// compiler, runtime/param_element.h). docs/yaml-reference.md, "Overrides".
struct ElementSelector {
  int index = 0;
  int column = -1;    // [i][j]: j; -1 for none
  std::string field;  // [i].field: the field's name; "" for none
  std::string str() const;  // "[0]", "[0][2]", "[0].speed"
};

// Splits an override's key at its element selector: "obstacles.path_motion[0].speed" ->
// {"obstacles.path_motion", "[0].speed"}; the second is empty when there is none. Names of blocks, parameters
// and subsystem parameters never hold '[', so the selector starts at the first one.
std::pair<std::string, std::string> split_element_selector(const std::string& key);
// Parses "[i]", "[i][j]" or "[i].field"; on failure returns nothing and says why in `why`.
std::optional<ElementSelector> parse_element_selector(const std::string& text, std::string& why);

// An override of one element of a parameter ("--set obstacles.path_motion[0].speed=0.5"): applied, in the order
// given, to the parameter's whole value (as written, or its default) when the block is compiled.
struct ElementOverride {
  std::string param;  // a block parameter's name; in a SubsystemParamSpec the parameter's path
  ElementSelector element;
  ValueSpec value;
  std::string path() const { return param + element.str(); }  // "path_motion[0].speed"
};

struct BlockSpec {
  std::string name;  // full name, "controller/lyap" inside a subsystem instance "controller"
  std::string type;
  SourceLoc loc;       // the block's key
  SourceLoc type_loc;  // its type:
  std::vector<std::pair<std::string, ValueSpec>> params;  // in the order written; overrides replace in place
  std::optional<ValueSpec> sample_time;
  // Parameter name (or "sample_time") -> the subsystem parameter whose value it takes ("controller.k_jx").
  std::map<std::string, std::string> bound;
  // Elements of parameters set by overrides, in the order given; a later override of a whole parameter drops
  // its earlier ones. Those of a bound parameter come from its subsystem parameter.
  std::vector<ElementOverride> element_overrides;
};

// A parameter a subsystem file (or the top-level graph) declares for its blocks to refer to as `$name`.
// docs/yaml-reference.md, "Subsystem parameters".
struct SubsystemParamSpec {
  std::string path;  // "controller.k_jx", "controller/tracker.c"; the top-level graph's own: "k_jx"
  std::optional<ValueSpec> value;          // the current value and where it was set; none: required, not set
  std::optional<ValueSpec> default_value;  // as declared
  std::string kind;                        // as declared ("" when not given)
  std::optional<std::pair<double, double>> range;  // closed interval, as declared
  std::string unit;
  std::string doc;
  std::string from;                // the outer parameter it takes its value from (`c: $c` in an include); ""
  SourceLoc loc;                    // the declaration
  std::vector<std::string> feeds;  // what takes its value: "controller/map.k_jx", "controller/tracker.c"
  // Elements of the value set by overrides, in order, for the block parameters it feeds to apply.
  std::vector<ElementOverride> element_overrides;
};

struct WireSpec {
  PortRef from;
  PortRef to;
};

// A metric's `while:` gate: the samples count only where `signal` (one or more elements) equals `equals` element by
// element (every element non-zero when `equals` is empty), from `after` seconds after the gate opened.
struct MetricGateSpec {
  PortRef signal;
  std::vector<double> equals;
  double after = 0;
  SourceLoc loc;
  SourceLoc equals_loc;
};

struct MetricSpec {
  std::string name;
  PortRef signal;
  std::string reduce;  // see metrics.h
  std::optional<double> from_time;
  std::optional<double> until_time;
  SourceLoc from_loc, until_loc;  // where they were written: a window outside the run is an error there
  std::optional<MetricGateSpec> gate;
  SourceLoc loc;
};

struct SeriesSpec {
  std::optional<PortRef> x;  // none: time
  PortRef y;
  std::string label;
  std::string style = "solid";  // solid, dashed, dotted, markers
};

struct BandSpec {
  PortRef signal;  // shaded where the signal is non-zero
  std::string label;
};

struct PanelSpec {
  std::string title, xlabel, ylabel;
  bool xy = false;  // an XY plot with equal aspect, instead of signals against time
  // XY panels: a file the program that draws the plots draws under the series (trellis reads it as a scene file,
  // blocks/world/scene/orchard_scene.h); absolute path, "" for none.
  std::string background;
  // XY panels: records with fields x, y and r_safe (an obstacle list), each drawn by name as its safe circle and,
  // when it moves, its path.
  std::optional<PortRef> obstacles;
  double height_scale = 1.0;
  std::vector<SeriesSpec> series;
  std::vector<BandSpec> bands;
  SourceLoc loc;
};

// A 'log:' entry (or --log) that names many outputs at once: "all" or "*" (every output of every block), a
// glob over "block.port" ("robot.*", "controller/*.u"), or a glob over block names alone ("controller/*": every
// output of those blocks). Resolved by the compiler, which knows the blocks' ports.
struct LogPattern {
  std::string pattern;  // as written; "all" stands for "*"
  SourceLoc loc;
};

struct PlotSpec {
  std::string file;  // name inside the run directory, ending in .png, .svg or .pdf
  std::vector<std::string> formats;  // "png", "svg", "pdf": one file each (the file's extension replaced)
  std::string title;
  std::vector<PanelSpec> panels;
  SourceLoc loc;
};

// Graph-level settings are kept as written (like parameters) so that override files and --set can reach them
// ("clock.duration", "solver.rtol", "log.period", "seed") before they are checked.
struct GraphSpec {
  std::string file;  // the top-level file
  std::string name;
  std::string description;
  std::map<std::string, ValueSpec> clock;   // base_period, duration
  std::map<std::string, ValueSpec> solver;  // type, method, table, rtol, atol, max_step, substeps
  std::optional<ValueSpec> seed;
  std::optional<ValueSpec> log_period;
  std::vector<BlockSpec> blocks;
  std::vector<WireSpec> wires;
  std::vector<PortRef> logged;
  std::vector<std::string> log_formats = {"csv"};  // "csv" (always) and "mcap" (runtime/output_formats.h)
  std::vector<LogPattern> log_patterns;
  std::vector<MetricSpec> metrics;
  std::vector<PlotSpec> plots;
  std::vector<std::string> files_read;  // every YAML file the graph came from, top-level first
  std::vector<std::string> plugins;     // the plugin files its 'plugins:' lists loaded (absolute paths)
  // "instance.port" of every subsystem's exported output -> the internal output it names.
  std::map<std::string, PortRef> output_aliases;
  std::vector<SubsystemParamSpec> parameters;  // every subsystem's declared parameters, outermost first

  const BlockSpec* find_block(const std::string& name) const;
  BlockSpec* find_block(const std::string& name);
};

// The names among `candidates` that `name` most likely meant, best first: those that end with it at a '/'
// ("lyap" -> "controller/tracker/lyap"), else the closest by edit distance (of the whole name, then of its last
// '/' component). did_you_mean() words them for a message: "" or " (did you mean 'a' or 'b'?)".
std::vector<std::string> nearest_names(const std::string& name, const std::vector<std::string>& candidates);
std::string did_you_mean(const std::vector<std::string>& names);

struct LoadOptions {
  std::vector<std::string> override_files;  // YAML files of "block.param: value" (applied in order)
  std::vector<std::string> sets;            // "block.param=value", applied after the files
  std::vector<std::string> log_selectors;   // --log: more signals to log, as a 'log:' entry is written
};

// Reads a graph file with its includes and applies the overrides. Throws GraphError with every problem found.
GraphSpec load_graph(const std::string& path, const LoadOptions& options = {});
// The same, from YAML text (tests, generated graphs). `name` stands in for the file in messages; includes are
// resolved against `base_dir`.
GraphSpec load_graph_text(const std::string& text, const std::string& name, const std::string& base_dir,
                          const LoadOptions& options = {});

}  // namespace trellis
