#pragma once
// A checked, instantiated graph: every block built and bound to contiguous buffers, execution order fixed,
// sample times resolved to exact tick counts. The scheduler runs it; nothing here is looked up by name
// while it runs.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/block.h"
#include "runtime/graph_spec.h"
#include "runtime/registry.h"

namespace trellis {

// A periodic rate in base ticks: hits at k = offset_ticks + n * period_ticks.
struct Rate {
  Rational period;
  Rational offset;
  std::int64_t period_ticks = 1;
  std::int64_t offset_ticks = 0;
};

// runtime/solver_names.h names the choices in YAML.
struct SolverSettings {
  enum class Type { Cvode, Erk, Rk4 };
  enum class Method { Adams, Bdf };  // CVODE's
  // ARKODE ERKStep's Butcher tables, embedded pairs of orders 3(2), 4(3), 5(4) and 5(4).
  enum class Table { BogackiShampine, Zonneveld, CashKarp, DormandPrince };
  Type type = Type::Cvode;
  Method method = Method::Adams;
  Table table = Table::DormandPrince;
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;  // 0: no limit beyond the major step (CVODE, ERK)
  int substeps = 1;       // RK4 steps per major step
};

struct CompiledBlock {
  std::string name;
  const BlockType* type = nullptr;
  std::unique_ptr<Block> block;
  Declarations decl;
  Params params;
  SourceLoc loc;
  std::vector<ValueSpec> param_sources;  // where each parameter value came from (default: none)
  std::vector<bool> param_given;         // false where the default was used

  std::vector<int> in_width, out_width;
  // Resolved layouts: an output's as declared (or its input's, for outputs of an input's width); an input's is
  // what its wire carries (unstructured when unconnected).
  std::vector<SignalLayout> in_layout, out_layout;
  std::vector<int> in_offset;  // into CompiledGraph::signals, or into zeros for unconnected optional inputs
  std::vector<int> in_writer;  // writing block index, -1 when unconnected
  std::vector<int> out_offset;
  SampleTime sample_time;  // resolved: Continuous, Periodic or Constant
  int rate = -1;           // index into rates when periodic
  int xc_offset = 0, nxc = 0, xd_offset = 0, nxd = 0;
};

// An output reference resolved against the compiled layouts.
struct ResolvedSignal {
  std::string block, port;  // the block's own output (a subsystem's export followed)
  int offset = 0;           // into CompiledGraph::signals
  int begin = 0;            // the first selected element, counted in the port
  int width = 0;
  SignalLayout layout;      // of the selected elements

  // The log column of the i-th selected element, "block.port[begin + i]".
  std::string column(int i) const { return block + "." + port + "[" + std::to_string(begin + i) + "]"; }
};

struct LoggedColumn {
  std::string name;  // "block.port[i]"
  int offset = 0;    // into signals
};

enum class Reduce { Min, Max, MaxAbs, Mean, Rms, Last, Integral, TimeNonzero, CountRising };

struct CompiledMetric {
  std::string name;
  int offset = 0;
  Reduce reduce = Reduce::Last;
  double from_time = -1e300;
  double until_time = 1e300;
  // The `while:` gate (MetricGateSpec): its elements' offset and width (0: no gate), the values they must equal
  // (empty: non-zero), and the seconds the gate must have been open.
  int gate_offset = 0;
  int gate_width = 0;
  std::vector<double> gate_equals;
  double gate_after = 0;
};

struct CompiledGraph {
  GraphSpec spec;  // as loaded (for graph.yaml and drawing)
  std::string name;
  Rational base_period;
  Rational duration;
  bool runs_forever = false;    // clock.duration: forever (deployment): final_tick is the largest tick index
  std::int64_t final_tick = 0;  // ticks 0..final_tick are computed
  SolverSettings solver;
  std::uint64_t seed = 1;

  std::vector<CompiledBlock> blocks;
  std::vector<int> order;  // all blocks, sorted so that direct-feedthrough writers come first
  std::vector<Rate> rates;

  std::vector<double> signals;  // every output element, contiguous; sized once
  std::vector<double> zeros;    // read by unconnected optional inputs
  std::vector<double> xc, dxc, xd;

  std::vector<LoggedColumn> log_columns;
  std::int64_t log_every_ticks = 1;
  std::vector<CompiledMetric> metrics;
  std::vector<std::string> warnings;

  double time_of(std::int64_t k) const {
    return static_cast<double>(k * base_period.num) / static_cast<double>(base_period.den);
  }
  int find_block(const std::string& name) const;  // -1 when there is none
  std::map<std::string, int> block_index;         // block name -> index into blocks
  // What an output reference selects (after slicing and selection by name); throws GraphError when it is not one,
  // at the reference, naming what there is.
  ResolvedSignal resolve_signal(const PortRef& ref) const;
  // The signal offset and width of an output reference (resolve_signal's offset and width).
  std::pair<int, int> resolve_output(const PortRef& ref) const;
};

// Builds and checks a graph. Throws GraphError listing every problem, each at the place it was written.
std::unique_ptr<CompiledGraph> compile_graph(const GraphSpec& spec, const Registry& registry = Registry::global());

}  // namespace trellis
