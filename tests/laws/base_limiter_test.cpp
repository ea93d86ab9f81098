// The base's speed limiter (blocks/world/plant/base_limiter.h): ramps and saturation with analytic values, the
// order of ros2_control's SpeedLimiter (acceleration, then velocity), and the parameter checks.

#include <gtest/gtest.h>

#include "blocks/world/plant/base_limiter.h"

namespace trellis::laws {
namespace {

TEST(BaseLimiterLaw, RampFromRestToTopSpeedTakesAThirdOfASecond) {
  const BaseLimits husky;  // 1 m/s at 3 m/s^2: 1/3 s
  const double dt = 1.0 / 300.0;  // 0.01 m/s per period
  VelocityCommand v;
  for (int k = 0; k < 99; ++k) v = limit_base_command({1.46, 0.0}, v, husky, dt);
  EXPECT_NEAR(v.u, 0.99, 1e-12);  // after 0.33 s still ramping
  v = limit_base_command({1.46, 0.0}, v, husky, dt);
  EXPECT_NEAR(v.u, 1.0, 1e-12);  // after 100 periods, 1/3 s
  v = limit_base_command({1.46, 0.0}, v, husky, dt);
  EXPECT_EQ(v.u, 1.0);  // and it stays saturated
}

TEST(BaseLimiterLaw, AtTheHuskysTenHertzTheRampIsThreeTenthsPerUpdate) {
  const BaseLimits husky;
  VelocityCommand v;
  const double expected_u[] = {0.3, 0.6, 0.9, 1.0, 1.0};
  const double expected_r[] = {-0.6, -1.2, -1.8, -2.0, -2.0};  // 6 rad/s^2 to 2 rad/s
  for (int k = 0; k < 5; ++k) {
    v = limit_base_command({5.0, -3.1}, v, husky, 0.1);
    EXPECT_NEAR(v.u, expected_u[k], 1e-12) << k;
    EXPECT_NEAR(v.r, expected_r[k], 1e-12) << k;
  }
}

TEST(BaseLimiterLaw, ACommandWithinReachPassesUnchanged) {
  const BaseLimits husky;
  const VelocityCommand v = limit_base_command({0.75, -1.3}, {0.6, -1.0}, husky, 0.1);
  EXPECT_EQ(v.u, 0.75);
  EXPECT_EQ(v.r, -1.3);
}

TEST(BaseLimiterLaw, BrakingIsLimitedLikeAcceleratingAndAxesAreIndependent) {
  const BaseLimits husky;
  const VelocityCommand v = limit_base_command({-1.0, 0.5}, {1.0, 0.5}, husky, 0.1);
  EXPECT_NEAR(v.u, 0.7, 1e-12);  // min_acceleration unset: -max_acceleration
  EXPECT_EQ(v.r, 0.5);           // the yaw rate is not touched by the surge limit
}

// RateLimiter::limit clamps the change first and the value last, so the executed command is within |v| <= v_max
// even from a previous value above it (a changed limit); velocity first would give 1.5 - 0.3 = 1.2 here.
TEST(BaseLimiterLaw, VelocityIsClampedLastAsInRateLimiterLimit) {
  const BaseLimits husky;
  EXPECT_EQ(limit_axis(1.5, 1.5, husky.max_u, husky.max_du * 0.1), 1.0);
  EXPECT_EQ(limit_axis(-2.5, -2.5, husky.max_r, husky.max_dr * 0.1), -2.0);
}

TEST(BaseLimiterLaw, DefaultsAreHuskysAndBadLimitsNameFieldAndRange) {
  const BaseLimits husky;
  EXPECT_EQ(husky.max_u, 1.0);
  EXPECT_EQ(husky.max_du, 3.0);
  EXPECT_EQ(husky.max_r, 2.0);
  EXPECT_EQ(husky.max_dr, 6.0);
  EXPECT_TRUE(check_params(husky).empty());
  BaseLimits bad;
  bad.max_u = 0.0;
  bad.max_dr = -6.0;
  const ParamErrors e = check_params(bad);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].param(), "max_u");
  EXPECT_STREQ(e[0].what(), "parameter 'max_u' = 0 is out of range: expected a real number in (0, inf) [m/s]");
  EXPECT_EQ(e[1].param(), "max_dr");
  EXPECT_STREQ(e[1].what(), "parameter 'max_dr' = -6 is out of range: expected a real number in (0, inf) [rad/s^2]");
}

}  // namespace
}  // namespace trellis::laws
