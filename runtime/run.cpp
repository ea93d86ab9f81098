#include "runtime/run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "runtime/graph_writer.h"
#include "runtime/percentile.h"
#include "runtime/signal_log.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

// Writes graph.yaml and opens the log; the caller runs the ticks.
class RunOutputs {
 public:
  RunOutputs(CompiledGraph& graph, const std::string& dir, Simulator& sim)
      : graph_(graph), dir_(dir), log_(graph, open_log(graph, dir)), signal_metrics_(graph) {
    sim.add_observer(&log_);
    sim.add_observer(&signal_metrics_);
  }

  CsvSignalLog& log() { return log_; }

  // metrics.json: the run's own figures, the graph's reductions, and what blocks report.
  void finish(RunResult& result, const Simulator& sim, std::vector<std::int64_t>& tick_ns, const std::string& failure,
              const RealtimeStats* realtime) {
    namespace fs = std::filesystem;
    log_.flush();
    MetricsReport& m = result.metrics;
    m.set("graph", graph_.name);
    m.set("status", failure.empty() ? std::string("completed") : std::string("failed"));
    if (!failure.empty()) m.set("error", failure);
    m.set("ticks", result.ticks);
    m.set("sim_time_s", result.sim_time_s);
    m.set("wall_time_s", result.wall_time_s);
    m.set("base_period_s", graph_.base_period.to_double());
    m.set("tick_time_ns_median", percentile(tick_ns, 0.5));
    m.set("tick_time_ns_p99", percentile(tick_ns, 0.99));
    m.set("tick_time_ns_max", tick_ns.empty() ? 0.0 : static_cast<double>(*std::max_element(tick_ns.begin(), tick_ns.end())));
    m.set("realtime_factor", result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0.0);
    const IntegratorStats s = sim.integrator_stats();
    m.set("solver", std::string(sim.integrator_name()));
    m.set("solver_steps", s.steps);
    m.set("solver_derivative_evaluations", s.derivative_evaluations);
    m.set("solver_resets", s.resets);
    if (realtime != nullptr) {
      m.set("tick_time_ns_median", realtime->compute_ns_median);
      m.set("tick_time_ns_p99", realtime->compute_ns_p99);
      m.set("tick_time_ns_max", realtime->compute_ns_max);
      realtime->report(m);
    }
    signal_metrics_.report(m);
    for (const CompiledBlock& b : graph_.blocks) b.block->report(m);
    m.write_json((fs::path(dir_) / "metrics.json").string());
  }

 private:
  static std::string open_log(CompiledGraph& graph, const std::string& dir) {
    namespace fs = std::filesystem;
    fs::create_directories(dir);
    std::ofstream resolved(fs::path(dir) / "graph.yaml");
    if (!resolved) throw RunError("cannot write '" + (fs::path(dir) / "graph.yaml").string() + "'");
    resolved << resolved_graph_yaml(graph);
    return (fs::path(dir) / "signals.csv").string();
  }

  CompiledGraph& graph_;
  std::string dir_;
  CsvSignalLog log_;
  SignalMetrics signal_metrics_;
};

}  // namespace

RunResult run_simulation(CompiledGraph& graph, const std::string& output_dir) {
  using Clock = std::chrono::steady_clock;
  if (graph.runs_forever) {
    throw RunError("clock.duration is 'forever', which only a deployment runs (trellis deploy); for a simulation "
                   "give a duration, e.g. --set clock.duration=60");
  }
  Simulator sim(graph);
  RunOutputs outputs(graph, output_dir, sim);
  std::vector<std::int64_t> tick_ns;
  tick_ns.reserve(static_cast<std::size_t>(graph.final_tick + 1));

  std::string failure;
  const auto start = Clock::now();
  try {
    sim.initialize();
    for (bool more = true; more;) {
      const auto before = Clock::now();
      more = sim.step();
      tick_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - before).count());
    }
  } catch (const std::exception& e) {
    failure = "at t = " + std::to_string(sim.time()) + " s (tick " + std::to_string(sim.next_tick()) + "): " + e.what();
  }
  sim.terminate();
  RunResult result;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.ticks = static_cast<std::int64_t>(tick_ns.size());
  result.sim_time_s = result.ticks > 0 ? graph.time_of(result.ticks - 1) : 0.0;
  outputs.finish(result, sim, tick_ns, failure, nullptr);
  if (!failure.empty()) throw RunError(failure);
  return result;
}

RunResult run_realtime(CompiledGraph& graph, const std::string& output_dir, const RealtimeOptions& options) {
  using Clock = std::chrono::steady_clock;
  Simulator sim(graph);
  RunOutputs outputs(graph, output_dir, sim);
  // About once a second on the wall clock, so that a killed process keeps its log up to the last second.
  const double row_period = graph.base_period.to_double() * static_cast<double>(graph.log_every_ticks);
  outputs.log().flush_every(std::max<std::int64_t>(1, static_cast<std::int64_t>(1.0 / row_period)));
  RealtimeStats stats;
  std::string failure;
  const auto start = Clock::now();
  try {
    stats = RealtimeExecutor(sim, options).run();
  } catch (const std::exception& e) {
    sim.terminate();
    failure = "at t = " + std::to_string(sim.time()) + " s (tick " + std::to_string(sim.next_tick()) + "): " + e.what();
  }
  RunResult result;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.ticks = stats.ticks;
  result.sim_time_s = result.ticks > 0 ? graph.time_of(result.ticks - 1) : 0.0;
  std::vector<std::int64_t> no_samples;  // the executor's own statistics stand in for per-tick times
  outputs.finish(result, sim, no_samples, failure, &stats);
  if (!failure.empty()) throw RunError(failure);
  return result;
}

}  // namespace trellis
