// plant.base_limiter through BlockHarness (updates, hold, flags, checks) and in front of plant.unicycle in a small
// graph, where the distance travelled from rest is known exactly.

#include <gtest/gtest.h>

#include <string>

#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"
#include "runtime/simulator.h"
#include "tests/world_blocks/world_test_util.h"

namespace trellis {
namespace {

using world_test::compile_inline;
using world_test::signal;

TEST(WorldBaseLimiter, LimitsEachUpdateAgainstTheLastExecutedCommandAndFlagsIt) {
  BlockHarness b("plant.base_limiter", "{}", {.period = 0.1});
  b.initialize();
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(0.0, 0.0));  // at rest before the first update
  b.set_input("command", {1.46, 0.2});
  b.step(0.0);
  EXPECT_NEAR(b.output("u")[0], 0.3, 1e-12);
  EXPECT_EQ(b.output("u")[1], 0.2);
  EXPECT_EQ(b.output("limited"), Eigen::Vector2d(1.0, 0.0));
  b.step(0.1);
  b.step(0.2);
  b.step(0.3);
  EXPECT_EQ(b.output("u")[0], 1.0);
  EXPECT_EQ(b.output("limited"), Eigen::Vector2d(1.0, 0.0));  // saturated: still limited
  b.set_input("command", {0.9, 0.2});
  b.step(0.4);
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(0.9, 0.2));
  EXPECT_EQ(b.output("limited"), Eigen::Vector2d(0.0, 0.0));
}

TEST(WorldBaseLimiter, ParametersOutOfRangeNameTheFieldAndTheRange) {
  try {
    BlockHarness b("plant.base_limiter", "{max_du: -3}", {.period = 0.1});
    FAIL() << "constructed";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'max_du' = -3 is out of range: expected a real number in (0, inf) [m/s^2]"),
              std::string::npos)
        << e.what();
  }
}

TEST(WorldBaseLimiter, AContinuousRateIsRefused) {
  BlockHarness b("plant.base_limiter", "{}", {.period = 0.0});
  EXPECT_THROW(b.check(), std::invalid_argument);
}

// 1.46 m/s commanded from rest, the base at its default 10 Hz: 0.3, 0.6, 0.9 m/s for 0.1 s each, then 1 m/s, so
// x(T) = 0.18 + (T - 0.3) = T - 0.12 m.
TEST(WorldBaseLimiter, TheUnicycleBehindItTravelsTheLimitedDistance) {
  auto g = compile_inline(R"(
clock: {base_period: 0.01, duration: 10}
solver: {type: cvode, method: adams}
blocks:
  drive: {type: sources.constant, params: {value: [1.46, 0]}}
  base: {type: plant.base_limiter}
  robot: {type: plant.unicycle}
wires:
  - drive.y -> base.command
  - base.u -> robot.u
)");
  Simulator sim(*g);
  sim.initialize();
  while (sim.step()) {
  }
  EXPECT_NEAR(signal(*g, "robot.pose")[0], 10.0 - 0.12, 1e-5);
  EXPECT_EQ(signal(*g, "base.u")[0], 1.0);
}

}  // namespace
}  // namespace trellis
