// nmpc_controller_bench: compute per control tick of the controller blocks inside a graph (the Lyapunov-versus-
// NMPC table in docs/paper.md). Not a test.
//
//   nmpc_controller_bench GRAPH.yaml PREFIX [--repeat R] [--set key=value ...]
//
// Compiles the graph as `trellis run` does, wraps every block whose name starts with PREFIX (e.g. "controller/" or
// "tracker_scaled/") in a timing shim, runs the simulation to its end without logging, and prints the distribution
// over ticks of the summed hook time (output + update) of the wrapped blocks, with the whole tick for reference.
// Stateless output() hooks are repeated R times (default 50) and their time divided by R, so that the clock's own
// cost (~50 ns per read here) does not swamp the Lyapunov laws' nanoseconds; control.nmpc (whose output() moves
// its warm start) and every update() run once. Wall clock (steady_clock); the machine may be shared.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/metrics.h"
#include "runtime/percentile.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

using Clock = std::chrono::steady_clock;

double g_tick_ns = 0.0;  // summed over the wrapped blocks during the current tick

class TimedBlock final : public Block {
 public:
  TimedBlock(std::unique_ptr<Block> inner, int repeat) : inner_(std::move(inner)), repeat_(repeat) {}
  void check() const override { inner_->check(); }
  void initialize() override { inner_->initialize(); }
  void output(const Tick& tick) override {
    const auto t0 = Clock::now();
    for (int i = 0; i < repeat_; ++i) inner_->output(tick);
    g_tick_ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / repeat_;
  }
  void update(const Tick& tick) override {
    const auto t0 = Clock::now();
    inner_->update(tick);
    g_tick_ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  }
  void derivatives(const Tick& tick) override { inner_->derivatives(tick); }
  void report(MetricsReport& m) const override { inner_->report(m); }
  void terminate() override { inner_->terminate(); }

 private:
  std::unique_ptr<Block> inner_;
  int repeat_;
};

int run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: nmpc_controller_bench GRAPH.yaml PREFIX [--repeat R] [--set key=value ...]\n");
    return 2;
  }
  const std::string path = argv[1], prefix = argv[2];
  int repeat = 50;
  LoadOptions o;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--set" && i + 1 < argc) o.sets.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  auto graph = compile_graph(load_graph(path, o));
  int wrapped = 0;
  for (CompiledBlock& cb : graph->blocks) {
    if (cb.name.rfind(prefix, 0) != 0) continue;
    // Only discrete blocks: continuous ones are also evaluated by the integrator (none in the controllers).
    if (!cb.sample_time.is_periodic()) continue;
    const bool stateful_output = cb.type->name == "control.nmpc";
    cb.block = std::make_unique<TimedBlock>(std::move(cb.block), stateful_output ? 1 : repeat);
    ++wrapped;
  }
  Simulator sim(*graph);
  sim.initialize();
  std::vector<double> controller_ns, tick_ns;
  controller_ns.reserve(static_cast<std::size_t>(graph->final_tick + 1));
  tick_ns.reserve(static_cast<std::size_t>(graph->final_tick + 1));
  for (bool more = true; more;) {
    g_tick_ns = 0.0;
    const auto t0 = Clock::now();
    more = sim.step();
    tick_ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
    controller_ns.push_back(g_tick_ns);
  }
  sim.terminate();
  MetricsReport m;
  for (const CompiledBlock& cb : graph->blocks) cb.block->report(m);
  std::printf("graph %s, prefix '%s': %d blocks wrapped, %zu ticks, repeat %d\n", path.c_str(), prefix.c_str(),
              wrapped, tick_ns.size(), repeat);
  std::printf("controller_us median %.3f p99 %.3f max %.3f mean %.3f\n", percentile(controller_ns, 0.5) / 1e3,
              percentile(controller_ns, 0.99) / 1e3, *std::max_element(controller_ns.begin(), controller_ns.end()) / 1e3,
              [&] {
                double s = 0;
                for (double v : controller_ns) s += v;
                return s / static_cast<double>(controller_ns.size()) / 1e3;
              }());
  std::printf("tick_us (whole tick, controller repeated) median %.3f p99 %.3f\n", percentile(tick_ns, 0.5) / 1e3,
              percentile(tick_ns, 0.99) / 1e3);
  if (m.find("nmpc_calls") != nullptr) std::printf("block metrics %s\n", m.to_json().c_str());
  return 0;
}

}  // namespace
}  // namespace trellis

int main(int argc, char** argv) { return trellis::run(argc, argv); }
