#include "io/plot/ticks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trellis::plot {
namespace {

void expect_values(const Ticks& ticks, const std::vector<double>& expected) {
  ASSERT_EQ(ticks.values.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(ticks.values[i], expected[i]) << "tick " << i;
}

TEST(PlotTicks, CoversZeroToNinePointSevenInStepsOfTwo) {
  const Ticks ticks = nice_ticks(0, 9.7, 6);
  expect_values(ticks, {0, 2, 4, 6, 8, 10});
  EXPECT_DOUBLE_EQ(ticks.step, 2);
}

TEST(PlotTicks, SmallSymmetricRange) {
  const Ticks ticks = nice_ticks(-0.003, 0.004, 6);
  expect_values(ticks, {-0.004, -0.002, 0, 0.002, 0.004});
  EXPECT_EQ(ticks.mantissa, 2);
  EXPECT_EQ(ticks.exponent, -3);
}

TEST(PlotTicks, ValuesAreExactDecimals) {
  // Built from integers, so 0.6 is the double nearest 0.6, not 3 * 0.2 = 0.6000000000000001.
  const Ticks ticks = nice_ticks(0, 1, 6);
  expect_values(ticks, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(ticks.values[3], 0.6);
}

TEST(PlotTicks, TakesTheSmallestStepThatFits) {
  EXPECT_DOUBLE_EQ(nice_ticks(0, 100, 11).step, 10);
  EXPECT_DOUBLE_EQ(nice_ticks(0, 100, 10).step, 20);
  EXPECT_DOUBLE_EQ(nice_ticks(0, 100, 3).step, 50);
}

TEST(PlotTicks, NeverMoreThanAllowed) {
  const double ranges[][2] = {{0, 1},          {-7.3, 12.9},     {1e-9, 3e-9}, {-1e300, 1e300},
                              {-8e307, 8e307}, {1e15, 1e15 + 7}, {0.55, 0.95}};
  for (const auto& range : ranges) {
    for (int max_ticks = 3; max_ticks <= 12; ++max_ticks) {
      const Ticks ticks = nice_ticks(range[0], range[1], max_ticks);
      ASSERT_FALSE(ticks.values.empty()) << range[0] << ".." << range[1];
      EXPECT_LE(ticks.values.size(), static_cast<std::size_t>(max_ticks)) << range[0] << ".." << range[1];
      EXPECT_LE(ticks.values.front(), range[0]);
      EXPECT_GE(ticks.values.back(), range[1]);
      for (double value : ticks.values) EXPECT_TRUE(std::isfinite(value));
    }
  }
}

TEST(PlotTicks, NoInfiniteTicksNearTheLargestDouble) {
  // Covering +-1.7e308 would need a tick beyond DBL_MAX; no ticks is the honest answer.
  for (double value : nice_ticks(-1.7e308, 1.7e308, 6).values) EXPECT_TRUE(std::isfinite(value));
}

TEST(PlotTicks, EmptyOrNonFiniteRangesGiveNoTicks) {
  EXPECT_TRUE(nice_ticks(1, 1, 6).values.empty());
  EXPECT_TRUE(nice_ticks(2, 1, 6).values.empty());
  EXPECT_TRUE(nice_ticks(0, INFINITY, 6).values.empty());
  EXPECT_TRUE(nice_ticks(NAN, 1, 6).values.empty());
}

TEST(PlotTicks, WithinKeepsOnlyTicksInsideTheLimits) {
  expect_values(ticks_within(nice_ticks(-0.5, 10.2, 8), -0.5, 10.2), {0, 2, 4, 6, 8, 10});
}

TEST(PlotTicks, LabelsShareTheirDecimalsAndUseAUnicodeMinus) {
  Ticks ticks = nice_ticks(-1, 1, 5);
  EXPECT_EQ(tick_labels(ticks), (std::vector<std::string>{"\u22121.0", "\u22120.5", "0.0", "0.5", "1.0"}));
  ticks = nice_ticks(0, 9.7, 6);
  EXPECT_EQ(tick_labels(ticks), (std::vector<std::string>{"0", "2", "4", "6", "8", "10"}));
  ticks = nice_ticks(-0.003, 0.004, 6);
  EXPECT_EQ(tick_labels(ticks)[0], "\u22120.004");
}

TEST(PlotTicks, LargeAndTinyValuesUseScientificNotation) {
  EXPECT_EQ(tick_labels(nice_ticks(0, 4e6, 5)), (std::vector<std::string>{"0", "1e6", "2e6", "3e6", "4e6"}));
  EXPECT_EQ(tick_labels(nice_ticks(0, 3e-5, 4)),
            (std::vector<std::string>{"0", "1e\u22125", "2e\u22125", "3e\u22125"}));
  EXPECT_EQ(tick_labels(nice_ticks(1e6, 1.5e6, 6))[1], "1.1e6");
}

}  // namespace
}  // namespace trellis::plot
