// Eq. (7), (8), (6) with erratum 1, (12).
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/library/angles.h"
#include "blocks/controller/tracking/body_error.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

TEST(BodyErrorLaw, AnalyticCases) {
  // Robot at (1, 2) facing +Y (psi = pi/2). A reference 1 m further along +Y is 1 m ahead;
  // one at (0, 2) (towards -X) is 1 m to the robot's left.
  const Pose2 robot{1.0, 2.0, kPi / 2};
  const BodyError ahead = body_frame_error(Pose2{1.0, 3.0, kPi / 2}, robot);
  EXPECT_NEAR(ahead.x, 1.0, 1e-15);
  EXPECT_NEAR(ahead.y, 0.0, 1e-15);
  EXPECT_EQ(ahead.psi, 0.0);
  const BodyError left = body_frame_error(Pose2{0.0, 2.0, kPi / 2}, robot);
  EXPECT_NEAR(left.x, 0.0, 1e-15);
  EXPECT_NEAR(left.y, 1.0, 1e-15);
  // Heading error across the +-pi cut is the short way round.
  const BodyError wrap = body_frame_error(Pose2{0, 0, 3.1}, Pose2{0, 0, -3.1});
  EXPECT_NEAR(wrap.psi, 6.2 - kTwoPi, 1e-12);
}

TEST(BodyErrorLaw, IsARotationOfTheWorldError) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 d{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-10, 10)};
    const Pose2 a{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-10, 10)};
    const BodyError e = body_frame_error(d, a);
    ASSERT_NEAR(planar_error_norm(e), std::hypot(d.x - a.x, d.y - a.y), 1e-10);  // Eq. (47) = ||e_xy||
    ASSERT_GT(e.psi, -kPi);
    ASSERT_LE(e.psi, kPi);
  }
}

// Eq. (8) against a central difference of Eq. (7) along the unicycle (1) and a reference moving as a unicycle.
TEST(BodyErrorLaw, ErrorModelMatchesFiniteDifference) {
  Rng rng(8);
  const double h = 1e-5;
  for (int i = 0; i < 200; ++i) {
    const Pose2 d{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const Pose2 a{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const ReferenceRates ref{rng.uniform(-1, 2), rng.uniform(-1, 1)};
    const VelocityCommand cmd{rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const VelocityCommand ref_cmd{ref.u_d, ref.r_d};
    const BodyError ep = body_frame_error(testing::unicycle_step(d, ref_cmd, h), testing::unicycle_step(a, cmd, h));
    const BodyError em = body_frame_error(testing::unicycle_step(d, ref_cmd, -h), testing::unicycle_step(a, cmd, -h));
    const BodyError rate = body_error_rate(body_frame_error(d, a), ref, cmd);
    ASSERT_NEAR((ep.x - em.x) / (2 * h), rate.x, 1e-6);
    ASSERT_NEAR((ep.y - em.y) / (2 * h), rate.y, 1e-6);
    ASSERT_NEAR(angle_difference(ep.psi, em.psi) / (2 * h), rate.psi, 1e-6);
  }
}

TEST(LyapunovLaw, FunctionValues) {
  EXPECT_EQ(tracking_lyapunov(BodyError{0, 0, 0}), 0.0);
  EXPECT_NEAR(tracking_lyapunov(BodyError{1.0, 2.0, kPi / 2}), 0.5 + 2.0 + 1.0, 1e-15);
  EXPECT_NEAR(tracking_lyapunov(BodyError{0, 0, kPi}), 2.0, 1e-15);
  EXPECT_NEAR(tracking_lyapunov(BodyError{0, 0, 1e-9}), 0.5e-18, 1e-30);  // full precision for small angles
}

TEST(LyapunovLaw, LawValues) {
  const TrackingGains g{0.6, 1.7};
  const VelocityCommand c = lyapunov_tracking_law(BodyError{1.0, 0.5, 0.3}, ReferenceRates{0.7, 0.1}, g);
  EXPECT_NEAR(c.u, 0.7 * std::cos(0.3) + 0.6 * 1.0, 1e-15);
  EXPECT_NEAR(c.r, 0.1 + 1.7 * std::sin(0.3) + 0.5 * 0.7, 1e-15);  // erratum 1: + y~_b u_d
  const VelocityCommand zero = lyapunov_tracking_law(BodyError{}, ReferenceRates{0.7, 0.2}, g);
  EXPECT_EQ(zero.u, 0.7);  // on the reference the law is pure feed-forward
  EXPECT_EQ(zero.r, 0.2);
}

// Erratum 1: with the third yaw term y~_b u_d, Eqs. (8) and (6) give Vdot = -k_x x~^2 - k_psi sin^2 psi~ (13).
TEST(LyapunovLaw, DerivativeIsNegativeSemidefiniteWithErratum1) {
  Rng rng(9);
  const TrackingGains g{0.6, 1.7};
  int printed_increases = 0;
  for (int i = 0; i < 10000; ++i) {
    const BodyError e{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const ReferenceRates ref{rng.uniform(0, 1.5), rng.uniform(-1, 1)};
    const VelocityCommand c = lyapunov_tracking_law(e, ref, g);
    const BodyError de = body_error_rate(e, ref, c);
    const double vdot = e.x * de.x + e.y * de.y + std::sin(e.psi) * de.psi;  // gradient of (12) times (8)
    const double expected = -g.k_x * e.x * e.x - g.k_psi * std::sin(e.psi) * std::sin(e.psi);
    ASSERT_NEAR(vdot, expected, 1e-9 * (1 + std::abs(expected)));
    // The printed law read literally (ydot_b = body lateral velocity = 0 for a non-slipping unicycle) drops the
    // cross term and leaves + y~ u_d sin(psi~), which is sign-indefinite.
    const VelocityCommand printed{c.u, ref.r_d + g.k_psi * std::sin(e.psi)};
    const BodyError dp = body_error_rate(e, ref, printed);
    const double vdot_printed = e.x * dp.x + e.y * dp.y + std::sin(e.psi) * dp.psi;
    printed_increases += vdot_printed > 1e-9 ? 1 : 0;
  }
  EXPECT_GT(printed_increases, 100);
}

// Closed loop: the unicycle (1) tracks a circular reference (R = 4 m at 0.7 m/s) from a 3 m offset; V (12)
// never increases and the error converges.
TEST(LyapunovLaw, ClosedLoopConverges) {
  const TrackingGains g{0.6, 1.7};
  const ReferenceRates ref{0.7, 0.7 / 4.0};
  Pose2 desired{0.0, 0.0, 0.0};
  Pose2 robot{-2.0, 2.0, 1.0};
  const double dt = 0.01;
  double v_prev = tracking_lyapunov(body_frame_error(desired, robot));
  auto law = [&](const Pose2& d, const Pose2& r) { return lyapunov_tracking_law(body_frame_error(d, r), ref, g); };
  for (int k = 0; k < 6000; ++k) {
    testing::closed_loop_step(desired, robot, VelocityCommand{ref.u_d, ref.r_d}, law, dt);
    const double v = tracking_lyapunov(body_frame_error(desired, robot));
    ASSERT_LE(v, v_prev + 1e-9) << "step " << k;
    v_prev = v;
  }
  EXPECT_LT(v_prev, 1e-4);
}

}  // namespace
}  // namespace trellis::laws
