#pragma once
// One offline simulation run into a directory: graph.yaml (resolved, written first), signals.csv (streamed),
// metrics.json (at the end, also when the run fails, with "status" and "error").

#include <cstdint>
#include <stdexcept>
#include <string>

#include "runtime/compiled_graph.h"
#include "runtime/metrics.h"
#include "runtime/realtime_executor.h"

namespace trellis {

// A failure while running (a block or the solver threw). What was logged up to that tick is on disk.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunResult {
  std::int64_t ticks = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  MetricsReport metrics;
};

// Runs `graph` to its final tick, as fast as it goes. Throws RunError after writing metrics.json with the failure.
RunResult run_simulation(CompiledGraph& graph, const std::string& output_dir);

// Runs `graph` on the wall clock (deployment) until it ends, the duration passes, or options.stop is set; the
// real-time statistics (latency, jitter, overruns) join metrics.json.
RunResult run_realtime(CompiledGraph& graph, const std::string& output_dir, const RealtimeOptions& options);

}  // namespace trellis
