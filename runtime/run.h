#pragma once
// One run into a directory (docs/architecture.md, "Outputs of a run"): the files of an earlier run there are
// removed first; graph.yaml (the resolved graph) is written first, signals.csv is streamed to
// signals.csv.partial and renamed when the run ends, the figures follow, and metrics.json comes last with the
// run's "status" (completed, failed, interrupted) and "error". Each file appears under its own name only once it
// is whole, so a crash leaves only .partial files, and metrics.json never says "completed" over a broken output.

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "runtime/compiled_graph.h"
#include "runtime/metrics.h"
#include "runtime/realtime_executor.h"

namespace trellis {

// A failure while running (a block or the solver threw, a signal is not finite, an output could not be written).
// What was logged up to that tick is on disk.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  // Set to a signal's number by a SIGINT/SIGTERM handler; read once per tick. The run stops at that tick, keeps
  // its log and writes metrics.json with "status": "interrupted".
  const std::atomic<int>* interrupt = nullptr;
  // Writes the figures into the run directory, once the log is complete and before metrics.json, of a run that
  // completed (an exception fails the run).
  std::function<void(const std::string& dir)> write_figures;
};

struct RunResult {
  std::int64_t ticks = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  int interrupted_by = 0;  // the signal that stopped the run; 0: it ran to its end
  MetricsReport metrics;
};

// Runs `graph` to its final tick, as fast as it goes. Throws RunError after writing metrics.json with the failure;
// an interrupted run returns normally with interrupted_by set.
RunResult run_simulation(CompiledGraph& graph, const std::string& output_dir, const RunOptions& options = {});

// Runs `graph` to its final tick like run_simulation, but writes nothing: the result's metrics are what
// metrics.json would hold (a campaign's run, apps/trellis/sweep). Throws RunError with the failure.
RunResult run_for_metrics(CompiledGraph& graph, const RunOptions& options = {});

// Runs `graph` on the wall clock (deployment) until it ends, the duration passes, or options.stop is set; the
// real-time statistics (latency, jitter, overruns) join metrics.json.
RunResult run_realtime(CompiledGraph& graph, const std::string& output_dir, const RealtimeOptions& options);

// The files a run writes into `dir` (signals.csv, metrics.json, graph.yaml, and the figures named by the
// earlier run's graph.yaml and by `graph`), removed so that an earlier run's files never stand beside a new
// run's. Other files in `dir` are left alone.
void remove_earlier_run(const CompiledGraph& graph, const std::string& dir);

}  // namespace trellis
