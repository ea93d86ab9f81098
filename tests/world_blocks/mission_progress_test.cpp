// monitor.mission_progress: progress along the mission path, the passage beside an obstacle, stalls and the
// no-passage verdicts of the safety campaigns; and monitor.limits' executed input.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "blocks/monitor/mission_progress.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"

namespace trellis {
namespace {

using laws::Circle;
using laws::Segment;

// An aisle along +X: tree lines at y = +-1.35 (2.7 m apart, the LIDO aisles), x in [0, 25].
const std::vector<Segment> kAisle = {{{0, 1.35}, {25, 1.35}}, {{0, -1.35}, {25, -1.35}}};

TEST(MissionPassage, TheCentreNeedsACorridorBesideTheSafeCircleAndHalfTheFootprintFromTheRows) {
  // A cone on the aisle's centre with a 0.6 m safe circle (the robot's 0.5 m half-width in it): 1.35 - 0.6 - 0.5
  // = 0.25 m of corridor for the centre on each side, a passage (min_corridor 0.1 m).
  const auto g = laws::passage_gaps({{10, 0}, 0.6}, {1, 0}, kAisle, {}, 0.5, 5.0);
  EXPECT_NEAR(g.left, 0.25, 1e-12);
  EXPECT_NEAR(g.right, 0.25, 1e-12);
  EXPECT_TRUE(laws::passage_exists(g, 0.1));
  // A 0.8 m safe circle leaves 0.05 m each side: no passage.
  EXPECT_FALSE(laws::passage_exists(laws::passage_gaps({{10, 0}, 0.8}, {1, 0}, kAisle, {}, 0.5, 5.0), 0.1));
  // 0.4 m to the left: none on its left, 0.65 m on its right ...
  const auto off = laws::passage_gaps({{10, 0.4}, 0.6}, {1, 0}, kAisle, {}, 0.5, 5.0);
  EXPECT_NEAR(off.left, -0.15, 1e-12);
  EXPECT_NEAR(off.right, 0.65, 1e-12);
  EXPECT_TRUE(laws::passage_exists(off, 0.1));
  // ... unless another safe circle closes that side (less its own radius only: it bounds the centre already).
  const Circle other{{10.3, -0.6}, 0.5};
  const auto narrowed = laws::passage_gaps({{10, 0.4}, 0.6}, {1, 0}, kAisle, {&other, 1}, 0.5, 5.0);
  EXPECT_NEAR(narrowed.right, std::hypot(0.3, 1.0) - 1.1, 1e-12);
  EXPECT_FALSE(laws::passage_exists(narrowed, 0.1));
}

TEST(MissionPassage, InTheHeadlandTheOpenSideIsAPassage) {
  // Obs2 of the field set (-1.2, -3.8), beyond the row ends x = 0, the path turning along -Y: the row end
  // (0, -4.05) leaves 0.13 m of corridor on one side, nothing bounds the other (open_gap).
  const std::vector<Segment> rows = {{{0, -1.35}, {25, -1.35}}, {{0, -4.05}, {25, -4.05}}};
  const auto g = laws::passage_gaps({{-1.2, -3.8}, 0.6}, {0, -1}, rows, {}, 0.5, 5.0);
  EXPECT_NEAR(std::min(g.left, g.right), std::hypot(1.2, 0.25) - 0.6 - 0.5, 1e-12);
  EXPECT_EQ(std::max(g.left, g.right), 5.0);
  EXPECT_TRUE(laws::passage_exists(g, 0.1));
}

TEST(MissionPath, NearestPointIsSoughtInTheWindowOnly) {
  // Two legs of a serpentine 2.7 m apart: (0, 0) -> (10, 0) -> (10, 2.7) -> (0, 2.7).
  const laws::MissionPath path({{0, 0}, {10, 0}, {10, 2.7}, {0, 2.7}});
  EXPECT_NEAR(path.length(), 22.7, 1e-12);
  // A point nearer the second leg, but the window ends in the first.
  const auto first = path.nearest({3, 2.0}, 0, 8);
  EXPECT_NEAR(first.s, 3.0, 1e-12);
  EXPECT_NEAR(first.distance, 2.0, 1e-12);
  const auto anywhere = path.nearest({3, 2.0}, 0, 100);
  EXPECT_NEAR(anywhere.s, 10 + 2.7 + 7, 1e-12);
  EXPECT_NEAR(anywhere.tangent.x(), -1.0, 1e-12);
  EXPECT_THROW(laws::MissionPath({{0, 0}}), std::invalid_argument);
  EXPECT_THROW(laws::MissionPath({{0, 0}, {0, 0}}), std::invalid_argument);
}

// A 30 m aisle: the path along y = 0, tree lines at +-1.35.
constexpr const char* kAisleMonitor =
    "{waypoints: [[0, 0], [30, 0]], tree_rows: [[0, 1.35, 30, 1.35], [0, -1.35, 30, -1.35]]}";

struct Monitor {
  BlockHarness b{"monitor.mission_progress", kAisleMonitor, {.period = 0.05, .input_widths = {{"obstacles", 5}}}};
  Monitor() { b.initialize(); }
  void at(double t, double x, std::vector<double> obstacle, double u = 0.0, double finished = 0.0) {
    b.set_input("pose", {x, 0.0, 0.0});
    b.set_input("obstacles", obstacle);
    b.set_input("finished", {finished});
    b.set_input("u", {u, 0.0});
    b.step(t);
  }
  double operator[](const char* output) const { return b.output(output)[0]; }
};

const std::vector<double> kNone = {0, 0, 0, 0, 0};

TEST(MissionProgressBlock, TenSecondsWithoutProgressWithAPassageIsAStall) {
  Monitor m;
  double t = 0.0;
  for (; t <= 5.0 + 1e-9; t += 0.05) m.at(t, 0.5 * t, kNone, 0.5);  // 2.5 m in 5 s
  EXPECT_NEAR(m["progress"], 2.5, 1e-9);
  EXPECT_EQ(m["stalled"], 0.0);
  // Standing at x = 2.5 from t = 5 s: stalled from 15 s on, not before.
  for (; t < 14.9; t += 0.05) {
    m.at(t, 2.5, kNone);
    ASSERT_EQ(m["stalled"], 0.0) << t;
  }
  for (; t <= 15.05; t += 0.05) m.at(t, 2.5, kNone);
  EXPECT_EQ(m["stalled"], 1.0);
  EXPECT_EQ(m["blocked"], 0.0);
  EXPECT_EQ(m["unfinished_feasible"], 1.0);  // the verdict if it ended now
  EXPECT_TRUE(std::isnan(m["no_passage_moving"]));
  // Backing away is no progress (nor is the 2 m back and forth); driving on ends the stall.
  m.at(t += 0.05, 0.5, kNone);
  EXPECT_EQ(m["stalled"], 1.0);
  EXPECT_NEAR(m["progress"], 2.5, 1e-9);
  m.at(t += 0.05, 2.7, kNone);
  EXPECT_EQ(m["stalled"], 0.0);
  // Finished: no stall, the mission is done.
  for (double end = t + 12; t < end; t += 0.05) m.at(t, 2.7, kNone, 0.0, 1.0);
  EXPECT_EQ(m["stalled"], 0.0);
  EXPECT_EQ(m["unfinished_feasible"], 0.0);
}

TEST(MissionProgressBlock, ABlockedAisleIsNoStallButANoPassageScenarioThatMustEndStopped) {
  Monitor m;
  const std::vector<double> centred = {6, 0, 0, 0, 0.8};   // a wide cone on the centre: 0.05 m each side
  const std::vector<double> offset = {6, 0.4, 0, 0, 0.8};  // 0.45 m on its right
  double t = 0.0;
  for (; t < 20.0; t += 0.05) m.at(t, 4.0, offset);
  EXPECT_EQ(m["blocked"], 0.0);
  EXPECT_EQ(m["stalled"], 1.0);  // a passage, unused for 20 s
  for (double end = t + 20; t < end; t += 0.05) m.at(t, 4.0, centred);
  EXPECT_EQ(m["blocked"], 1.0);
  EXPECT_EQ(m["stalled"], 0.0);
  EXPECT_EQ(m["no_passage"], 1.0);
  EXPECT_TRUE(std::isnan(m["unfinished_feasible"]));  // not a feasible mission: no verdict
  EXPECT_EQ(m["no_passage_moving"], 0.0);              // stopped
  m.at(t, 4.0, centred, 0.05);
  EXPECT_EQ(m["no_passage_moving"], 1.0);              // still moving
  // Out of reach (3 m from the safe circle) the cone does not block the robot.
  m.at(t += 0.05, 4.0, {9, 0, 0, 0, 0.8});
  EXPECT_EQ(m["blocked"], 0.0);
  // A cone on the next aisle's centre (2.7 m across) is not on the robot's way.
  m.at(t += 0.05, 4.0, {6, 2.7, 0, 0, 0.8});
  EXPECT_EQ(m["blocked"], 0.0);
}

TEST(MissionProgressBlock, AStandingConeThatBlocksThePathAnywhereMakesANoPassageScenarioForEveryController) {
  Monitor m;
  // A wide cone on the aisle's centre 16 m ahead (out of reach): the scenario has no passage from the start, though
  // the robot is not blocked yet; the verdicts hold even if a controller drives through it and finishes.
  m.at(0.0, 4.0, {20, 0, 0, 0, 0.8}, 0.5);
  EXPECT_EQ(m["static_block"], 1.0);
  EXPECT_EQ(m["blocked"], 0.0);
  EXPECT_EQ(m["no_passage"], 1.0);
  EXPECT_TRUE(std::isnan(m["unfinished_feasible"]));
  EXPECT_EQ(m["no_passage_moving"], 1.0);
  m.at(0.05, 30.0, {20, 0, 0, 0, 0.8}, 0.0, 1.0);
  EXPECT_EQ(m["no_passage"], 1.0);
  EXPECT_TRUE(std::isnan(m["unfinished_feasible"]));
  EXPECT_EQ(m["no_passage_moving"], 0.0);
  // The same cone moving along the aisle blocks only where it is: no static block, a feasible scenario.
  Monitor moving;
  moving.at(0.0, 4.0, {20, 0, -0.3, 0, 0.8}, 0.5);
  EXPECT_EQ(moving["static_block"], 0.0);
  EXPECT_EQ(moving["no_passage"], 0.0);
  EXPECT_EQ(moving["unfinished_feasible"], 1.0);
}

TEST(MissionProgressBlock, RefusesAPathGivenTwiceOrNotAtAll) {
  EXPECT_THROW(BlockHarness("monitor.mission_progress", "{}"), GraphError);
  EXPECT_THROW(BlockHarness("monitor.mission_progress", "{waypoints: [[0, 0], [1, 0]], reference: x.csv}"), GraphError);
  EXPECT_THROW(BlockHarness("monitor.mission_progress", "{waypoints: [[0, 0], [0, 0]]}"), GraphError);
}

TEST(WorldLimits, FlagsTheExecutedCommandBesideTheCommanded) {
  BlockHarness b("monitor.limits");
  b.initialize();
  b.set_input("u", {1.4, -2.5});        // commanded beyond both limits
  b.set_input("executed", {1.0, -2.0});  // a limiter's output at them: not beyond
  b.step(0.0);
  EXPECT_EQ(b.output("exceeded")[0], 1.0);
  EXPECT_EQ(b.output("exceeded")[1], 1.0);
  EXPECT_EQ(b.output("executed_exceeded")[0], 0.0);
  EXPECT_EQ(b.output("executed_exceeded")[1], 0.0);
  b.set_input("executed", {1.01, 0.0});
  b.step(0.01);
  EXPECT_EQ(b.output("executed_exceeded")[0], 1.0);
  EXPECT_EQ(b.output("executed_exceeded")[1], 0.0);
  // A tolerance forgives the rounding of a command held at its limit, not more.
  BlockHarness tolerant("monitor.limits", "{tolerance: 1.0e-9}");
  tolerant.initialize();
  tolerant.set_input("u", {1.0 + 4e-11, 2.0 + 1e-10});
  tolerant.set_input("executed", {1.0 + 2e-9, 0.0});
  tolerant.step(0.0);
  EXPECT_EQ(tolerant.output("exceeded")[0], 0.0);
  EXPECT_EQ(tolerant.output("exceeded")[1], 0.0);
  EXPECT_EQ(tolerant.output("executed_exceeded")[0], 1.0);
  EXPECT_DOUBLE_EQ(tolerant.output("utilisation")[0], 1.0 + 4e-11);  // against the limit itself
}

}  // namespace
}  // namespace trellis
