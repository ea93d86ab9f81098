// The robot's tick allocates nothing: the deployed robot graph (graphs/deploy/robot.yaml over the stand-in base)
// stepped in this process while this thread publishes pose, Joy and obstacles between the ticks; the heap
// allocations of the stepping thread are counted (io/dds/testing/alloc_counter.cpp, per thread, Cyclone included).
// Loopback only, domains 117 and 118.

#include <gtest/gtest.h>

#include <regex>

#include "deploy_test_support.h"
#include "io/dds/testing/alloc_counter.h"
#include "runtime/compiled_graph.h"
#include "runtime/metrics.h"
#include "runtime/simulator.h"

namespace {

using namespace trellis;
using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;

const bool kAlarm = install_alarm(60);

struct Counts {
  long ticks = 0;             // measured ticks (after the warm-up)
  long allocating_ticks = 0;  // ticks with at least one allocation
  std::uint64_t allocations = 0;
  std::int64_t telemetry_writes = 0;  // during the measured ticks
  double speed = 0;                   // the last command
};

Counts run_robot(std::uint32_t domain, std::int64_t telemetry_decimation) {
  Counts n;
  const std::string tag = dds::unique_discovery_tag("trellis-deploy-alloc");
  ::setenv("TRELLIS_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
  ::setenv("TRELLIS_DDS_TAG", tag.c_str(), 1);
  ::unsetenv("CYCLONEDDS_URI");
  const std::string text = std::regex_replace(read_file("graphs/deploy/robot.yaml"), std::regex("\nbase: [^\n]*"),
                                              "\nbase: " + fs::absolute("tests/deploy/graphs/field_base.yaml").string());
  LoadOptions options;
  options.sets.push_back("telemetry.decimation=" + std::to_string(telemetry_decimation));
  auto graph = compile_graph(load_graph_text(text, "robot.yaml", "graphs/deploy", options));
  const Block* telemetry = nullptr;
  for (const auto& b : graph->blocks)
    if (b.name == "telemetry") telemetry = b.block.get();
  auto telemetry_written = [&] {
    MetricsReport r;
    telemetry->report(r);
    return std::get<std::int64_t>(*r.find("dds.trellis/telemetry.written"));
  };
  Simulator sim(*graph);
  sim.initialize();
  auto p = dds::blocks::shared_participant(loopback_settings(domain, tag));
  dds::Writer<m::PoseStamped> pose(*p, "pose");
  dds::Writer<m::Joy> joy(*p, "joy");
  dds::Writer<m::ObstacleArray> obstacles(*p, "obstacles");
  dds::Reader<m::Twist> cmd(*p, "cmd_vel");
  m::PoseStamped ps{};
  ps.pose.orientation.w = 1;
  dds::Sample<m::Joy> j;
  dds::seq_resize(j->axes, 2);
  dds::seq_resize(j->buttons, 1);
  j->axes._buffer[1] = 0.45f;  // ROS layout: axes[1] forward
  dds::Sample<m::ObstacleArray> obs;
  dds::seq_resize(obs->obstacles, 2);
  obs->obstacles._buffer[0] = {0, 12, 8.1, 0, 0, 0.1};
  obs->obstacles._buffer[1] = {1, 20, 8.1, 0, 0, 0.1};
  m::Twist t{};
  std::int64_t written_at_start = 0;
  for (int k = 0; k < 3000; ++k) {
    ps.pose.position.x = 0.007 * k;
    pose.write(ps);
    dds::blocks::stamp_header(j->header, "");  // inside the stick's stamp window
    joy.write(j);
    if (k % 10 == 0) obstacles.write(obs);
    if (k == 500) written_at_start = telemetry_written();
    dds::testing::AllocCount c;
    {
      dds::testing::AllocScope scope;
      sim.step();
      c = scope.count();
    }
    if (k >= 500) {  // after warm-up: receive buffers grown, pools filled
      ++n.ticks;
      n.allocations += c.allocations;
      if (c.allocations > 0) ++n.allocating_ticks;
    }
    while (cmd.take_latest(t)) {
    }
  }
  n.telemetry_writes = telemetry_written() - written_at_start;
  n.speed = t.linear.x;
  sim.terminate();
  return n;
}

TEST(DeployAllocations, TheRobotsTickAllocatesNothing) {
  ASSERT_TRUE(dds::testing::alloc_counter_active());
  // Telemetry practically off: the readers (pose, Joy, obstacles), the controller and the writers (cmd_vel, force
  // feedback). Cyclone's serdata free list occasionally allocates a 2 kB magazine on the taking thread
  // (docs/dds.md, Allocation): at most 1 % of the ticks.
  const Counts n = run_robot(117, 1000000);
  EXPECT_GT(n.speed, 0.0) << "the controller drove (pose, Joy and obstacles arrived)";
  EXPECT_LE(n.allocating_ticks, n.ticks / 100) << n.allocations << " allocations in " << n.allocating_ticks << " of "
                                               << n.ticks << " ticks";
}

TEST(DeployAllocations, TelemetryCostsAtMostTwoAllocationsPerMessage) {
  // SharedControlTelemetry (212 bytes serialised) is written through Cyclone's unpooled path: measured one
  // malloc in the write and one in the next tick, per message; at the robot.yaml's 20 Hz that is 40 glibc
  // fast-path allocations per second on the I/O side. Bounded here so that a regression shows.
  const Counts n = run_robot(118, 5);
  EXPECT_GT(n.telemetry_writes, 400);
  EXPECT_LE(n.allocations, static_cast<std::uint64_t>(2 * n.telemetry_writes + n.ticks / 100)) << n.allocations;
}

}  // namespace
