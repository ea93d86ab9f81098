#include "apps/trellis/commands.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "apps/trellis/plots.h"
#include "runtime/compiled_graph.h"
#include "runtime/dot_writer.h"
#include "runtime/run.h"

namespace trellis::cli {
namespace {

// Loads and compiles the graph named by the first positional argument; prints diagnostics on failure.
std::unique_ptr<CompiledGraph> load(const Options& o, int& status) {
  if (o.positional.size() != 1) {
    std::fprintf(stderr, "trellis: expected one graph file\n");
    status = kUsage;
    return nullptr;
  }
  try {
    auto graph = compile_graph(load_graph(o.positional[0], o.load));
    if (!o.quiet)
      for (const auto& w : graph->warnings) std::fprintf(stderr, "%s\n", w.c_str());
    // --plot-format and --log-format replace what the graph says (and graph.yaml records them).
    if (!o.log_formats.empty()) graph->spec.log_formats = o.log_formats;
    for (PlotSpec& p : graph->spec.plots)
      if (!o.plot_formats.empty()) p.formats = o.plot_formats;
    return graph;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "trellis: %zu error%s; nothing was run\n", e.diagnostics().size(),
                 e.diagnostics().size() == 1 ? "" : "s");
    status = kInvalidGraph;
    return nullptr;
  } catch (const std::exception& e) {
    // Every fault of a graph should be a GraphError at its place; this is the last resort, never an abort.
    std::fprintf(stderr, "%s: error: %s\ntrellis: 1 error; nothing was run\n", o.positional[0].c_str(), e.what());
    status = kInvalidGraph;
    return nullptr;
  }
}

// out/<graph name>, and "+<stem>" for each -p file, so that a run with other parameters never overwrites the
// plain run's folder: `run graphs/exp7.yaml -p graphs/params/cbf_table3.yaml` writes out/exp7+cbf_table3/.
// (A variant file is a graph of its own, with its own name: see load_top in runtime/graph_loader.cpp.)
std::string default_output_dir(const CompiledGraph& g, const Options& o) {
  std::string dir = "out/" + g.name;
  for (const std::string& file : o.load.override_files) dir += "+" + std::filesystem::path(file).stem().string();
  return dir;
}

std::string describe_rates(const CompiledGraph& g) {
  std::map<std::string, int> counts;
  for (const auto& b : g.blocks) ++counts[b.sample_time.str()];
  std::string s;
  for (const auto& [rate, n] : counts) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + rate;
  return s;
}

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested.store(true); }

// The handler only records the signal; the run reads it once per tick. SA_RESETHAND: a second signal, should the
// run not stop, ends the process the default way.
std::atomic<int> interrupt_signal{0};
extern "C" void record_interrupt(int sig) { interrupt_signal.store(sig); }

void catch_interrupts() {
  struct sigaction action {};
  action.sa_handler = record_interrupt;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

int run_command(const Options& o) {
  int status = kOk;
  auto graph = load(o, status);
  if (!graph) return status;
  const std::string dir = o.output.empty() ? default_output_dir(*graph, o) : o.output;
  catch_interrupts();
  RunOptions options;
  options.interrupt = &interrupt_signal;
  if (o.plots) options.write_figures = [&](const std::string& run_dir) { render_plots(*graph, run_dir); };
  try {
    const RunResult r = run_simulation(*graph, dir, options);
    if (r.interrupted_by != 0) {
      const int sig = r.interrupted_by;
      std::fprintf(stderr, "trellis: run interrupted by %s at t = %g s; what was logged is in %s/\n",
                   sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : strsignal(sig), r.sim_time_s, dir.c_str());
      return kInterruptedBase + r.interrupted_by;
    }
    if (!o.quiet) {
      std::printf("%s: %lld ticks, %.3f s simulated in %.3f s wall (%.0fx real time) -> %s/\n", graph->name.c_str(),
                  static_cast<long long>(r.ticks), r.sim_time_s, r.wall_time_s,
                  r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0, dir.c_str());
    }
    return kOk;
  } catch (const RunError& e) {
    std::fprintf(stderr, "trellis: run failed: %s\n(what was logged is in %s/)\n", e.what(), dir.c_str());
    return kRunFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kRunFailed;
  }
}

int check_command(const Options& o) {
  int status = kOk;
  auto graph = load(o, status);
  if (!graph) return status;
  if (o.quiet) return kOk;
  std::size_t wires = graph->spec.wires.size();
  std::printf("%s: ok: %zu blocks (%s), %zu wires, %zu continuous states, base period %s s, %lld ticks\n",
              graph->name.c_str(), graph->blocks.size(), describe_rates(*graph).c_str(), wires, graph->xc.size(),
              graph->base_period.to_string().c_str(), static_cast<long long>(graph->final_tick + 1));
  return kOk;
}

int blocks_command(const Options& o) {
  const Registry& registry = Registry::global();
  if (o.positional.empty()) {
    for (const BlockType* t : registry.all()) std::printf("%-28s %s\n", t->name.c_str(), t->summary.c_str());
    return kOk;
  }
  for (const auto& name : o.positional) {
    const BlockType* t = registry.find(name);
    if (t == nullptr) {
      std::fprintf(stderr, "trellis: unknown block type '%s'\n", name.c_str());
      return kUsage;
    }
    std::printf("%s\n  %s\n\n  %s\n\nparameters:\n", t->name.c_str(), t->summary.c_str(), t->doc.c_str());
    // Name, then "default VALUE" (or "required") and what a value must be, then the doc.
    for (const ParamSpec& p : t->params) {
      const std::string fallback = p.is_required() ? "required" : "default " + flow_text(*p.default_value);
      std::printf("  %-18s %s; %s\n", p.name.c_str(), fallback.c_str(), p.describe_expected().c_str());
      if (!p.doc.empty()) std::printf("  %-18s %s\n", "", p.doc.c_str());
      // A table's fields, each with its own default, unit, range or choices.
      for (const ParamSpec& f : p.fields) {
        const std::string field_fallback = f.is_required() ? "required" : "default " + flow_text(*f.default_value);
        std::printf("    .%-15s %s; %s\n", f.name.c_str(), field_fallback.c_str(), f.describe_expected().c_str());
        if (!f.doc.empty()) std::printf("    %-16s %s\n", "", f.doc.c_str());
      }
    }
    // Ports can depend on parameters: show those of the default configuration.
    try {
      std::vector<ParamValue> defaults;
      for (const ParamSpec& p : t->params) {
        if (p.is_required()) throw std::runtime_error("required parameters");
        defaults.push_back(*p.default_value);
      }
      Declarations d;
      t->make(Params(&t->params, defaults), d);
      auto width = [](int w) { return w == kInheritedWidth ? std::string("inherited") : std::to_string(w); };
      std::printf("\nports (with default parameters):\n");
      // A structured port's layout on a line of its own, so that a user learns the names to address it by.
      auto layout = [](const SignalLayout& l) {
        if (l.structured()) std::printf("      %-14s layout %s\n", "", l.str().c_str());
      };
      for (const auto& in : d.inputs()) {
        std::printf("  in  %-14s width %-9s %s%s%s\n", in.name.c_str(), width(in.width).c_str(),
                    in.feedthrough == Feedthrough::Direct ? "direct feedthrough" : "no feedthrough",
                    in.optional ? ", optional" : "", in.doc.empty() ? "" : (": " + in.doc).c_str());
        layout(in.layout);
      }
      for (const auto& out : d.outputs()) {
        std::printf("  out %-14s width %-9s %s\n", out.name.c_str(),
                    (out.width_of_input >= 0 ? "as " + d.inputs()[out.width_of_input].name : width(out.width)).c_str(),
                    out.doc.c_str());
        layout(out.layout);
      }
      std::printf("sample time: %s%s\n", d.sample_time().str().c_str(),
                  d.sample_time_overridable() ? " (set with 'sample_time')" : " (fixed)");
      if (d.continuous_states() > 0) std::printf("continuous states: %d\n", d.continuous_states());
      if (d.discrete_states() > 0) std::printf("discrete states: %d\n", d.discrete_states());
    } catch (const std::exception&) {
      std::printf("\n(ports depend on parameters that have no default)\n");
    }
  }
  return kOk;
}

int draw_command(const Options& o) {
  int status = kOk;
  auto graph = load(o, status);
  if (!graph) return status;
  const std::string dot = graph_to_dot(*graph);
  if (o.output.empty()) {
    std::fputs(dot.c_str(), stdout);
    return kOk;
  }
  std::ofstream out(o.output);
  if (!out) {
    std::fprintf(stderr, "trellis: cannot write '%s'\n", o.output.c_str());
    return kRunFailed;
  }
  out << dot;
  return kOk;
}

}  // namespace trellis::cli

namespace trellis::cli {

int deploy_command(const Options& o) {
  int status = kOk;
  auto graph = load(o, status);
  if (!graph) return status;
  const std::string dir = o.output.empty() ? default_output_dir(*graph, o) : o.output;
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  RealtimeOptions options;
  options.priority = o.rt_priority;
  options.cpu = o.cpu;
  options.lock_memory = o.lock_memory;
  options.duration_s = o.duration_s;
  options.stop = &stop_requested;
  try {
    const RunResult r = run_realtime(*graph, dir, options);
    const auto* warnings = r.metrics.find("rt_warnings");
    if (warnings != nullptr && !std::get<std::string>(*warnings).empty())
      std::fprintf(stderr, "trellis: warning: %s\n", std::get<std::string>(*warnings).c_str());
    if (!o.quiet) {
      std::printf("%s: %lld ticks on the wall clock, %lld overruns -> %s/\n", graph->name.c_str(),
                  static_cast<long long>(r.ticks), static_cast<long long>(std::get<std::int64_t>(*r.metrics.find("rt_overruns"))),
                  dir.c_str());
    }
    return kOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: deployment stopped: %s\n", e.what());
    return kRunFailed;
  }
}

}  // namespace trellis::cli
