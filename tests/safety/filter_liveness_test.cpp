// The filter's liveness step (filter_liveness.h, docs/safety.md "Liveness"): the slide's target in the worst
// cases by hand (head-on, towards a goal, along a row), and in closed loop: a cone straight on the way to the
// goal, and a cone in an aisle beside which a passage exists, are passed, never entered, where the plain
// projection stops in front of them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/controller/safety/filter.h"
#include "tests/safety/filter_test_util.h"

namespace trellis::laws {
namespace {

const FilterParams kParams{};

TEST(FilterLiveness, HeadOnTheSlideTurnsToTheRobotsLeft) {
  // An obstacle dead ahead: n points back along -X; no goal, and v_d has no tangential part: the tie-break.
  const VelocityCommand t = slide_target({0, 0, 0}, {0.8, 0.0}, {-1.0, 0.0}, {}, kParams);
  EXPECT_NEAR(t.u, 0.0, 1e-12);
  EXPECT_EQ(t.r, kParams.max_r);  // 0.8 m/s of the look-ahead point across: 8 rad/s, clamped
}

TEST(FilterLiveness, TheSlideTakesTheGoalsSide) {
  const VelocityCommand right = slide_target({0, 0, 0}, {0.8, 0.0}, {-1.0, 0.0}, {5, -3, true}, kParams);
  EXPECT_EQ(right.r, -kParams.max_r);
  const VelocityCommand left = slide_target({0, 0, 0}, {0.8, 0.0}, {-1.0, 0.0}, {5, 3, true}, kParams);
  EXPECT_EQ(left.r, kParams.max_r);
  // A goal straight behind the obstacle does not decide: the tie-break does.
  const VelocityCommand behind = slide_target({0, 0, 0}, {0.8, 0.0}, {-1.0, 0.0}, {5, 0.1, true}, kParams);
  EXPECT_EQ(behind.r, kParams.max_r);
}

TEST(FilterLiveness, AlongARowTheSlideKeepsTheSpeedOnTheTangent) {
  // Heading 0.3 rad into a row on the left (n = -Y): the look-ahead velocity turned onto +X, its speed kept.
  const double psi = 0.3;
  const VelocityCommand t = slide_target({0, 0, psi}, {0.8, 0.0}, {0.0, -1.0}, {}, kParams);
  EXPECT_NEAR(t.u, 0.8 * std::cos(psi), 1e-12);
  EXPECT_EQ(t.r, -kParams.max_r);  // -0.8 sin(0.3) / 0.1 = -2.4 rad/s, clamped
  // Not pointing into the barrier: the desired command itself.
  const VelocityCommand same = slide_target({0, 0, -0.2}, {0.8, 0.3}, {0.0, -1.0}, {}, kParams);
  EXPECT_EQ(same.u, 0.8);
  EXPECT_EQ(same.r, 0.3);
}

TEST(FilterLiveness, ARowsEndIsPassedRoundItsOutsideWhateverTheGoal) {
  // The robot south-east of a row's end (the row runs along -X from it), heading north-west into it, the goal in
  // the next aisle beyond the row: the slide goes round the end (north-east), not back along the row.
  const double s = std::sqrt(0.5);
  const SlideBarrier end{s, -s, 1.0, 0.0};
  const VelocityCommand t = slide_target({0, 0, 2.4}, {0.8, 0.0}, end, {-5, 1.8, true}, kParams);
  const double vx = t.u * std::cos(2.4) - kParams.lookahead * t.r * std::sin(2.4);
  EXPECT_GT(vx, 0.0);  // the look-ahead point moves outward (+X), round the end
}

TEST(FilterLiveness, TheEscapeBacksTheLookaheadPointAway) {
  FilterParams p;
  p.escape_speed = 0.3;
  const VelocityCommand t = escape_target({0, 0, 0}, -1.0, 0.0, p);
  EXPECT_NEAR(t.u, -0.3, 1e-12);
  EXPECT_NEAR(t.r, 0.0, 1e-12);
}

struct Drive {
  double min_clearance = kInf;  // |centre - o| - r_safe [m], at five points per tick
  int overlaps = 0;
  Pose2 end;
};

// An operator (or tracker) that drives at 0.8 m/s, steering at the goal, through the filter at the base's
// period, the ideal unicycle behind the Husky's limits.
Drive drive_to(const Pose2& start, const FilterGoal& goal, const std::vector<Obstacle>& cones,
               const std::vector<RowSegment>& rows, const FilterParams& p, double duration) {
  const double T = 0.1;
  ObstacleSet set;
  for (const Obstacle& o : cones) set.push(o);
  Drive out;
  Pose2 pose = start;
  VelocityCommand previous;
  for (int k = 0; k < static_cast<int>(duration / T); ++k) {
    const double bearing = std::atan2(goal.y - pose.y, goal.x - pose.x) - pose.psi;
    const VelocityCommand desired{0.8, std::clamp(2.0 * std::atan2(std::sin(bearing), std::cos(bearing)), -2.0, 2.0)};
    const FilterOutput f = safety_filter(pose, desired, previous, set, rows, p, T, goal);
    const VelocityCommand executed = testing::limited(f.command, previous, p, T);
    for (int sub = 1; sub <= 5; ++sub) {
      const Pose2 q = testing::unicycle_arc(pose, executed, T * sub / 5.0);
      for (const Obstacle& o : cones)
        out.min_clearance = std::min(out.min_clearance, std::hypot(q.x - o.x, q.y - o.y) - o.r_safe);
      for (const RowSegment& r : rows) out.overlaps += testing::footprint_overlaps(q, p.length, p.width, r) ? 1 : 0;
    }
    pose = testing::unicycle_arc(pose, executed, T);
    previous = executed;
  }
  out.end = pose;
  return out;
}

TEST(FilterLiveness, AConeStraightOnTheWayIsPassedNotEntered) {
  const std::vector<Obstacle> cones{{5, 0, 0, 0, 0.6}};
  const Drive slid = drive_to({0, 0, 0}, {10, 0, true}, cones, {}, kParams, 30.0);
  EXPECT_GE(slid.min_clearance, -1e-9);
  EXPECT_GT(slid.end.x, 9.0);
  FilterParams plain = kParams;  // the projection alone stops in front of the cone, head-on
  plain.slide_fraction = 0.0;
  const Drive stuck = drive_to({0, 0, 0}, {10, 0, true}, cones, {}, plain, 30.0);
  EXPECT_GE(stuck.min_clearance, -1e-9);
  EXPECT_LT(stuck.end.x, 5.0);
}

TEST(FilterLiveness, AConeInAnAisleIsPassedOnTheSideWithAPassage) {
  // The LIDO aisle (tree lines 2.7 m apart) with a cone 0.4 m off its centre line; the footprint fits beside it
  // on the other side (the centre's band -0.85 .. -0.3 m), and the goal lies straight beyond it.
  const std::vector<RowSegment> rows{{0, 1.35, 25, 1.35}, {0, -1.35, 25, -1.35}};
  for (const double y : {0.4, -0.4, 0.25}) {
    const std::vector<Obstacle> cones{{10, y, 0, 0, 0.6}};
    const Drive d = drive_to({2, 0, 0}, {23, 0, true}, cones, rows, kParams, 60.0);
    EXPECT_GE(d.min_clearance, -1e-9) << "cone at y = " << y;
    EXPECT_EQ(d.overlaps, 0) << "cone at y = " << y;
    EXPECT_GT(d.end.x, 20.0) << "cone at y = " << y;
  }
}

}  // namespace
}  // namespace trellis::laws
