// The safety.filter block through BlockHarness (the law's numbers passed through, parameter and width errors,
// non-finite inputs, no allocation while it ticks), and the graphs that use it: the filtered shared controller
// in Exp 7 and Exp 2A.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "blocks/controller/safety/filter.h"
#include "runtime/block_harness.h"
#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"
#include "runtime/graph_spec.h"
#include "runtime/run.h"
#include "tests/support/allocation_counter.h"

namespace trellis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* kRows = "{tree_rows: [[0, 1.35, 25, 1.35], [0, -1.35, 25, -1.35]]}";

HarnessOptions options(int obstacles = 2) { return {.period = 0.01, .input_widths = {{"obstacles", 5 * obstacles}}}; }

std::string error_of(const std::string& params, HarnessOptions o = options()) {
  try {
    BlockHarness b("safety.filter", params, o);
    b.check();
  } catch (const GraphError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(FilterBlock, PassesTheLawsCommandThroughAndCarriesItsPreviousCommand) {
  BlockHarness b("safety.filter", kRows, options());
  b.check();
  b.initialize();
  const std::vector<double> obstacles = {6, 0.2, 0, 0, 0.6, 3, -0.8, 0.3, 0, 0.6};
  laws::ObstacleSet set;
  set.push({6, 0.2, 0, 0, 0.6});
  set.push({3, -0.8, 0.3, 0, 0.6});
  const std::vector<laws::RowSegment> rows = {{0, 1.35, 25, 1.35}, {0, -1.35, 25, -1.35}};
  laws::Pose2 pose{1, 0, 0.1};
  laws::VelocityCommand previous;
  b.set_input("obstacles", obstacles);
  b.set_input("goal", {25.0, 0.0});  // the point the slide heads for
  const laws::FilterGoal goal{25.0, 0.0, true};
  int active_ticks = 0;
  for (int k = 0; k < 600; ++k) {  // 6 s: the robot reaches both obstacles
    const laws::VelocityCommand desired{1.0, 0.3 * std::sin(0.05 * k)};
    const laws::FilterOutput law = laws::safety_filter(pose, desired, previous, set, rows, {}, 0.01, goal);
    b.set_input("pose", {pose.x, pose.y, pose.psi});
    b.set_input("u_d", {desired.u, desired.r});
    b.step(0.01 * k, k);
    ASSERT_EQ(b.output("u")[0], law.command.u) << "tick " << k;
    ASSERT_EQ(b.output("u")[1], law.command.r) << "tick " << k;
    ASSERT_EQ(b.output("active")[0], static_cast<double>(law.active));
    ASSERT_EQ(b.output("backup")[0], law.backup ? 1.0 : 0.0);
    ASSERT_EQ(b.output("min_barrier")[0], law.min_barrier);
    active_ticks += law.active > 0;
    previous = law.command;
    pose = {pose.x + 0.01 * previous.u * std::cos(pose.psi), pose.y + 0.01 * previous.u * std::sin(pose.psi),
            pose.psi + 0.01 * previous.r};
  }
  EXPECT_GT(active_ticks, 10);  // the obstacles ahead did constrain the command
}

TEST(FilterBlock, ReportsBadParametersAndWidthsWithTheFieldAndItsRange) {
  EXPECT_NE(error_of("{max_u: -1}").find("max_u"), std::string::npos) << error_of("{max_u: -1}");
  EXPECT_NE(error_of("{lookahead: 0}").find("lookahead"), std::string::npos);
  std::string many = "{tree_rows: [";
  for (int i = 0; i < 33; ++i) many += std::string(i ? ", " : "") + "[0, 0, 1, 1]";
  many += "]}";
  EXPECT_NE(error_of(many).find("at most 32"), std::string::npos) << error_of(many);
  EXPECT_NE(error_of("{}", {.period = 0.0, .input_widths = {{"obstacles", 5}}}).find("periodic sample time"),
            std::string::npos);
  EXPECT_NE(error_of("{}", {.period = 0.01, .input_widths = {{"obstacles", 7}}}).find("5 per obstacle"),
            std::string::npos);
  EXPECT_EQ(error_of(kRows), "");
}

TEST(FilterBlock, ANonFinitePoseOrCommandBrakes) {
  BlockHarness b("safety.filter", kRows, options(1));
  b.initialize();
  b.set_input("obstacles", {20, 0, 0, 0, 0.6});
  b.set_input("pose", {1, 0, 0});
  b.set_input("u_d", {1.0, 0.0});
  for (int k = 0; k < 50; ++k) b.step(0.01 * k, k);
  const double u = b.output("u")[0];
  ASSERT_GT(u, 0.9);
  b.set_input("pose", {kNaN, 0, 0});
  b.step(0.5, 50);
  EXPECT_EQ(b.output("backup")[0], 1.0);
  EXPECT_NEAR(b.output("u")[0], u - 0.03, 1e-12);  // the brake at 3 m/s^2 for 10 ms
  b.set_input("pose", {1, 0, 0});
  b.set_input("u_d", {kNaN, 0.0});
  b.step(0.51, 51);
  EXPECT_NEAR(b.output("u")[0], u - 0.06, 1e-12);
  b.set_input("obstacles", {kNaN, 0, 0, 0, 0.6});  // an unusable slot carries no obstacle
  b.set_input("u_d", {1.0, 0.0});
  b.step(0.52, 52);
  EXPECT_EQ(b.output("backup")[0], 0.0);
  EXPECT_GT(b.output("min_barrier")[0], 0.0);  // the rows' margin only
}

TEST(FilterBlock, TicksWithoutAllocating) {
  BlockHarness b("safety.filter", kRows, options());
  b.initialize();
  b.set_input("obstacles", {6, 0.2, 0, 0, 0.6, 3, -0.8, 0.3, 0, 0.6});
  b.set_input("pose", {1, 0, 0.1});
  b.set_input("u_d", {1.0, 0.5});
  const long allocations = testing::count_allocations([&] {
    for (int k = 0; k < 1000; ++k) b.step(0.01 * k, k);
  });
  EXPECT_EQ(allocations, 0);
}

// The graphs with the filter after the blend: Exp 7 and Exp 2A, the first 60 s. The robot stays out of the safe
// circles and off the tree lines, the executed command within the Husky's limits.
double metric(const RunResult& r, const std::string& name) {
  const MetricsReport::Value* v = r.metrics.find(name);
  if (v == nullptr) throw std::runtime_error("no metric '" + name + "'");
  if (const double* d = std::get_if<double>(v)) return *d;
  return static_cast<double>(std::get<std::int64_t>(*v));
}

void expect_filtered_run_is_safe(const std::string& graph) {
  LoadOptions o;
  o.sets = {"clock.duration=60"};
  auto compiled = compile_graph(load_graph(graph, o));
  const RunResult r = run_for_metrics(*compiled);
  EXPECT_GE(metric(r, "min_obstacle_clearance"), 0.0) << graph;
  EXPECT_EQ(metric(r, "row_crossings"), 0.0) << graph;
  EXPECT_GE(metric(r, "min_row_clearance"), 0.0) << graph;
  EXPECT_LE(metric(r, "max_abs_u"), 1.0 + 1e-12) << graph;
  EXPECT_LE(metric(r, "max_abs_r"), 2.0 + 1e-12) << graph;
  EXPECT_GT(metric(r, "filter_active_s"), 0.0) << graph;  // the filter did act in these 60 s
}

TEST(FilterGraphs, Exp7WithTheFilterStaysSafe) { expect_filtered_run_is_safe("graphs/exp7_filtered.yaml"); }
TEST(FilterGraphs, Exp2aWithTheFilterStaysSafe) { expect_filtered_run_is_safe("graphs/exp2a_filtered.yaml"); }

}  // namespace
}  // namespace trellis
