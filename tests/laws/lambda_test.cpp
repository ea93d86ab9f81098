// Eqs. (15)-(20): lambda scaling, the scaled law (18), its bounds, and the gain checks of Theorems 1 and 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocks/library/angles.h"
#include "blocks/controller/tracking/lambda_scaling.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

BodyError random_error(Rng& rng, double scale) {
  return BodyError{rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-kPi, kPi)};
}

TEST(LambdaLaw, OneInsideLevelSetAndAtLeastOneEverywhere) {
  Rng rng(11);
  const LambdaScalingParams p{0.8};
  for (int i = 0; i < 20000; ++i) {
    const BodyError e = random_error(rng, i % 2 ? 1.0 : 20.0);
    const LambdaScaling s = lambda_scaling(e, p);
    ASSERT_GE(s.lambda, 1.0);
    ASSERT_EQ(s.V, tracking_lyapunov(e));
    if (s.V <= p.c) {
      ASSERT_EQ(s.lambda, 1.0);
      ASSERT_FALSE(s.active);
      ASSERT_EQ(s.V_lambda, s.V);
    } else {
      ASSERT_TRUE(s.active);
      ASSERT_GT(s.lambda, 1.0);
      ASSERT_NEAR(s.V_lambda, p.c, 1e-12 * p.c);  // Eq. (16): the scaled function sits on the level set
    }
  }
}

// Eq. (17) as printed, (2(1 - cos) + sqrt(Delta)) / (4c), against the implementation (which divides by 2).
TEST(LambdaLaw, MatchesPrintedFormula17) {
  Rng rng(12);
  for (int i = 0; i < 1000; ++i) {
    const BodyError e = random_error(rng, 10.0);
    const double c = rng.uniform(0.1, 3.0);
    const double w = 1.0 - std::cos(e.psi);
    const double delta = 4 * w * w + 8 * c * (e.x * e.x + e.y * e.y);
    const double printed = (2 * w + std::sqrt(delta)) / (4 * c);
    ASSERT_NEAR(lambda_on_level_set(e, c), printed, 1e-12 * printed);
    ASSERT_NEAR(scaled_lyapunov(e, lambda_on_level_set(e, c)), c, 1e-12 * c);  // it solves (16)
  }
}

// lambda -> 1 from above as V -> c+; the approach is linear in V - c (lambda is continuous, with a kink).
TEST(LambdaLaw, ContinuousAtLevelSet) {
  Rng rng(13);
  const double c = 0.8;
  for (int i = 0; i < 200; ++i) {
    BodyError dir = random_error(rng, 1.0);
    dir.psi *= 0.5;
    // Scale the position part so that V = c exactly (1 - cos(psi) < c keeps this possible).
    const double w = 1.0 - std::cos(dir.psi);
    if (w >= c) {
      continue;
    }
    const double k = std::sqrt(2 * (c - w) / (dir.x * dir.x + dir.y * dir.y));
    double prev = kInf;
    for (double delta : {1e-2, 1e-4, 1e-6, 1e-8}) {
      const double m = std::sqrt(1 + delta);
      const BodyError e{dir.x * k * m, dir.y * k * m, dir.psi};
      const LambdaScaling s = lambda_scaling(e, LambdaScalingParams{c});
      const double excess = tracking_lyapunov(e) - c;
      ASSERT_GT(excess, 0.0);
      ASSERT_GE(s.lambda, 1.0);
      ASSERT_LE(s.lambda - 1.0, 2.0 * excess / c + 1e-15);  // |d lambda / dV| <= 1 / (2c - w) < 2 / c
      ASSERT_LE(s.lambda - 1.0, prev);
      prev = s.lambda - 1.0;
    }
    ASSERT_LT(prev, 1e-7);
  }
}

TEST(LambdaLaw, ScaledLawReducesToLaw6AtLambdaOne) {
  Rng rng(14);
  const TrackingGains g{0.6, 1.7};
  for (int i = 0; i < 1000; ++i) {
    const BodyError e = random_error(rng, 3.0);
    const ReferenceRates ref{rng.uniform(0, 1), rng.uniform(-1, 1)};
    const VelocityCommand a = scaled_tracking_law(e, ref, g, 1.0);
    const VelocityCommand b = lyapunov_tracking_law(e, ref, g);
    ASSERT_EQ(a.u, b.u);
    ASSERT_EQ(a.r, b.r);
  }
}

// |u_lambda| <= |u_d| + k_x sqrt(2c); |r_lambda| <= |r_d| + sqrt(2c (k_psi^2 + u_d^2)) <= |r_d| + (k_psi + u_d) sqrt(2c),
// over 10^5 random errors (fixed seed), random gains, feed-forward and c. The bounds are also nearly attained.
TEST(LambdaLaw, CommandBoundsHoldOverRandomErrors) {
  Rng rng(15);
  double worst_u_ratio = 0.0;
  double worst_r_ratio = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double scale = (i % 4 == 0) ? 0.5 : (i % 4 == 1 ? 2.0 : (i % 4 == 2 ? 10.0 : 100.0));
    const BodyError e = random_error(rng, scale);
    const TrackingGains g{rng.uniform(0.1, 3.0), rng.uniform(0.1, 3.0)};
    const ReferenceRates ref{rng.uniform(0.0, 1.5), rng.uniform(-1.0, 1.0)};
    const double c = rng.uniform(0.05, 2.0);
    const LambdaScaling s = lambda_scaling(e, LambdaScalingParams{c});
    const VelocityCommand cmd = scaled_tracking_law(e, ref, g, s.lambda);
    const CommandBounds b = scaled_command_bounds(ref, g, c);
    const double loose_r = std::abs(ref.r_d) + (g.k_psi + ref.u_d) * std::sqrt(2 * c);
    ASSERT_LE(std::abs(cmd.u), b.u_abs_max * (1 + 1e-12)) << i;
    ASSERT_LE(std::abs(cmd.r), b.r_abs_max * (1 + 1e-12)) << i;
    ASSERT_LE(b.r_abs_max, loose_r * (1 + 1e-15));
    worst_u_ratio = std::max(worst_u_ratio, (std::abs(cmd.u) - ref.u_d) / (b.u_abs_max - ref.u_d));
    worst_r_ratio = std::max(worst_r_ratio, (std::abs(cmd.r) - std::abs(ref.r_d)) / (b.r_abs_max - std::abs(ref.r_d)));
  }
  EXPECT_GT(worst_u_ratio, 0.99);  // tight: attained for psi~ = 0, y~ = 0
  EXPECT_GT(worst_r_ratio, 0.9);
}

// Derived lambda_dot (lambda_rate_closed_loop) against a central difference of (17) along the undisturbed
// error dynamics (8) driven by (18); lambda never increases.
TEST(LambdaLaw, LambdaDecreasesAlongClosedLoop) {
  Rng rng(16);
  const TrackingGains g{0.6, 1.7};
  const double c = 0.8;
  auto rate = [&](const BodyError& e, const ReferenceRates& ref) {
    const double lam = std::max(1.0, lambda_on_level_set(e, c));
    return body_error_rate(e, ref, scaled_tracking_law(e, ref, g, lam));
  };
  auto rk4 = [&](const BodyError& e, const ReferenceRates& ref, double dt) {
    auto add = [](const BodyError& a, const BodyError& b, double k) {
      return BodyError{a.x + k * b.x, a.y + k * b.y, a.psi + k * b.psi};
    };
    const BodyError k1 = rate(e, ref), k2 = rate(add(e, k1, dt / 2), ref), k3 = rate(add(e, k2, dt / 2), ref),
                    k4 = rate(add(e, k3, dt), ref);
    return BodyError{e.x + dt / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), e.y + dt / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
                     e.psi + dt / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi)};
  };
  for (int i = 0; i < 200; ++i) {
    const BodyError e = random_error(rng, 10.0);
    const ReferenceRates ref{rng.uniform(0, 1.5), rng.uniform(-1, 1)};
    const double lam = lambda_on_level_set(e, c);
    if (lam < 1.01) {
      continue;
    }
    const double h = 1e-5;
    const double fd = (lambda_on_level_set(rk4(e, ref, h), c) - lambda_on_level_set(rk4(e, ref, -h), c)) / (2 * h);
    const double analytic = lambda_rate_closed_loop(e, g, lam, c);
    ASSERT_LE(analytic, 0.0);
    ASSERT_NEAR(fd, analytic, 1e-6 * (1 + std::abs(analytic)));
  }
}

// Exp 1 set-up: reference starting at (0, 10), robot at (0, 0); with scaling the commands stay within the
// derived bounds all the way, without scaling they do not.
TEST(LambdaLaw, Experiment1LikeStartRespectsBounds) {
  const TrackingGains g{0.6, 1.7};
  const double c = 0.7;
  const ReferenceRates ref{0.7, 0.0};
  const CommandBounds b = scaled_command_bounds(ref, g, c);
  Pose2 desired{0, 10, 0}, robot{0, 0, 0};
  double peak_u = 0, peak_r = 0;
  auto law = [&](const Pose2& d, const Pose2& r) {
    const BodyError e = body_frame_error(d, r);
    return scaled_tracking_law(e, ref, g, lambda_scaling(e, LambdaScalingParams{c}).lambda);
  };
  for (int k = 0; k < 6000; ++k) {
    const VelocityCommand cmd = law(desired, robot);
    peak_u = std::max(peak_u, std::abs(cmd.u));
    peak_r = std::max(peak_r, std::abs(cmd.r));
    testing::closed_loop_step(desired, robot, VelocityCommand{ref.u_d, ref.r_d}, law, 0.01);
  }
  EXPECT_LE(peak_u, b.u_abs_max);
  EXPECT_LE(peak_r, b.r_abs_max);
  EXPECT_LT(planar_error_norm(body_frame_error(desired, robot)), 0.05);  // converged within 60 s
  const VelocityCommand unscaled = lyapunov_tracking_law(body_frame_error(Pose2{0, 10, 0}, Pose2{0, 0, 0}), ref, g);
  EXPECT_GT(std::abs(unscaled.r), b.r_abs_max);  // 10 m lateral error: r_c = y~ u_d = 7 rad/s unscaled
}

TEST(LambdaLaw, GainGuaranteeReport) {
  const BodyError worst{10.0, 0.0, 0.0};  // 10 m ahead
  // Table III: Theorem 1 holds; Theorem 2 needs lambda > 5^(1/3) = 1.71 for k_x = 0.6.
  const GainGuaranteeReport t3 = check_gain_guarantees(TrackingGains{0.6, 1.7}, LambdaScalingParams{0.8}, worst);
  EXPECT_TRUE(t3.theorem1);
  EXPECT_EQ(t3.theorem2, Theorem2Status::holds_partly);
  EXPECT_NEAR(t3.lambda_star, std::cbrt(5.0), 1e-12);
  EXPECT_NEAR(t3.lambda_max, lambda_on_level_set(worst, 0.8), 1e-12);
  EXPECT_FALSE(t3.all_hold());
  EXPECT_NE(t3.text.find("GIVEN UP for 1 < lambda <= 1.71"), std::string::npos) << t3.text;

  const GainGuaranteeReport strong = check_gain_guarantees(TrackingGains{1.2, 1.7}, LambdaScalingParams{0.8}, worst);
  EXPECT_EQ(strong.theorem2, Theorem2Status::holds);
  EXPECT_TRUE(strong.all_hold());

  const GainGuaranteeReport weak = check_gain_guarantees(TrackingGains{0.4, 1.7}, LambdaScalingParams{0.8}, worst);
  EXPECT_FALSE(weak.theorem1);
  EXPECT_EQ(weak.theorem2, Theorem2Status::given_up);
  EXPECT_NE(weak.text.find("Theorem 1 (law (6), needs k_x > 1/2 and k_psi > 1/2): GIVEN UP"), std::string::npos);

  const GainGuaranteeReport small = check_gain_guarantees(TrackingGains{0.6, 1.7}, LambdaScalingParams{0.8},
                                                          BodyError{0.5, 0.5, 0.1});
  EXPECT_EQ(small.theorem2, Theorem2Status::not_needed);
  EXPECT_TRUE(small.all_hold());

  // k_psi = 0.3 makes 1/(2 lambda) the binding condition: lambda > 1.67.
  const GainGuaranteeReport yaw = check_gain_guarantees(TrackingGains{1.2, 0.3}, LambdaScalingParams{0.8}, worst);
  EXPECT_NEAR(yaw.lambda_star, 1.0 / 0.6, 1e-12);
  EXPECT_FALSE(yaw.theorem1);
}

}  // namespace
}  // namespace trellis::laws
