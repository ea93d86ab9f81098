// monitor.closest_pass in a small graph: a unicycle driving straight along y = 0 past two named cones, one on each
// side, so that the closest approach, its clearance and the side are known exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runtime/diagnostics.h"
#include "runtime/simulator.h"
#include "tests/world_blocks/world_test_util.h"

namespace trellis {
namespace {

using world_test::compile_inline;
using world_test::signal;

// 0.5 m/s along +X from (0, 0) for `duration` s. Left: a cone at (5, 1) (0.4 m beyond its safe circle, on the
// robot's left: passed on its right); Right: at (8, -0.8), inside by 0.2 m (on the robot's right: passed on its left).
std::string straight_past(const std::string& watched, double duration) {
  return R"(
clock: {base_period: 0.01, duration: )" + std::to_string(duration) + R"(}
solver: {type: cvode, method: adams}
blocks:
  robot: {type: plant.unicycle, params: {initial_pose: [0, 0, 0]}}
  drive: {type: sources.constant, params: {value: [0.5, 0]}}
  obstacles: {type: world.obstacles, params: {static: [[5, 1, 0.6], [8, -0.8, 1.0]], static_names: "Left, Right"}}
  pass: {type: monitor.closest_pass, params: {obstacle: )" + watched + R"(}}
wires:
  - drive.y -> robot.u
  - robot.pose -> pass.pose
  - obstacles.obstacles -> pass.obstacles
)";
}

struct Closest {
  double clearance, side;
};

Closest run(const std::string& watched, double duration) {
  auto g = compile_inline(straight_past(watched, duration));
  Simulator sim(*g);
  sim.initialize();
  while (sim.step()) {
  }
  return {signal(*g, "pass.clearance")[0], signal(*g, "pass.side")[0]};
}

TEST(WorldClosestPass, ClearanceAndSideOfTheClosestApproach) {
  const Closest left = run("Left", 30);
  EXPECT_NEAR(left.clearance, 0.4, 1e-6);
  EXPECT_EQ(left.side, 1.0);  // the cone on the robot's left: passed on its right
  const Closest right = run("Right", 30);
  EXPECT_NEAR(right.clearance, -0.2, 1e-6);
  EXPECT_EQ(right.side, -1.0);
}

TEST(WorldClosestPass, BeforeTheClosestApproachItIsTheClosestSoFar) {
  const Closest early = run("Left", 4);  // at x = 2: 3.16 m from the cone's centre, the closest so far
  EXPECT_NEAR(early.clearance, std::hypot(3.0, 1.0) - 0.6, 1e-3);
  EXPECT_EQ(early.side, 1.0);
}

TEST(WorldClosestPass, UnknownObstacleIsRefusedWithTheRecordsThereAre) {
  try {
    compile_inline(straight_past("Middle", 1));
    FAIL() << "compiled";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'Middle' is not an obstacle of the obstacles input (its records: Left, "
                                         "Right)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis
