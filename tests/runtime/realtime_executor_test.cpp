// The wall-clock executor: it ends with the graph, stops on request, counts overruns without dropping the tick,
// and always calls terminate(). Assertions are on counts and order, never on measured times.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "runtime/compiled_graph.h"
#include "runtime/realtime_executor.h"

namespace trellis {

extern bool sleeper_terminated;

namespace {

std::unique_ptr<CompiledGraph> sleeper_graph(const char* duration) {
  return compile_graph(load_graph_text(std::string(R"(
clock: {base_period: 0.01, duration: )") + duration + R"(}
blocks:
  slow: {type: test.sleeper, params: {at_tick: 3, sleep_ms: 35}}
)",
                                       "inline.yaml", "."));
}

TEST(RealtimeExecutor, RunsEveryTickOfTheGraphAndCountsAnOverrun) {
  auto g = sleeper_graph("0.1");
  Simulator sim(*g);
  sleeper_terminated = false;
  const RealtimeStats stats = RealtimeExecutor(sim, {}).run();
  EXPECT_EQ(stats.ticks, 11);  // ticks 0..10: every one runs, the slow one included
  EXPECT_GE(stats.overruns, 1);
  EXPECT_GE(stats.missed_deadlines, 3);  // a 35 ms tick passes at least three 10 ms deadlines
  EXPECT_TRUE(sleeper_terminated);
  std::string why;
  EXPECT_EQ(g->signals[g->resolve_output(*parse_port_ref("slow.ticks", {}, why)).first], 10.0);
}

TEST(RealtimeExecutor, StopsWhenAskedAndTerminatesTheBlocks) {
  auto g = sleeper_graph("forever");
  Simulator sim(*g);
  std::atomic<bool> stop{false};
  RealtimeOptions options;
  options.stop = &stop;
  sleeper_terminated = false;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const RealtimeStats stats = RealtimeExecutor(sim, options).run();
  stopper.join();
  EXPECT_GT(stats.ticks, 0);
  EXPECT_TRUE(sleeper_terminated);
}

TEST(RealtimeExecutor, RefusedPrivilegesAreWarningsNotFailures) {
  auto g = sleeper_graph("0.02");
  Simulator sim(*g);
  RealtimeOptions options;
  options.cpu = 4096;  // no such CPU: refused on any machine
  const RealtimeStats stats = RealtimeExecutor(sim, options).run();
  EXPECT_EQ(stats.ticks, 3);
  EXPECT_FALSE(stats.pinned);
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_NE(stats.warnings[0].find("CPU 4096 refused"), std::string::npos);
}

}  // namespace
}  // namespace trellis
