#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "blocks/library/angles.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

TEST(AnglesLaw, WrapsToHalfOpenInterval) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-3.0 * kPi), kPi);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(0.5), 0.5);  // exact inside the interval
  EXPECT_NEAR(wrap_angle(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi - 0.1), kPi - 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - kTwoPi, 1e-12);
}

TEST(AnglesLaw, RandomAnglesLandInIntervalAndKeepTheirClass) {
  testing::Rng rng(1);
  for (int i = 0; i < 10000; ++i) {
    const double a = rng.uniform(-1000.0, 1000.0);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    const double turns = (a - w) / kTwoPi;
    ASSERT_NEAR(turns, std::round(turns), 1e-9);
    ASSERT_EQ(wrap_angle(w), w);
  }
}

TEST(AnglesLaw, NonFiniteGivesNaN) {
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
}

TEST(AnglesLaw, DifferenceIsShortestSignedRotation) {
  EXPECT_NEAR(angle_difference(-3.1, 3.1), kTwoPi - 6.2, 1e-12);  // +0.083: counter-clockwise across the cut
  EXPECT_NEAR(angle_difference(3.1, -3.1), 6.2 - kTwoPi, 1e-12);
  EXPECT_NEAR(angle_difference(0.2, 0.1), 0.1, 1e-15);
}

}  // namespace
}  // namespace trellis::laws
