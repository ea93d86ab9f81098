#include "runtime/run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "runtime/graph_writer.h"
#include "runtime/signal_log.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

double percentile(std::vector<std::int64_t>& values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t index = std::min(values.size() - 1, static_cast<std::size_t>(p * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + index, values.end());
  return static_cast<double>(values[index]);
}

}  // namespace

RunResult run_simulation(CompiledGraph& graph, const std::string& output_dir) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  if (graph.runs_forever) {
    throw RunError("clock.duration is 'forever', which only a deployment runs (trellis deploy); for a simulation "
                   "give a duration, e.g. --set clock.duration=60");
  }
  fs::create_directories(output_dir);
  {
    std::ofstream resolved(fs::path(output_dir) / "graph.yaml");
    if (!resolved) throw RunError("cannot write '" + (fs::path(output_dir) / "graph.yaml").string() + "'");
    resolved << resolved_graph_yaml(graph);
  }

  RunResult result;
  Simulator sim(graph);
  CsvSignalLog log(graph, (fs::path(output_dir) / "signals.csv").string());
  SignalMetrics signal_metrics(graph);
  sim.add_observer(&log);
  sim.add_observer(&signal_metrics);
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
  const auto stop = Clock::now();
  log.flush();

  result.ticks = static_cast<std::int64_t>(tick_ns.size());
  result.sim_time_s = result.ticks > 0 ? graph.time_of(result.ticks - 1) : 0.0;
  result.wall_time_s = std::chrono::duration<double>(stop - start).count();
  MetricsReport& m = result.metrics;
  m.set("graph", graph.name);
  m.set("status", failure.empty() ? std::string("completed") : std::string("failed"));
  if (!failure.empty()) m.set("error", failure);
  m.set("ticks", result.ticks);
  m.set("sim_time_s", result.sim_time_s);
  m.set("wall_time_s", result.wall_time_s);
  m.set("base_period_s", graph.base_period.to_double());
  m.set("tick_time_ns_median", percentile(tick_ns, 0.5));
  m.set("tick_time_ns_p99", percentile(tick_ns, 0.99));
  m.set("tick_time_ns_max", tick_ns.empty() ? 0.0 : static_cast<double>(*std::max_element(tick_ns.begin(), tick_ns.end())));
  m.set("realtime_factor", result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0.0);
  const IntegratorStats s = sim.integrator_stats();
  m.set("solver", std::string(sim.integrator_name()));
  m.set("solver_steps", s.steps);
  m.set("solver_derivative_evaluations", s.derivative_evaluations);
  m.set("solver_resets", s.resets);
  signal_metrics.report(m);
  for (const CompiledBlock& b : graph.blocks) b.block->report(m);
  m.write_json((fs::path(output_dir) / "metrics.json").string());
  if (!failure.empty()) throw RunError(failure);
  return result;
}

}  // namespace trellis
