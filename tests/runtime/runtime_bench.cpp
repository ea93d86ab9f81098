// Runtime overhead benchmark (not a test): ns per tick of
//   1. a chain of 100 scalar gain blocks, against the same chain as one plain C++ loop (the floor);
//   2. the unicycle plant under CVODE (Adams) and ARKODE's ERKStep, each with a command that is constant and one
//      that changes every tick (the closed-loop case: the solver restarts every tick), and under RK4.
// Usage: runtime_bench [ticks]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace {

using Clock = std::chrono::steady_clock;
using trellis::CompiledGraph;

std::unique_ptr<CompiledGraph> compile(const std::string& yaml) {
  return trellis::compile_graph(trellis::load_graph_text(yaml, "bench.yaml", "."));
}

// Median of five repetitions of `ticks` steps, in ns per tick.
template <class Step>
double ns_per_tick(long ticks, Step step) {
  std::vector<double> runs;
  for (int rep = 0; rep < 5; ++rep) {
    const auto start = Clock::now();
    for (long k = 0; k < ticks; ++k) step(k);
    runs.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() / ticks);
  }
  std::sort(runs.begin(), runs.end());
  return runs[2];
}

double simulate(const std::string& yaml, long ticks) {
  std::vector<double> runs;
  for (int rep = 0; rep < 5; ++rep) {
    auto g = compile(yaml);
    trellis::Simulator sim(*g);
    sim.initialize();
    const auto start = Clock::now();
    for (long k = 0; k < ticks; ++k) sim.step();
    runs.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() / ticks);
  }
  std::sort(runs.begin(), runs.end());
  return runs[2];
}

}  // namespace

int main(int argc, char** argv) {
  const long ticks = argc > 1 ? std::atol(argv[1]) : 200000;
  const double k = 1.0000001;

  std::string chain = "clock: {base_period: 0.001, duration: 1000000}\nblocks:\n  time: {type: sources.clock}\n";
  for (int i = 0; i < 100; ++i) chain += "  g" + std::to_string(i) + ": {type: math.gain, params: {k: 1.0000001}}\n";
  chain += "wires:\n  - time.t -> g0.u\n";
  for (int i = 1; i < 100; ++i) chain += "  - g" + std::to_string(i - 1) + ".y -> g" + std::to_string(i) + ".u\n";
  const double runtime_chain = simulate(chain, ticks);

  volatile double sink = 0;
  const double plain_chain = ns_per_tick(ticks, [&](long tick) {
    double x = tick * 0.001;
    for (int i = 0; i < 100; ++i) x = k * x;
    sink = x;
  });

  const std::string plant = R"(
clock: {base_period: 0.01, duration: 1000000}
solver: {type: cvode, method: adams, rtol: 1.0e-6, atol: 1.0e-8}
blocks:
  command: {type: sources.constant, params: {value: [0.7, 0.2]}}
  robot: {type: plant.unicycle}
wires:
  - command.y -> robot.u
)";
  const std::string changing = R"(
clock: {base_period: 0.01, duration: 1000000}
solver: {type: cvode, method: adams, rtol: 1.0e-6, atol: 1.0e-8}
blocks:
  surge: {type: sources.sine, params: {amplitude: [0.2], frequency: [0.1], bias: [0.7]}}
  turn: {type: sources.sine, params: {amplitude: [0.3], frequency: [0.05]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - surge.y -> command.u1
  - turn.y -> command.u2
  - command.y -> robot.u
)";
  auto with_solver = [](std::string yaml, const std::string& type) {
    return yaml.replace(yaml.find("type: cvode"), 11, "type: " + type);
  };
  const double plant_constant = simulate(plant, ticks);
  const double plant_changing = simulate(changing, ticks);
  const double plant_erk_constant = simulate(with_solver(plant, "erk"), ticks);
  const double plant_erk_changing = simulate(with_solver(changing, "erk"), ticks);
  const double plant_rk4 = simulate(with_solver(changing, "rk4"), ticks);

  std::printf("ticks per measurement: %ld (median of 5)\n", ticks);
  std::printf("chain of 100 gains, runtime:     %8.1f ns/tick\n", runtime_chain);
  std::printf("chain of 100 gains, plain loop:  %8.1f ns/tick\n", plain_chain);
  std::printf("overhead ratio:                  %8.1f x (%.1f ns per block)\n", runtime_chain / plain_chain,
              (runtime_chain - plain_chain) / 100.0);
  std::printf("unicycle, CVODE, constant input: %8.1f ns/tick\n", plant_constant);
  std::printf("unicycle, CVODE, input changes every tick (restart each tick): %8.1f ns/tick\n", plant_changing);
  std::printf("unicycle, ERK, constant input:   %8.1f ns/tick\n", plant_erk_constant);
  std::printf("unicycle, ERK, input changes every tick (reset each tick):     %8.1f ns/tick\n", plant_erk_changing);
  std::printf("unicycle, RK4, input changes every tick:  %8.1f ns/tick\n", plant_rk4);
  return sink == 12345.0;  // keeps the plain loop from being optimised away
}
