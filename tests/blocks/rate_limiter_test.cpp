// Unit test of math.rate_limiter, the worked example of docs/writing-blocks.md.

#include <gtest/gtest.h>

#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"

namespace trellis {
namespace {

TEST(RateLimiter, RisesAndFallsAtMostAtTheConfiguredRates) {
  BlockHarness b("math.rate_limiter", "{rising: 1.0, falling: 2.0}", {.period = 0.1, .input_widths = {{"u", 2}}});
  b.initialize();
  b.set_input("u", {5.0, -5.0});
  b.step(0.0);
  EXPECT_DOUBLE_EQ(b.output("y")[0], 0.1);   // rising: 1 per second for 0.1 s
  EXPECT_DOUBLE_EQ(b.output("y")[1], -0.2);  // falling: 2 per second
  b.step(0.1);
  EXPECT_DOUBLE_EQ(b.output("y")[0], 0.2);
  b.set_input("u", {0.25, -0.3});
  b.step(0.2);
  EXPECT_DOUBLE_EQ(b.output("y")[0], 0.25);  // within reach: follows the input exactly
  EXPECT_DOUBLE_EQ(b.output("y")[1], -0.3);
}

TEST(RateLimiter, StartsAtItsInitialValue) {
  BlockHarness b("math.rate_limiter", "{initial: 3}", {.period = 0.5, .input_widths = {{"u", 1}}});
  b.initialize();
  EXPECT_DOUBLE_EQ(b.output("y")[0], 3.0);
  b.set_input("u", {3.0});
  b.step(0.0);
  EXPECT_DOUBLE_EQ(b.output("y")[0], 3.0);
}

TEST(RateLimiter, RejectsANonPositiveRateWithItsRange) {
  try {
    BlockHarness b("math.rate_limiter", "{rising: 0}");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'rising' = 0 is out of range: expected a real number in (0, inf) [1/s]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis

namespace trellis {
namespace {

TEST(BlockHarness, LeavesOptionalInputsUnconnected) {
  BlockHarness b("plant.unicycle", "{}", {.unconnected = {"d"}});
  b.initialize();
  b.set_input("u", {1.0, 0.0});
  EXPECT_DOUBLE_EQ(b.derivatives(0.0)[0], 1.0);  // the disturbance reads zeros
  EXPECT_THROW(BlockHarness("plant.unicycle", "{}", {.unconnected = {"u"}}), std::invalid_argument);
}

}  // namespace
}  // namespace trellis
