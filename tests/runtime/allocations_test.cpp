// The stepping loop allocates no heap memory after initialisation (tests/support/allocation_counter.h counts).

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>

#include "runtime/compiled_graph.h"
#include "tests/support/allocation_counter.h"
#include "runtime/metrics.h"
#include "runtime/signal_log.h"
#include "runtime/simulator.h"


namespace trellis {
namespace {

// Twenty blocks of every basic kind: discrete sources at two rates, math, a unit delay, a hold, a continuous
// integrator and the unicycle, integrated by CVODE and restarted wherever its discrete inputs change.
const char* kTwentyBlocks = R"(
clock: {base_period: 0.01, duration: 200}
solver: {type: cvode, method: adams}
blocks:
  time: {type: sources.clock}
  wave: {type: sources.sine, params: {amplitude: [0.3], frequency: [0.1], bias: [0.8]}}
  wobble: {type: sources.sine, sample_time: 0.05, params: {amplitude: [0.2], frequency: [0.07]}}
  turn_on: {type: sources.step, params: {step_time: 3, initial: [0], final: [0.1]}}
  offset: {type: sources.constant, params: {value: [0.05]}}
  limits: {type: sources.constant, params: {value: [1, 1]}}
  yaw: {type: math.sum, params: {signs: "+++"}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  limited: {type: math.saturation, params: {lower: [-1, -0.5], upper: [1, 0.5]}}
  ratio: {type: math.product, params: {ops: "*/"}}
  robot: {type: plant.unicycle}
  pose_parts: {type: math.demux, params: {widths: [2, 1]}}
  rotate: {type: math.gain, params: {k: [[0, -1], [1, 0]]}}
  heading_gain: {type: math.gain, params: {k: 2}}
  heading_area: {type: math.integrator}
  sampled: {type: math.zero_order_hold, sample_time: 0.1}
  previous: {type: math.unit_delay, sample_time: 0.1, params: {initial: [0, 0]}}
  difference: {type: math.sum, params: {signs: "+-"}}
  scaled_time: {type: math.gain, params: {k: 0.001}}
  distance: {type: math.gain, params: {k: [[1, 1]]}}
wires:
  - wave.y -> command.u1
  - wobble.y -> yaw.u1
  - turn_on.y -> yaw.u2
  - offset.y -> yaw.u3
  - yaw.y -> command.u2
  - command.y -> ratio.u1
  - limits.y -> ratio.u2
  - ratio.y -> limited.u
  - limited.y -> robot.u
  - robot.pose -> pose_parts.u
  - pose_parts.y1 -> rotate.u
  - pose_parts.y2 -> heading_gain.u
  - heading_gain.y -> heading_area.u
  - rotate.y -> sampled.u
  - sampled.y -> previous.u
  - sampled.y -> difference.u1
  - previous.y -> difference.u2
  - difference.y -> distance.u
  - time.t -> scaled_time.u
log: {signals: [robot.pose, difference.y, heading_area.y]}
metrics:
  peak_yaw: {signal: yaw.y, reduce: max_abs}
  mean_time: {signal: scaled_time.y, reduce: mean}
)";

class Allocations : public ::testing::TestWithParam<const char*> {};

TEST_P(Allocations, TenThousandTicksOfATwentyBlockGraphAllocateNothing) {
  LoadOptions solver;
  solver.sets = {GetParam()};
  auto graph = compile_graph(load_graph_text(kTwentyBlocks, "inline.yaml", ".", solver));
  ASSERT_EQ(graph->blocks.size(), 20u);
  Simulator sim(*graph);
  const auto log_path = std::filesystem::temp_directory_path() / "trellis_allocation_test.csv";
  CsvSignalLog log(*graph, log_path.string());
  SignalMetrics metrics(*graph);
  sim.add_observer(&log);
  sim.add_observer(&metrics);
  sim.initialize();
  ASSERT_TRUE(sim.step());  // the first step: solver start-up

  int ticks = 0;
  const long allocations = testing::count_allocations([&] {
    for (; ticks < 10000 && sim.step(); ++ticks) {
    }
  });
  EXPECT_EQ(ticks, 10000);
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(sim.integrator_stats().resets, 100);  // the continuous solver really was restarted in the loop
}

INSTANTIATE_TEST_SUITE_P(EverySolver, Allocations,
                         ::testing::Values("solver.method=adams", "solver.method=bdf", "solver.type=erk",
                                           "solver.type=rk4"));

void* volatile kept = nullptr;  // volatile, so that the compiler cannot elide the allocations below

TEST(AllocationCounter, SeesAllocations) {
  void* c = nullptr;
  const long allocations = testing::count_allocations([&] {
    kept = ::operator new(64);
    c = kept;
    kept = std::malloc(64);
  });
  ::operator delete(c);
  std::free(kept);
  EXPECT_EQ(allocations, 2);
}

}  // namespace
}  // namespace trellis
