#include "runtime/run.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>

#include "runtime/graph_writer.h"
#include "runtime/input_file.h"
#include "runtime/mcap_signal_log.h"
#include "runtime/output_file.h"
#include "runtime/output_formats.h"
#include "runtime/percentile.h"
#include "runtime/signal_log.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

std::string path_in(const std::string& dir, const std::string& file) { return (fs::path(dir) / file).string(); }

// Whether a figure's file name stays inside the run folder (only such files are ever removed).
bool inside_run_folder(const std::string& file) {
  const fs::path p = fs::path(file).lexically_normal();
  return !p.empty() && p.is_relative() && *p.begin() != "..";
}

// The figures an earlier run's graph.yaml names; none when it is not a graph that a run wrote.
std::vector<std::string> figures_of_earlier_run(const std::string& graph_yaml) {
  std::string why;
  const std::optional<std::string> text = read_input_file(graph_yaml, why);
  if (!text) return {};
  std::vector<std::string> files;
  try {
    const YAML::Node root = YAML::Load(*text);
    if (!root.IsMap() || !root["plots"].IsSequence()) return {};
    for (const YAML::Node& plot : root["plots"]) {
      if (!plot.IsMap() || !plot["file"].IsScalar()) continue;
      files.push_back(plot["file"].Scalar());
      if (!plot["formats"].IsSequence()) continue;
      for (const YAML::Node& format : plot["formats"]) {
        if (format.IsScalar())
          files.push_back(fs::path(plot["file"].Scalar()).replace_extension(format.Scalar()).string());
      }
    }
  } catch (const YAML::Exception&) {
    return {};
  }
  return files;
}

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

// The run's own figures, the graph's reductions and what blocks report, in metrics.json's order.
void report_run(const CompiledGraph& graph, const Simulator& sim, RunResult& result, std::vector<std::int64_t>& tick_ns,
                const std::string& failure, const RealtimeStats* realtime, const SignalMetrics& signal_metrics) {
  MetricsReport& m = result.metrics;
  m.set("graph", graph.name);
  m.set("status", std::string(!failure.empty() ? "failed" : result.interrupted_by != 0 ? "interrupted" : "completed"));
  if (!failure.empty()) m.set("error", failure);
  if (result.interrupted_by != 0) m.set("interrupted_by", signal_name(result.interrupted_by));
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
  if (realtime != nullptr) {
    m.set("tick_time_ns_median", realtime->compute_ns_median);
    m.set("tick_time_ns_p99", realtime->compute_ns_p99);
    m.set("tick_time_ns_max", realtime->compute_ns_max);
    realtime->report(m);
  }
  signal_metrics.report(m);
  for (const CompiledBlock& b : graph.blocks) b.block->report(m);
}

// Initializes `sim` and steps it to its final tick (or until options.interrupt is set), timing each tick; a
// failure is caught into `failure` ("at t = ... s (tick k): why"). Terminates the blocks either way.
RunResult step_to_the_end(Simulator& sim, const RunOptions& options, std::vector<std::int64_t>& tick_ns,
                          std::string& failure) {
  using Clock = std::chrono::steady_clock;
  const CompiledGraph& graph = sim.graph();
  tick_ns.reserve(static_cast<std::size_t>(graph.final_tick + 1));
  RunResult result;
  const auto start = Clock::now();
  try {
    sim.initialize();
    for (bool more = true; more;) {
      if (options.interrupt != nullptr && (result.interrupted_by = options.interrupt->load()) != 0) break;
      const auto before = Clock::now();
      more = sim.step();
      tick_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - before).count());
    }
  } catch (const std::exception& e) {
    failure = "at t = " + std::to_string(sim.time()) + " s (tick " + std::to_string(sim.next_tick()) + "): " + e.what();
  }
  sim.terminate();
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.ticks = static_cast<std::int64_t>(tick_ns.size());
  result.sim_time_s = result.ticks > 0 ? graph.time_of(result.ticks - 1) : 0.0;
  return result;
}

// Prepares the run folder and writes graph.yaml; opens the logs (as signals.csv.partial, and signals.mcap.partial
// when the graph asks for MCAP); the caller runs the ticks, then finish() completes the files.
class RunOutputs {
 public:
  RunOutputs(CompiledGraph& graph, const std::string& dir, Simulator& sim)
      : graph_(graph), dir_(dir), log_(graph, prepare(graph, dir)), signal_metrics_(graph) {
    sim.add_observer(&log_);
    if (logs_mcap(graph.spec)) {
      mcap_ = std::make_unique<McapSignalLog>(graph, partial_path(path_in(dir, "signals.mcap")));
      sim.add_observer(mcap_.get());
    }
    sim.add_observer(&signal_metrics_);
  }

  CsvSignalLog& log() { return log_; }

  // Closes the logs and renames them to signals.csv and signals.mcap (unless writing failed), writes the figures of a completed
  // run, and last metrics.json: the run's own figures, the graph's reductions, and what blocks report. A failure
  // of any of these becomes `failure`, unless the run had failed already; throws RunError when metrics.json
  // itself cannot be written.
  void finish(RunResult& result, const Simulator& sim, std::vector<std::int64_t>& tick_ns, std::string& failure,
              const RealtimeStats* realtime, const RunOptions& options) {
    const std::string log_path = path_in(dir_, "signals.csv");
    try {
      log_.close();
      commit_partial(log_path);
    } catch (const OutputError& e) {
      if (failure.empty()) failure = e.what();
    }
    if (mcap_) {
      try {
        mcap_->close();
        commit_partial(path_in(dir_, "signals.mcap"));
      } catch (const OutputError& e) {
        if (failure.empty()) failure = e.what();
      }
    }
    if (failure.empty() && result.interrupted_by == 0 && options.write_figures) {
      try {
        options.write_figures(dir_);
      } catch (const std::exception& e) {
        failure = std::string("figures: ") + e.what();
      }
    }
    report_run(graph_, sim, result, tick_ns, failure, realtime, signal_metrics_);
    MetricsReport& m = result.metrics;
    try {
      m.write_json(path_in(dir_, "metrics.json"));
    } catch (const OutputError& e) {
      throw RunError(failure.empty() ? std::string(e.what()) : failure + "; and " + e.what());
    }
  }

 private:
  // The folder, cleared of an earlier run, with graph.yaml; returns the path the log streams to.
  static std::string prepare(CompiledGraph& graph, const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw RunError("cannot create the output folder '" + dir + "': " + ec.message());
    remove_earlier_run(graph, dir);
    try {
      write_file_atomically(path_in(dir, "graph.yaml"), resolved_graph_yaml(graph));
    } catch (const OutputError& e) {
      throw RunError(e.what());
    }
    return partial_path(path_in(dir, "signals.csv"));
  }

  CompiledGraph& graph_;
  std::string dir_;
  CsvSignalLog log_;
  std::unique_ptr<McapSignalLog> mcap_;  // log: formats lists mcap
  SignalMetrics signal_metrics_;
};

}  // namespace

void remove_earlier_run(const CompiledGraph& graph, const std::string& dir) {
  std::vector<std::string> files = {"signals.csv", "signals.mcap", "metrics.json", "graph.yaml"};
  for (const std::string& f : figures_of_earlier_run(path_in(dir, "graph.yaml"))) files.push_back(f);
  for (const PlotSpec& p : graph.spec.plots) {
    for (const std::string& f : figure_files(p)) files.push_back(f);
  }
  for (const std::string& f : files) {
    if (!inside_run_folder(f)) continue;
    const fs::path path = fs::path(dir) / f;
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(path, ec);
    if (!fs::is_regular_file(status) && !fs::is_symlink(status)) continue;  // absent, or not a file a run wrote
    if (!fs::remove(path, ec) && ec)
      throw RunError("cannot remove the earlier run's '" + path.string() + "': " + ec.message());
  }
}

RunResult run_simulation(CompiledGraph& graph, const std::string& output_dir, const RunOptions& options) {
  if (graph.runs_forever) {
    throw RunError("clock.duration is 'forever', which only a deployment runs (trellis deploy); for a simulation "
                   "give a duration, e.g. --set clock.duration=60");
  }
  Simulator sim(graph);
  RunOutputs outputs(graph, output_dir, sim);
  std::vector<std::int64_t> tick_ns;
  std::string failure;
  RunResult result = step_to_the_end(sim, options, tick_ns, failure);
  outputs.finish(result, sim, tick_ns, failure, nullptr, options);
  if (!failure.empty()) throw RunError(failure);
  return result;
}

RunResult run_for_metrics(CompiledGraph& graph, const RunOptions& options) {
  if (graph.runs_forever) throw RunError("clock.duration is 'forever', which only a deployment runs");
  Simulator sim(graph);
  SignalMetrics signal_metrics(graph);
  sim.add_observer(&signal_metrics);
  std::vector<std::int64_t> tick_ns;
  std::string failure;
  RunResult result = step_to_the_end(sim, options, tick_ns, failure);
  report_run(graph, sim, result, tick_ns, failure, nullptr, signal_metrics);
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
  outputs.finish(result, sim, no_samples, failure, &stats, RunOptions{});
  if (!failure.empty()) throw RunError(failure);
  return result;
}

}  // namespace trellis
