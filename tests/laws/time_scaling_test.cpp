// Eqs. (42)-(43), Fig. 4, and the speed-up case of open point 5.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/controller/reference/time_scaling.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

TEST(TimeScalingLaw, Figure4Values) {
  const TimeScalingParams p;  // a = 2 m, e_max = 4 m: rho = 3 m, s = 3 / m
  EXPECT_DOUBLE_EQ(time_scale_slowdown(3.0, p), 0.5);
  EXPECT_DOUBLE_EQ(time_scale_slowdown(2.0, p), 0.5 + 0.5 * std::tanh(3.0));
  EXPECT_DOUBLE_EQ(time_scale_slowdown(4.0, p), 0.5 - 0.5 * std::tanh(3.0));
  EXPECT_NEAR(time_scale_slowdown(0.0, p), 1.0, 2e-8);  // 0.5 + 0.5 tanh(9): slightly below 1, as printed
  EXPECT_LT(time_scale_slowdown(8.0, p), 1e-12);
}

TEST(TimeScalingLaw, SlowdownIsMonotoneInUnitInterval) {
  const TimeScalingParams p;
  double prev = 2.0;
  for (int k = 0; k <= 10000; ++k) {
    const double e = 1e-3 * k;
    const double eps = time_scale_slowdown(e, p);
    ASSERT_GE(eps, 0.0);
    ASSERT_LE(eps, 1.0);
    ASSERT_LE(eps, prev);
    prev = eps;
  }
}

TEST(TimeScalingLaw, SpeedUpWhenRobotAhead) {
  const TimeScalingParams p;  // eps_max = 1.25
  EXPECT_EQ(time_scale_speedup(0.0, p), 1.0);
  EXPECT_DOUBLE_EQ(time_scale_factor(BodyError{0.0, 0.0, 0.0}, p), time_scale_slowdown(0.0, p));
  // Robot 3 m ahead on the path: half-way (rho) up the speed-up.
  const double e3 = time_scale_factor(BodyError{-3.0, 0.0, 0.0}, p);
  EXPECT_NEAR(e3, time_scale_slowdown(0.0, p) * (1.0 + 0.25 * 0.5), 1e-7);
  EXPECT_GT(e3, 1.0);
  EXPECT_NEAR(time_scale_factor(BodyError{-50.0, 0.0, 0.0}, p), 1.25, 1e-7);
  // The printed law slows the reference down although the robot is ahead of it.
  TimeScalingParams printed = p;
  printed.mode = SpeedUpMode::printed;
  EXPECT_DOUBLE_EQ(time_scale_factor(BodyError{-3.0, 0.0, 0.0}, printed), 0.5);
  // eps_max = 1 disables the speed-up: the robot ahead leaves the reference at its nominal rate.
  TimeScalingParams off = p;
  off.eps_max = 1.0;
  EXPECT_DOUBLE_EQ(time_scale_factor(BodyError{-3.0, 0.0, 0.0}, off), time_scale_slowdown(0.0, p));
}

TEST(TimeScalingLaw, BoundedAndNonNegativeEverywhere) {
  Rng rng(41);
  for (SpeedUpMode mode : {SpeedUpMode::printed, SpeedUpMode::lead_aware}) {
    TimeScalingParams p;
    p.mode = mode;
    p.eps_max = 2.0;
    for (int i = 0; i < 20000; ++i) {
      const BodyError e{rng.uniform(-20, 20), rng.uniform(-20, 20), 0.0};
      const double eps = time_scale_factor(e, p);
      ASSERT_GE(eps, 0.0);
      ASSERT_LE(eps, p.eps_max);
      if (e.x < 0 && std::abs(e.y) < 0.1 && mode == SpeedUpMode::lead_aware) {
        ASSERT_GE(eps, time_scale_slowdown(0.1, p));  // a pure lead never slows the reference down
      }
    }
  }
}

// Continuity in (x~_b, y~_b): across x~_b = 0 at every lateral error, and Lipschitz on a fine grid. A naive
// switch (speed-up law of |x~_b| when x~_b < 0, Eq. (43) of ||e|| otherwise) jumps at x~_b = 0 when |y~_b| is large.
TEST(TimeScalingLaw, ContinuousAcrossTheSwitch) {
  TimeScalingParams p;
  p.eps_max = 2.0;
  for (int k = -600; k <= 600; ++k) {
    const double y = 0.01 * k;
    const double above = time_scale_factor(BodyError{1e-9, y, 0}, p);
    const double below = time_scale_factor(BodyError{-1e-9, y, 0}, p);
    ASSERT_NEAR(above, below, 1e-8) << y;
  }
  auto naive = [&](double x, double y) {
    return x < 0 ? time_scale_speedup(-x, p) : time_scale_slowdown(std::hypot(x, y), p);
  };
  EXPECT_GT(std::abs(naive(-1e-9, 4.0) - naive(1e-9, 4.0)), 0.9);
  // Lipschitz: |d eps| <= L |d e| with L = (s / 2) (1 + 2 (eps_max - 1)) on a 2 cm grid over +-8 m.
  const double s = 3.0 / 1.0;
  const double L = 0.5 * s * (1.0 + 2.0 * (p.eps_max - 1.0)) / time_scale_slowdown(0.0, p);
  const double step = 0.02;
  for (int i = -400; i < 400; ++i) {
    for (int j = -400; j < 400; j += 7) {
      const double x = step * i, y = step * j;
      const double e0 = time_scale_factor(BodyError{x, y, 0}, p);
      ASSERT_LE(std::abs(time_scale_factor(BodyError{x + step, y, 0}, p) - e0), L * step) << x << " " << y;
      ASSERT_LE(std::abs(time_scale_factor(BodyError{x, y + step, 0}, p) - e0), L * step) << x << " " << y;
    }
  }
}

TEST(TimeScalingLaw, DiscreteUpdateNeverRunsBackwards) {
  const double Ts = 0.01;  // F_c = 100 Hz
  EXPECT_DOUBLE_EQ(advance_time_parameter(1.0, 0.5, Ts), 1.005);
  EXPECT_EQ(advance_time_parameter(1.0, 0.0, Ts), 1.0);
  EXPECT_EQ(advance_time_parameter(1.0, -0.3, Ts), 1.0);
  EXPECT_EQ(advance_time_parameter(1.0, std::nan(""), Ts), 1.0);
  // h(t) = integral of epsilon / F_c: at zero error it runs at (almost) the controller's rate.
  const TimeScalingParams p;
  double h = 0.0;
  for (int k = 0; k < 1000; ++k) {
    h = advance_time_parameter(h, time_scale_factor(BodyError{}, p), Ts);
  }
  EXPECT_NEAR(h, 10.0, 1e-6);
}

TEST(TimeScalingLaw, FeedForwardFollowsTheChainRule) {
  const ReferenceRates r = time_scaled_rates(ReferenceRates{0.7, 0.2}, 0.5);
  EXPECT_DOUBLE_EQ(r.u_d, 0.35);
  EXPECT_DOUBLE_EQ(r.r_d, 0.1);
}

}  // namespace
}  // namespace trellis::laws
