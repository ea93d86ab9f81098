#pragma once
// The graph compiler's internals, shared by its source files, one per stage: graph_compiler.cpp (settings,
// blocks, wires, buffers, logs and metrics), graph_compiler_widths.cpp (widths and unconnected inputs),
// graph_compiler_order.cpp (execution order and algebraic loops), graph_compiler_rates.cpp (sample times and the
// base period). The interface for users is compiled_graph.h.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"

namespace trellis::compiling {

struct Wire {
  int from_block = -1, from_port = -1;
  int to_block = -1, to_port = -1;
  int begin = 0, end = -1;  // element slice of the source port; end resolved once widths are known
  const WireSpec* spec = nullptr;
  bool resolved = false;  // begin, end and layout known (selections by name need the source's layout)
  SignalLayout layout;    // what the wire carries
};

class Compiler {
 public:
  Compiler(const GraphSpec& spec, const Registry& registry) : spec_(spec), registry_(registry) {}

  std::unique_ptr<CompiledGraph> run() {
    g_ = std::make_unique<CompiledGraph>();
    g_->spec = spec_;
    g_->name = spec_.name;
    settings();
    instantiate();
    connect();
    resolve_widths();
    check_inputs();
    check_layouts();
    sink_.throw_if_any();
    order_blocks();
    sink_.throw_if_any();
    resolve_sample_times();
    sink_.throw_if_any();
    bind();
    check_resolved();
    outputs_used_by_log_and_metrics();
    sink_.throw_if_any();
    return std::move(g_);
  }

 private:
  void settings();
  void instantiate();
  void connect();
  void resolve_widths();
  void failure_follows_wires();
  void check_inputs();
  bool resolve_wire(Wire& w);
  void check_layouts();
  void order_blocks();
  void resolve_sample_times();
  void bind();
  void check_resolved();
  void outputs_used_by_log_and_metrics();
  bool log_pattern(const LogPattern& p, const std::function<void(const PortRef&)>& log);
  bool window_within_run(const MetricSpec& m);

  std::optional<SampleTime> parse_sample_time(const ValueSpec& v);
  std::optional<Rational> rational_setting(const ValueSpec& v, const char* what, bool positive);
  int block_named(const std::string& name, const SourceLoc& loc);
  SourceLoc sample_time_loc(int block) const;  // its sample_time: as written, else the block
  void report_rate_overflow(int block, const std::optional<Rational>& common);  // `common`: the rate so far

  const GraphSpec& spec_;
  const Registry& registry_;
  DiagnosticSink sink_;
  std::unique_ptr<CompiledGraph> g_;
  std::vector<Wire> wires_;
  std::vector<bool> failed_;  // blocks that could not be built: their wires are not checked
  // By block and input: fed by a failed block, directly or through outputs whose width follows such an input.
  // Errors about these inputs (unconnected, width unknown) only follow from the failure and are not reported.
  std::vector<std::vector<bool>> fed_by_failed_;
  std::optional<Rational> base_period_setting_;
  std::optional<Rational> log_period_setting_;
  SourceLoc base_period_loc_, log_period_loc_;
};

}  // namespace trellis::compiling
