// Reference trajectory through waypoints (Sec. III, Sec. IV-D).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "blocks/library/angles.h"
#include "blocks/controller/reference/waypoint_reference.h"

namespace trellis::laws {
namespace {

TEST(ReferenceLaw, StraightLine) {
  const std::vector<Waypoint> wp{{0, 0}, {10, 0}, {20, 0}};
  const WaypointReference ref(wp, ReferencePathParams{0.7});
  EXPECT_NEAR(ref.length(), 20.0, 1e-12);
  EXPECT_NEAR(ref.duration(), 20.0 / 0.7, 1e-12);
  for (double h : {0.0, 1.0, 10.0, 25.0}) {
    const ReferenceSample s = ref.sample(h);
    EXPECT_NEAR(s.pose.x, 0.7 * h, 1e-10);
    EXPECT_NEAR(s.pose.y, 0.0, 1e-12);
    EXPECT_NEAR(s.pose.psi, 0.0, 1e-12);
    EXPECT_EQ(s.u_d, 0.7);
    EXPECT_NEAR(s.r_d, 0.0, 1e-12);
    EXPECT_FALSE(s.finished);
  }
  // Two waypoints on a diagonal: a straight segment heading 3 pi / 4.
  const std::vector<Waypoint> diag{{1, 1}, {-2, 4}};
  const WaypointReference d(diag, ReferencePathParams{1.0});
  const ReferenceSample m = d.sample_at_arc_length(d.length() / 2);
  EXPECT_NEAR(m.pose.x, -0.5, 1e-12);
  EXPECT_NEAR(m.pose.y, 2.5, 1e-12);
  EXPECT_NEAR(m.pose.psi, 3 * kPi / 4, 1e-12);
}

std::vector<Waypoint> circle(double cx, double cy, double R, double turns, int n) {
  std::vector<Waypoint> wp;
  for (int i = 0; i <= n; ++i) {
    const double a = -kPi / 2 + kTwoPi * turns * i / n;
    wp.push_back(Waypoint{cx + R * std::cos(a), cy + R * std::sin(a)});
  }
  return wp;
}

// A circle (R = 5 m, 1.6 turns counter-clockwise, 5 degree spacing): curvature ~ 1/R, |p - c| ~ R, and
// psi_d crosses the +-pi cut twice without a jump.
TEST(ReferenceLaw, CircleCurvatureAndHeadingWrap) {
  const double R = 5.0;
  const WaypointReference ref(circle(3.0, -2.0, R, 1.6, 116), ReferencePathParams{0.7});
  EXPECT_NEAR(ref.length(), 1.6 * kTwoPi * R, 1e-3);
  const double ds = 0.01;
  ReferenceSample prev = ref.sample_at_arc_length(0.0);
  int wraps = 0;
  for (double s = ds; s < ref.length(); s += ds) {
    const ReferenceSample cur = ref.sample_at_arc_length(s);
    ASSERT_GT(cur.pose.psi, -kPi);
    ASSERT_LE(cur.pose.psi, kPi);
    const double dpsi = angle_difference(cur.pose.psi, prev.pose.psi);
    ASSERT_GT(dpsi, 0.0);                 // always turning left
    ASSERT_LT(dpsi, 1.5 * ds / R);        // no jump anywhere, also across the cut
    wraps += std::abs(cur.pose.psi - prev.pose.psi) > kPi ? 1 : 0;
    if (s > 2.0 && s < ref.length() - 2.0) {  // away from the natural (kappa = 0) ends
      ASSERT_NEAR(cur.curvature, 1.0 / R, 2e-3 / R) << s;
      ASSERT_NEAR(std::hypot(cur.pose.x - 3.0, cur.pose.y + 2.0), R, 1e-4);
      ASSERT_NEAR(cur.r_d, 0.7 / R, 2e-3 * 0.7 / R);
    }
    prev = cur;
  }
  EXPECT_EQ(wraps, 2);
}

// r_d = u_d kappa against the central difference of psi_d (wrapped), and |d p / dh| = u_d, on a serpentine.
TEST(ReferenceLaw, RatesMatchFiniteDifferences) {
  const std::vector<Waypoint> wp{{0, 0}, {12, 0}, {25, 0.3}, {27, 1.5}, {26.5, 2.7}, {24, 2.9},
                                 {12, 2.7}, {0, 2.8}, {-2, 4.0}, {-1, 5.4}, {10, 5.5}, {25, 5.4}};
  const WaypointReference ref(wp, ReferencePathParams{0.7});
  const double dh = 1e-4;
  for (double h = 0.05; h < ref.duration() - 0.05; h += 0.37) {
    const ReferenceSample s = ref.sample(h);
    const ReferenceSample f = ref.sample(h + dh);
    const ReferenceSample b = ref.sample(h - dh);
    const double fd_r = angle_difference(f.pose.psi, b.pose.psi) / (2 * dh);
    ASSERT_NEAR(s.r_d, fd_r, 1e-5 * (1 + std::abs(s.r_d))) << h;
    const double vx = (f.pose.x - b.pose.x) / (2 * dh), vy = (f.pose.y - b.pose.y) / (2 * dh);
    ASSERT_NEAR(std::hypot(vx, vy), 0.7, 1e-6) << h;  // arc-length parametrisation
    ASSERT_NEAR(angle_difference(std::atan2(vy, vx), s.pose.psi), 0.0, 1e-6);  // heading is the tangent
  }
}

// C2: position, heading and curvature are continuous across the knots.
TEST(ReferenceLaw, ContinuousAcrossKnots) {
  const std::vector<Waypoint> wp{{0, 0}, {3, 1}, {4, 4}, {1, 6}, {-2, 5}};
  const WaypointReference ref(wp, ReferencePathParams{1.0});
  // Knots in arc length: find them by scanning where the sample's segment changes is not exposed; instead
  // sample densely and bound the change of curvature per step (a C1-only spline would jump at knots).
  double prev_k = ref.sample_at_arc_length(0.0).curvature;
  const double ds = 1e-4;
  for (double s = ds; s < ref.length(); s += ds) {
    const double k = ref.sample_at_arc_length(s).curvature;
    ASSERT_LT(std::abs(k - prev_k), 1e-2) << s;
    prev_k = k;
  }
  EXPECT_NEAR(ref.sample_at_arc_length(0.0).curvature, 0.0, 1e-12);  // natural end conditions
  EXPECT_NEAR(ref.sample_at_arc_length(ref.length() - 1e-12).curvature, 0.0, 1e-6);
}

// Beyond the end: hold the last waypoint, end-tangent heading, u_d = r_d = 0. Before the start: hold the first.
TEST(ReferenceLaw, HoldsLastPointBeyondTheEnd) {
  const std::vector<Waypoint> wp{{0, 0}, {5, 0}, {5, 5}};
  const WaypointReference ref(wp, ReferencePathParams{0.7});
  const ReferenceSample near_end = ref.sample(ref.duration() - 1e-9);
  for (double h : {ref.duration(), ref.duration() + 1.0, 1e9}) {
    const ReferenceSample s = ref.sample(h);
    EXPECT_TRUE(s.finished);
    EXPECT_NEAR(s.pose.x, 5.0, 1e-12);
    EXPECT_NEAR(s.pose.y, 5.0, 1e-12);
    EXPECT_NEAR(s.pose.psi, near_end.pose.psi, 1e-6);
    EXPECT_EQ(s.u_d, 0.0);
    EXPECT_EQ(s.r_d, 0.0);
    EXPECT_NEAR(s.s, ref.length(), 1e-12);
  }
  EXPECT_FALSE(near_end.finished);
  EXPECT_EQ(near_end.u_d, 0.7);
  const ReferenceSample before = ref.sample(-1.0);
  EXPECT_EQ(before.pose.x, 0.0);
  EXPECT_EQ(before.u_d, 0.0);
  EXPECT_EQ(ref.sample(0.0).u_d, 0.7);
}

TEST(ReferenceLaw, RejectsBadWaypoints) {
  const std::vector<Waypoint> one{{0, 0}};
  EXPECT_THROW(WaypointReference(one, ReferencePathParams{}), std::invalid_argument);
  const std::vector<Waypoint> dup{{0, 0}, {1, 0}, {1, 0}, {2, 0}};
  try {
    WaypointReference r(dup, ReferencePathParams{});
    FAIL() << "accepted duplicate waypoints";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints 1 and 2 coincide"), std::string::npos) << e.what();
  }
  const std::vector<Waypoint> nan{{0, 0}, {std::nan(""), 0}};
  EXPECT_THROW(WaypointReference(nan, ReferencePathParams{}), std::invalid_argument);
  // A bad u_d is the declaration's to reject (the loader for a graph, check_params for a struct set by hand).
  const ParamErrors bad_speed = check_params(ReferencePathParams{-1.0});
  ASSERT_EQ(bad_speed.size(), 1u);
  EXPECT_EQ(bad_speed[0].param(), "u_d");
}

}  // namespace
}  // namespace trellis::laws
