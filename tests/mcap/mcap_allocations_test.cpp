// The MCAP log allocates nothing per tick, chunk writes included: everything is sized when the log opens.
// (A binary of its own: the allocation counter interposes the C allocator for the whole executable.)

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "runtime/compiled_graph.h"
#include "runtime/mcap_signal_log.h"
#include "runtime/simulator.h"
#include "tests/support/allocation_counter.h"

namespace trellis {
namespace {

// A unicycle driven by two sines, every signal logged at every tick: 20 001 rows of five channels, about 2 MB of
// messages, so several chunks are written inside the counted loop.
const char* kGraph = R"(
clock: {base_period: 0.01, duration: 200}
blocks:
  time: {type: sources.clock}
  wave: {type: sources.sine, params: {amplitude: [0.3], frequency: [0.1], bias: [0.8]}}
  wobble: {type: sources.sine, params: {amplitude: [0.2], frequency: [0.07]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - wave.y -> command.u1
  - wobble.y -> command.u2
  - command.y -> robot.u
log: {signals: [time.t, wave.y, wobble.y, command.y, robot.pose]}
)";

TEST(McapAllocations, TwentyThousandLoggedTicksAllocateNothing) {
  auto graph = compile_graph(load_graph_text(kGraph, "inline.yaml", "."));
  const auto path = std::filesystem::temp_directory_path() / ("trellis_mcap_alloc_" + std::to_string(::getpid()) + ".mcap");
  Simulator sim(*graph);
  McapSignalLog log(*graph, path.string());
  sim.add_observer(&log);
  sim.initialize();
  ASSERT_TRUE(sim.step());

  int ticks = 0;
  const long allocations = testing::count_allocations([&] {
    for (; sim.step(); ++ticks) {
    }
  });
  log.close();
  EXPECT_EQ(ticks, graph->final_tick - 1);  // all but the first tick, and the last (whose step returns false)
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(std::filesystem::file_size(path), 2u << 20);  // really more than one 1 MiB chunk
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace trellis
