// The safety filter's barriers: each h_dot = a u + b r + c against a central finite difference of h along the
// unicycle (and the obstacle's motion), and the one-tick constraint against an exact simulation of the tick.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "blocks/controller/safety/filter.h"
#include "tests/safety/filter_test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

const FilterParams kParams{};

// A barrier of one kind at a pose and time (the obstacle moves with its velocity, rows stand still).
using BarrierAt = std::function<Barrier(const Pose2&, double t)>;

struct Case {
  const char* name;
  BarrierAt at;
};

// Random barriers of the three kinds near the robot at the origin region, all with h well away from the
// non-smooth set (h > 0.05 m: the distances are smooth there).
Case random_case(Rng& rng, int kind) {
  const double hx = 0.5 * kParams.length, hy = 0.5 * kParams.width, lever = std::hypot(hx, hy);
  if (kind == 0) {
    const Obstacle o{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                     rng.uniform(0.2, 0.8)};
    return {"obstacle", [o](const Pose2& p, double t) {
              Obstacle moved = o;
              moved.x += o.vx * t;
              moved.y += o.vy * t;
              return obstacle_barrier(p, moved, kParams.lookahead, 0.2);
            }};
  }
  const RowSegment s{rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4)};
  if (kind == 1) {
    const double sx = rng.uniform(0, 1) < 0.5 ? -hx : hx, sy = rng.uniform(0, 1) < 0.5 ? -hy : hy;
    return {"corner", [=](const Pose2& p, double) { return corner_barrier(p, sx, sy, s, 0.05, lever); }};
  }
  const bool first = rng.uniform(0, 1) < 0.5;
  return {"endpoint", [=](const Pose2& p, double) {
            return endpoint_barrier(p, first ? s.x0 : s.x1, first ? s.y0 : s.y1, kParams.length, kParams.width, 0.05,
                                    lever);
          }};
}

TEST(FilterBarriers, RateIsTheFiniteDifferenceAlongTheUnicycle) {
  Rng rng(14);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const Case c = random_case(rng, n % 3);
    const Pose2 p{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI)};
    const VelocityCommand w{rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const Barrier b = c.at(p, 0.0);
    if (!(b.h > 0.05) || !(b.h < 10.0)) continue;
    const double dt = 1e-6;
    const auto moved = [&](double k) {
      return Pose2{p.x + k * dt * w.u * std::cos(p.psi), p.y + k * dt * w.u * std::sin(p.psi), p.psi + k * dt * w.r};
    };
    const double fd = (c.at(moved(1), dt).h - c.at(moved(-1), -dt).h) / (2 * dt);
    ASSERT_NEAR(b.a * w.u + b.b * w.r + b.c, fd, 1e-6) << c.name << " case " << n;
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

// The derivation's claim, exactly: after one tick of the ideal unicycle under w' (held), with M the braking
// margin, H' - (1 - gamma T) H >= room(w') (the constraint's left side less its bound). Ticks of 0.05 s and of the
// Husky base's 0.1 s hold (the period the campaigns' filter runs at) make the second-order terms matter.
void expect_one_tick_bound(double T, unsigned seed, double tightest_below) {
  Rng rng(seed);
  int checked = 0;
  double tightest = 1.0;
  for (int n = 0; n < 20000; ++n) {
    const Case c = random_case(rng, n % 3);
    const Pose2 p{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI)};
    const Barrier b = c.at(p, 0.0);
    if (!(b.h > 0.0) || !(b.h < 3.0)) continue;
    const VelocityCommand w0{rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const BoxQp box = reachable_box({}, w0, kParams, T);
    const VelocityCommand w1{rng.uniform(box.u_lo, box.u_hi), rng.uniform(box.r_lo, box.r_hi)};
    const BarrierConstraint h = barrier_constraint(b, w0, kParams, T);
    const double H0 = b.h - braking_margin(w0, b.lever, kParams);
    const Barrier after = c.at(testing::unicycle_arc(p, w1, T), T);
    if (!(after.h > 0.0)) continue;  // the barrier's formulas hold where the distance is positive
    const double H1 = after.h - braking_margin(w1, b.lever, kParams);
    const double promised = h.room(w1);
    ASSERT_GE(H1 - (1 - kParams.gamma * T) * H0, promised - 1e-12) << c.name << " case " << n << " T " << T;
    tightest = std::min(tightest, H1 - (1 - kParams.gamma * T) * H0 - promised);
    ++checked;
  }
  EXPECT_GT(checked, 10000);
  EXPECT_LT(tightest, tightest_below);  // the bound is nearly attained: a much larger slack would show
}

TEST(FilterBarriers, OneTickConstraintBoundsTheSimulatedMargin) { expect_one_tick_bound(0.05, 15, 5e-3); }

TEST(FilterBarriers, OneTickConstraintBoundsTheSimulatedMarginOverTheBasesHold) {
  expect_one_tick_bound(0.1, 18, 2e-2);
}

// The constraint is the intersection of its four half-planes, and the hold's second-order slack vanishes at the
// previous command: a robot at rest (undisturbed) may stay at rest whenever every static margin H >= 0, so the
// static problem is never infeasible there (the worst case of the old constant slack, E = 0.036 m per 0.1 s tick
// for a row, which made every command inadmissible within 0.18 m of a row at rest).
TEST(FilterBarriers, TheConstraintIsItsFourHalfPlanesAndRestIsAlwaysAdmissible) {
  Rng rng(19);
  const double T = 0.1;
  int at_rest = 0;
  for (int n = 0; n < 6000; ++n) {
    const Case c = random_case(rng, n % 3);
    const Pose2 p{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI)};
    Barrier b = c.at(p, 0.0);
    if (!(b.h > 0.0)) continue;
    const bool rest = n % 2 == 0;
    const VelocityCommand w0 = rest ? VelocityCommand{} : VelocityCommand{rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const BarrierConstraint k = barrier_constraint(b, w0, kParams, T);
    const BoxQp box = reachable_box({}, w0, kParams, T);
    for (int m = 0; m < 20; ++m) {
      const VelocityCommand w{rng.uniform(box.u_lo, box.u_hi), rng.uniform(box.r_lo, box.r_hi)};
      bool all = true;
      for (const HalfPlane& h : k.half_planes()) all = all && h.a_u * w.u + h.a_r * w.r >= h.bound;
      ASSERT_EQ(all, k.room(w) >= 0.0) << c.name << " case " << n;
    }
    if (rest && n % 3 != 0) {  // rows: static; obstacles of random_case may move
      ASSERT_GE(k.room(w0), -1e-15) << c.name << " case " << n;
      ASSERT_NEAR(k.room(w0), kParams.gamma * T * b.h, 1e-12) << c.name << " case " << n;
      ++at_rest;
    }
  }
  EXPECT_GT(at_rest, 1000);
}

// The same with a bounded velocity disturbance on the plant (x' = (u + d_u) cos psi, psi' = r + d_r), d constant
// over the tick and anywhere within the bounds the filter is given.
TEST(FilterBarriers, OneTickConstraintHoldsUnderABoundedDisturbance) {
  Rng rng(17);
  const double T = 0.05;
  FilterParams p;
  p.disturbance_u = 0.22;
  p.disturbance_r = 0.22;
  int checked = 0;
  for (int n = 0; n < 20000; ++n) {
    const Case c = random_case(rng, n % 3);
    const Pose2 pose{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI)};
    const Barrier b = c.at(pose, 0.0);
    if (!(b.h > 0.0) || !(b.h < 3.0)) continue;
    const VelocityCommand w0{rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const BoxQp box = reachable_box({}, w0, p, T);
    const VelocityCommand w1{rng.uniform(box.u_lo, box.u_hi), rng.uniform(box.r_lo, box.r_hi)};
    const VelocityCommand moved{w1.u + rng.uniform(-0.22, 0.22), w1.r + rng.uniform(-0.22, 0.22)};
    const BarrierConstraint h = barrier_constraint(b, w0, p, T);
    const Barrier after = c.at(testing::unicycle_arc(pose, moved, T), T);
    if (!(after.h > 0.0)) continue;
    const double H0 = b.h - braking_margin(w0, b.lever, p), H1 = after.h - braking_margin(w1, b.lever, p);
    ASSERT_GE(H1 - (1 - p.gamma * T) * H0, h.room(w1) - 1e-12) << c.name << " case " << n;
    ++checked;
  }
  EXPECT_GT(checked, 10000);
}

// The backup: braking both u and r at the largest rates never lets a static barrier's margin H shrink.
TEST(FilterBarriers, BrakingNeverShrinksAStaticMargin) {
  Rng rng(16);
  const double T = 0.01;
  int checked = 0;
  for (int n = 0; n < 20000; ++n) {
    Case c = random_case(rng, n % 3);
    if (n % 3 == 0) {  // a static obstacle
      const Obstacle o{rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0, 0.0, rng.uniform(0.2, 0.8)};
      c.at = [o](const Pose2& p, double) { return obstacle_barrier(p, o, kParams.lookahead, 0.0); };
    }
    const Pose2 p{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI)};
    const VelocityCommand w0{rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const Barrier b = c.at(p, 0.0);
    if (!(b.h > 0.0)) continue;
    const VelocityCommand w1 = brake(w0, kParams, T);
    const double H0 = b.h - braking_margin(w0, b.lever, kParams);
    const double H1 = c.at(testing::unicycle_arc(p, w1, T), T).h - braking_margin(w1, b.lever, kParams);
    ASSERT_GE(H1, H0 - 1e-12) << c.name << " case " << n;
    ++checked;
  }
  EXPECT_GT(checked, 10000);
}

TEST(FilterBarriers, BrakeReachesRestAtTheLargestRates) {
  const FilterParams p;
  const VelocityCommand w = brake({0.5, -1.0}, p, 0.01);
  EXPECT_DOUBLE_EQ(w.u, 0.47);
  EXPECT_DOUBLE_EQ(w.r, -0.94);
  const VelocityCommand rest = brake({0.02, 0.05}, p, 0.01);
  EXPECT_EQ(rest.u, 0.0);
  EXPECT_EQ(rest.r, 0.0);
}

// A moving obstacle's margin is its closing speed's stopping distance: 0 for a follower that keeps a receding
// obstacle's pace and for a robot that recedes from an approaching one, (max_u + v)^2 / (2 max_du) head-on at
// full speed. A follower 0.2 m beyond the grown circle of an obstacle receding at its own speed passes unfiltered
// (with a fixed head-on buffer, 0.30 m at 0.35 m/s, the aisle follower of Exp 2A was braked to a stop).
TEST(FilterBarriers, AMovingObstaclesMarginIsTheStoppingDistanceOfTheClosingSpeed) {
  const Pose2 pose{0, 0, 0};
  const Obstacle ahead{1.0, 0.0, 0.35, 0.0, 0.6};  // moving away along +X
  Barrier b = obstacle_barrier(pose, ahead, kParams.lookahead, 0.0);
  b.margin = Barrier::Margin::closing;
  EXPECT_NEAR(closing_margin(b, {0.35, 0.0}, kParams), 0.0, 1e-12);             // keeping its pace
  EXPECT_NEAR(closing_margin(b, {0.85, 0.0}, kParams), 0.25 / 6.0, 1e-12);      // closing at 0.5 m/s
  const Obstacle coming{1.0, 0.0, -0.5, 0.0, 0.6};  // head-on
  Barrier c = obstacle_barrier(pose, coming, kParams.lookahead, 0.0);
  c.margin = Barrier::Margin::closing;
  EXPECT_NEAR(closing_margin(c, {1.0, 0.0}, kParams), 1.5 * 1.5 / 6.0, 1e-12);  // the old fixed buffer's value
  EXPECT_NEAR(closing_margin(c, {-0.5, 0.0}, kParams), 0.0, 1e-12);             // receding at its speed

  ObstacleSet set;
  set.push(ahead);
  const FilterOutput f = safety_filter(pose, {0.35, 0.0}, {0.35, 0.0}, set, {}, kParams, 0.01);
  EXPECT_FALSE(f.backup);
  EXPECT_EQ(f.active, 0u);
  EXPECT_EQ(f.command.u, 0.35);
  EXPECT_NEAR(f.min_barrier, b.h, 1e-12);
}

}  // namespace
}  // namespace trellis::laws
