// Eqs. (26)-(32): barrier, gradient, obstacle-motion term (erratum 2), avoidance input (erratum 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocks/library/angles.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "blocks/controller/safety/cbf.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

// Random obstacles and a robot pose with every q_i >= 0.5 m^2 (away from the floor).
struct Scene {
  Pose2 pose;
  ObstacleSet obstacles;
};

Scene random_scene(Rng& rng, bool moving) {
  for (;;) {
    Scene s;
    s.pose = Pose2{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const int n = 1 + static_cast<int>(rng.uniform(0, 5));
    bool ok = true;
    for (int i = 0; i < n; ++i) {
      Obstacle o{rng.uniform(-6, 6), rng.uniform(-6, 6), 0, 0, rng.uniform(0.2, 1.0)};
      if (moving) {
        o.vx = rng.uniform(-1.5, 1.5);
        o.vy = rng.uniform(-1.5, 1.5);
      }
      const double q = std::pow(s.pose.x - o.x, 2) + std::pow(s.pose.y - o.y, 2) - o.r_safe * o.r_safe;
      ok = ok && q > 0.5;
      s.obstacles.push(o);
    }
    if (ok) {
      return s;
    }
  }
}

ObstacleSet moved(const ObstacleSet& in, double dt) {
  ObstacleSet out = in;
  for (std::size_t i = 0; i < out.count; ++i) {
    out.items[i].x += out.items[i].vx * dt;
    out.items[i].y += out.items[i].vy * dt;
  }
  return out;
}

TEST(CbfLaw, BarrierValueEq26) {
  ObstacleSet obs;
  obs.push(Obstacle{2.0, 0.0, 0, 0, 0.6});
  obs.push(Obstacle{0.0, -3.0, 0, 0, 1.0});
  const BarrierState b = barrier_state(Pose2{0, 0, 0}, obs, CbfParams{});
  EXPECT_NEAR(b.B, 1.0 / (4.0 - 0.36) + 1.0 / (9.0 - 1.0), 1e-15);
  EXPECT_EQ(b.violations, 0u);
  EXPECT_EQ(b.nearest, 0);
  EXPECT_NEAR(b.nearest_q, 3.64, 1e-15);
  EXPECT_EQ(barrier_state(Pose2{}, ObstacleSet{}, CbfParams{}).B, 0.0);  // no obstacles: no barrier
}

TEST(CbfLaw, GradientMatchesCentralDifferences) {
  Rng rng(21);
  const CbfParams p;
  const double h = 1e-6;
  for (int i = 0; i < 300; ++i) {
    const Scene s = random_scene(rng, false);
    const BarrierState b = barrier_state(s.pose, s.obstacles, p);
    auto B_at = [&](double dx, double dy, double dpsi) {
      return barrier_state(Pose2{s.pose.x + dx, s.pose.y + dy, s.pose.psi + dpsi}, s.obstacles, p).B;
    };
    const double scale = 1.0 + std::abs(b.dB_dx) + std::abs(b.dB_dy);
    ASSERT_NEAR((B_at(h, 0, 0) - B_at(-h, 0, 0)) / (2 * h), b.dB_dx, 1e-6 * scale);
    ASSERT_NEAR((B_at(0, h, 0) - B_at(0, -h, 0)) / (2 * h), b.dB_dy, 1e-6 * scale);
    ASSERT_EQ(B_at(0, 0, 0.3), b.B);  // dB/dpsi = 0 (erratum 3: L_gB_1 = 0)
    ASSERT_NEAR(b.LgB0, b.dB_dx * std::cos(s.pose.psi) + b.dB_dy * std::sin(s.pose.psi), 1e-15 * scale);
  }
}

// Eq. (27) with the corrected (29) against a central difference of B along the robot's motion and the
// obstacles' motion; the printed sign of (29) fails the same check.
TEST(CbfLaw, BarrierRateMatchesFiniteDifferenceWithMovingObstacles) {
  Rng rng(22);
  const CbfParams p;
  const double h = 1e-6;
  int printed_wrong = 0;
  for (int i = 0; i < 300; ++i) {
    const bool moving = i % 3 != 0;
    const Scene s = random_scene(rng, moving);
    const VelocityCommand u{rng.uniform(-1.5, 1.5), rng.uniform(-2, 2)};
    const Pose2 fwd = testing::unicycle_step(s.pose, u, h);
    const Pose2 bwd = testing::unicycle_step(s.pose, u, -h);
    const double fd =
        (barrier_state(fwd, moved(s.obstacles, h), p).B - barrier_state(bwd, moved(s.obstacles, -h), p).B) / (2 * h);
    const BarrierState b = barrier_state(s.pose, s.obstacles, p);
    const double analytic = barrier_rate(b, u);
    const double scale = 1.0 + std::abs(b.LgB0 * u.u) + std::abs(b.obstacle_rate);
    ASSERT_NEAR(fd, analytic, 1e-6 * scale) << "scene " << i;
    const double printed = b.LgB0 * u.u - b.obstacle_rate;  // Eq. (29) as printed
    if (std::abs(fd - printed) > 1e-3 * scale) {
      ++printed_wrong;
    }
    if (!moving) {
      ASSERT_EQ(b.obstacle_rate, 0.0);
    }
  }
  EXPECT_GT(printed_wrong, 150);  // every scene with a moving obstacle (up to those with tiny terms)
}

TEST(CbfLaw, InactiveWhenIBelowJ) {
  Rng rng(23);
  const CbfParams p;
  int inactive = 0;
  for (int i = 0; i < 2000; ++i) {
    const Scene s = random_scene(rng, i % 2 == 0);
    const VelocityCommand u_c{rng.uniform(-1, 1.5), rng.uniform(-1, 1)};
    const CbfOutput out = cbf_avoidance(s.pose, u_c, s.obstacles, p);
    const BarrierState b = barrier_state(s.pose, s.obstacles, p);
    ASSERT_EQ(out.I, cbf_term_I(b, u_c));
    ASSERT_EQ(out.J, p.K * out.B + p.C);
    ASSERT_EQ(out.active, out.I > out.J);
    if (!out.active) {
      ++inactive;
      ASSERT_EQ(out.u_o.u, 0.0);
      ASSERT_EQ(out.u_o.r, 0.0);
    }
  }
  EXPECT_GT(inactive, 100);
}

// When active (and |L_gB_0| >= lgb_floor): B_dot under u_c + u_o is beta J (beta = rate_fraction), analytically
// and by finite difference; beta = 0 is the printed B_dot = 0.
TEST(CbfLaw, ActiveInputSetsBarrierRate) {
  for (double beta : {0.0, 0.5, 1.0}) {
    Rng rng(24);
    CbfParams p;
    p.rate_fraction = beta;
    p.surge_limit = 1e9;  // D7's law itself; D26's bound: SurgeStaysWithinTheBaseLimitWithTheLeastBarrierRateThere
    int active = 0;
    for (int i = 0; i < 3000 && active < 300; ++i) {
      const Scene s = random_scene(rng, i % 2 == 0);
      const VelocityCommand u_c{rng.uniform(-1, 1.5), rng.uniform(-1, 1)};
      const CbfOutput out = cbf_avoidance(s.pose, u_c, s.obstacles, p);
      if (!out.active || std::abs(out.LgB0) < p.lgb_floor) {
        continue;
      }
      ++active;
      const VelocityCommand u{u_c.u + out.u_o.u, u_c.r + out.u_o.r};
      const BarrierState b = barrier_state(s.pose, s.obstacles, p);
      const double scale = std::abs(out.I) + std::abs(b.obstacle_rate) + out.J;
      ASSERT_NEAR(barrier_rate(b, u), beta * out.J, 1e-12 * scale);
      ASSERT_LT(barrier_rate(b, u), out.J + 1e-12 * scale);  // the relaxed condition B_dot <= K B + C
      ASSERT_NEAR(out.u_o.u, -(out.I - beta * out.J) / out.LgB0, 1e-12 * std::abs(out.u_o.u));  // erratum 3
      ASSERT_LT(out.u_o.u * out.LgB0, 0.0);  // u_o always lowers B_dot
      ASSERT_NEAR(out.H, (out.I - out.J) / out.LgB0, 1e-12 * std::abs(out.H));
      const double h = 1e-6;
      const double fd = (barrier_state(testing::unicycle_step(s.pose, u, h), moved(s.obstacles, h), p).B -
                         barrier_state(testing::unicycle_step(s.pose, u, -h), moved(s.obstacles, -h), p).B) /
                        (2 * h);
      ASSERT_NEAR(fd, beta * out.J, 1e-6 * (1 + scale));
      if (b.obstacle_rate == 0.0) {  // static obstacles: the printed law (beta = 0) stops the surge exactly
        ASSERT_NEAR(u.u, beta * out.J / out.LgB0, 1e-12 * (1 + std::abs(u_c.u)));
      }
    }
    EXPECT_GE(active, 100);
  }
}

Scene dead_ahead() {
  Scene s;
  s.pose = Pose2{0, 0, 0};
  s.obstacles.push(Obstacle{2.0, 0.0, 0, 0, 0.6});
  return s;
}

TEST(CbfLaw, DeadAheadTurnsToPreferredSide) {
  const Scene s = dead_ahead();
  const VelocityCommand u_c{0.7, 0.0};
  CbfParams left;
  left.preferred_side = TurnSide::left;
  CbfParams right = left;
  right.preferred_side = TurnSide::right;
  const CbfOutput l = cbf_avoidance(s.pose, u_c, s.obstacles, left);
  const CbfOutput r = cbf_avoidance(s.pose, u_c, s.obstacles, right);
  ASSERT_TRUE(l.active);
  EXPECT_GT(l.H, 0.0);
  EXPECT_GT(l.u_o.r, 0.0);  // left = counter-clockwise about Z up
  EXPECT_LT(r.u_o.r, 0.0);
  EXPECT_EQ(l.u_o.r, -r.u_o.r);
  EXPECT_EQ(l.u_o.u, r.u_o.u);
  // The printed yaw term -k_cbf r_max tanh(H / r_max), read with Z up, is the right turn.
  EXPECT_EQ(r.u_o.r, -left.k_cbf * left.r_max * std::tanh(l.H / left.r_max));
  EXPECT_LE(std::abs(l.u_o.r), left.k_cbf * left.r_max);
}

// Closed loop: the unicycle tracks a straight reference along +X (law (6), Table III gains, u_d = 0.7 m/s)
// through a static obstacle at (5, 0), with u = u_c + u_o. Returns the final x; reports the smallest q and the
// lateral position when abeam of the obstacle.
double pass_obstacle(const CbfParams& p, double& min_q, double& y_abeam) {
  ObstacleSet obs;
  obs.push(Obstacle{5.0, 0.0, 0, 0, 0.6});
  const TrackingGains g;
  const ReferenceRates ref{0.7, 0.0};
  Pose2 robot{0, 0, 0};
  min_q = kInf;
  y_abeam = 0.0;
  const double dt = 0.01;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    const double t = k * dt;
    const Pose2 desired{std::min(0.7 * t, 30.0), 0.0, 0.0};  // the reference stops at x = 30 m
    const VelocityCommand u_c =
        lyapunov_tracking_law(body_frame_error(desired, robot), desired.x < 30.0 ? ref : ReferenceRates{}, g);
    const CbfOutput out = cbf_avoidance(robot, u_c, obs, p);
    min_q = std::min(min_q, out.nearest_q);
    const double x_before = robot.x;
    robot = testing::unicycle_step(robot, VelocityCommand{u_c.u + out.u_o.u, u_c.r + out.u_o.r}, dt);
    if (x_before < 5.0 && robot.x >= 5.0) {
      y_abeam = robot.y;
    }
  }
  return robot.x;
}

// The turning term resolves the dead-ahead case on the chosen side, without entering the safe circle. With the
// printed surge part (beta = 0: B_dot = 0) the surge is exactly zero while active, and the robot stops for good
// 4.7 m before the obstacle, its tracking yaw rate balancing the turning term: the deadlock of the printed law.
// Yaw precedence (D24) removes that balance, so even beta = 0 gets past once the turn is not cancelled.
TEST(CbfLaw, DeadAheadIsResolvedWithoutDeadlock) {
  double min_q = 0, y_abeam = 0;
  CbfParams left;
  EXPECT_GT(pass_obstacle(left, min_q, y_abeam), 29.0);  // past the obstacle, back on the path at its end
  EXPECT_GT(min_q, 0.0);
  EXPECT_GT(y_abeam, 0.6);  // passed with the obstacle on its right
  CbfParams right;
  right.preferred_side = TurnSide::right;
  EXPECT_GT(pass_obstacle(right, min_q, y_abeam), 29.0);
  EXPECT_GT(min_q, 0.0);
  EXPECT_LT(y_abeam, -0.6);
  CbfParams printed;
  printed.rate_fraction = 0.0;
  printed.stall_repair = false;
  printed.yaw_precedence = false;
  EXPECT_LT(pass_obstacle(printed, min_q, y_abeam), 1.0);  // stuck
  CbfParams printed_surge = printed;
  printed_surge.yaw_precedence = true;
  EXPECT_GT(pass_obstacle(printed_surge, min_q, y_abeam), 29.0);
  EXPECT_GT(min_q, 0.0);
  CbfParams no_turn;
  no_turn.k_cbf = 0.0;
  EXPECT_LT(pass_obstacle(no_turn, min_q, y_abeam), 5.0 - 0.6);  // without the turning term: stuck in front
  EXPECT_GT(min_q, 0.0);
}

// On or inside the safe circle: finite outputs; motion deeper is stopped, motion out is let through.
TEST(CbfLaw, InsideSafeCircleIsFiniteAndLetsTheRobotOut) {
  ObstacleSet obs;
  obs.push(Obstacle{1.0, 0.0, 0, 0, 0.6});
  const CbfParams p;
  for (double x : {0.4, 0.5, 0.7, 1.0}) {  // q = 0 at x = 0.4; x = 1.0 is the centre
    for (double psi : {0.0, kPi, 1.0}) {
      for (double u : {-0.7, 0.0, 0.7}) {
        const CbfOutput out = cbf_avoidance(Pose2{x, 0.0, psi}, VelocityCommand{u, 0.0}, obs, p);
        ASSERT_TRUE(std::isfinite(out.B) && std::isfinite(out.I) && std::isfinite(out.J));
        ASSERT_TRUE(std::isfinite(out.u_o.u) && std::isfinite(out.u_o.r));
        ASSERT_EQ(out.violations, 1u);
        ASSERT_LE(out.B, 1.0 / p.q_floor);
      }
    }
  }
  // 0.1 m inside, heading into the obstacle: the law of D9 stops it exactly (beta is forced to 0); D25 backs it out
  // at min(recovery_speed, recovery_gain * depth) = min(0.2, 0.2) m/s. Heading out: untouched.
  CbfParams d9 = p;
  d9.stall_repair = false;
  const CbfOutput stopped = cbf_avoidance(Pose2{0.5, 0.0, 0.0}, VelocityCommand{0.7, 0.0}, obs, d9);
  ASSERT_TRUE(stopped.active);
  EXPECT_NEAR(0.7 + stopped.u_o.u, 0.0, 1e-12);
  const CbfOutput in = cbf_avoidance(Pose2{0.5, 0.0, 0.0}, VelocityCommand{0.7, 0.0}, obs, p);
  ASSERT_TRUE(in.active);
  EXPECT_NEAR(0.7 + in.u_o.u, -0.2, 1e-12);
  const CbfOutput out = cbf_avoidance(Pose2{0.5, 0.0, kPi}, VelocityCommand{0.7, 0.0}, obs, p);
  EXPECT_FALSE(out.active);
}

// D25, the turning side: obstacle 0.7 m away (0.1 m outside its safe circle) at a bearing alpha off the heading
// (positive: on the left), the robot driving at 0.5 m/s. The preferred left turn is kept for an obstacle on the
// right (it turns away already), within dead_ahead_angle on the left (the paper's pass on the default side), and
// whenever the tracker turns left too (the sweep across the obstacle's front). Beyond that angle on the left with
// the tracker turning right, towards the nearer tangent, the left turn would swing the heading through the
// obstacle against the tracker, so the repaired law turns right, with the same magnitude.
TEST(CbfLaw, TurnsAwayFromAnObstacleOffTheHeadingOutsideTheDeadAheadCone) {
  CbfParams p;
  p.K = 1.0;
  p.C = 0.2;
  CbfParams printed = p;
  printed.stall_repair = false;
  const double cone = p.dead_ahead_angle;
  int turned = 0;
  for (double r_c : {-0.2, 0.0, 0.2}) {
    for (double alpha : {-1.2, -0.5, 0.0, 0.3, cone - 0.01, cone + 0.01, 1.0, 1.2}) {
      ObstacleSet obs;
      obs.push(Obstacle{0.7 * std::cos(alpha), 0.7 * std::sin(alpha), 0, 0, 0.6});
      const VelocityCommand u_c{0.5, r_c};
      const CbfOutput r = cbf_avoidance(Pose2{0, 0, 0}, u_c, obs, p);
      const CbfOutput o = cbf_avoidance(Pose2{0, 0, 0}, u_c, obs, printed);
      ASSERT_TRUE(r.active) << alpha;
      const BarrierState b = barrier_state(Pose2{0, 0, 0}, obs, p);
      EXPECT_NEAR(b.dLgB0_dpsi / b.LgB0, std::tan(alpha), 1e-12) << alpha;  // one obstacle: tan of its bearing
      const double magnitude = p.k_cbf * p.r_max * std::tanh(r.H / p.r_max);
      EXPECT_EQ(o.r_turn, magnitude) << alpha;  // the printed side: always left while approaching
      const bool away = alpha > cone && r_c < 0.0;
      EXPECT_EQ(r.turned_away, away) << alpha << " " << r_c;
      EXPECT_EQ(r.r_turn, away ? -magnitude : magnitude) << alpha << " " << r_c;
      turned += away;
    }
  }
  EXPECT_EQ(turned, 3);
}

// D25 on and inside the circle: heading psi against the inward normal, the surge of u_c + u_o equals
// v_out (h . n_out) with v_out = min(recovery_speed, recovery_gain * depth) for a static obstacle, is continuous
// across the circle (q = 0) and bounded.
TEST(CbfLaw, RecoveryOutOfTheSafeCircleIsContinuousAndBounded) {
  ObstacleSet obs;
  obs.push(Obstacle{1.0, 0.0, 0, 0, 0.6});
  CbfParams p;
  p.K = 1.0;
  p.C = 0.2;
  for (double psi : {0.0, 0.5, -1.0}) {  // 0: straight at the centre
    double prev = 0.0;
    bool first = true;
    for (int k = -400; k <= 100; ++k) {  // x from 0.0 to 0.5: 0.4 m outside to 0.1 m inside, step 1 mm
      const double x = 0.4 + 1e-3 * k;
      const VelocityCommand u_c{0.7, 0.0};
      const CbfOutput out = cbf_avoidance(Pose2{x, 0.0, psi}, u_c, obs, p);
      const double u = u_c.u + out.u_o.u;
      ASSERT_LE(std::abs(out.u_o.u), std::abs(out.I) / p.lgb_floor + p.recovery_speed + 1e-12);
      if (x > 0.4 + 1e-12) {  // inside: active (I > 0 approaching) and the recovery alone
        ASSERT_TRUE(out.active);
        const double depth = x - 0.4;
        ASSERT_NEAR(u, -std::min(p.recovery_speed, p.recovery_gain * depth) * std::cos(psi), 1e-12) << x;
      }
      if (!first && std::abs(x - 0.4) < 0.02) {
        // Near the circle the surge changes by no more than the recovery's slope times the step (2 mm/s per mm).
        ASSERT_LE(std::abs(u - prev), p.recovery_gain * 1e-3 + 1e-4) << "x " << x << " psi " << psi;
      }
      first = false;
      prev = u;
    }
  }
}

// D24: while active, a tracker yaw opposing the turning term is cancelled in u_o, so u_c.r + u_o.r is the turning
// term; a tracker yaw on the same side is left alone. 'cancelling' flags the opposite: without precedence, the
// two yaw rates cancel (|sum| < cancel_ratio |r_turn|) while the surge creeps (< creep_speed).
TEST(CbfLaw, TurnTakesPrecedenceOverAnOpposingTrackerYawAndCancellingIsDetected) {
  const Scene s = dead_ahead();
  CbfParams p;
  CbfParams off = p;
  off.yaw_precedence = false;
  const CbfOutput probe = cbf_avoidance(s.pose, VelocityCommand{0.7, 0.0}, s.obstacles, p);
  ASSERT_TRUE(probe.active);
  ASSERT_GT(probe.r_turn, 0.0);
  for (double r_c : {-1.0, -0.5, -0.1, 0.0, 0.2, 0.8}) {
    const VelocityCommand u_c{0.7, r_c};
    const CbfOutput on = cbf_avoidance(s.pose, u_c, s.obstacles, p);
    const CbfOutput plain = cbf_avoidance(s.pose, u_c, s.obstacles, off);
    EXPECT_EQ(on.r_turn, probe.r_turn);  // the turning term does not depend on u_c.r
    EXPECT_EQ(plain.u_o.r, plain.r_turn);
    if (r_c < 0.0) EXPECT_DOUBLE_EQ(r_c + on.u_o.r, on.r_turn) << r_c;
    else EXPECT_EQ(on.u_o.r, on.r_turn) << r_c;
    EXPECT_LE(std::abs(on.u_o.r), p.k_cbf * p.r_max + std::abs(r_c));
    EXPECT_FALSE(on.cancelling) << r_c;
  }
  // The cancellation: the surge of u_c + u_o is beta J / L0 (here 0.04 m/s, below creep_speed) and the tracker's
  // yaw is -0.95 r_turn.
  const VelocityCommand cancel{0.7, -0.95 * probe.r_turn};
  const CbfOutput plain = cbf_avoidance(s.pose, cancel, s.obstacles, off);
  ASSERT_LT(std::abs(cancel.u + plain.u_o.u), p.creep_speed);
  EXPECT_TRUE(plain.cancelling);
  EXPECT_FALSE(cbf_avoidance(s.pose, VelocityCommand{0.7, -0.5 * probe.r_turn}, s.obstacles, off).cancelling);
  EXPECT_FALSE(cbf_avoidance(s.pose, VelocityCommand{0.7, +0.95 * probe.r_turn}, s.obstacles, off).cancelling);
  EXPECT_FALSE(cbf_avoidance(s.pose, cancel, s.obstacles, p).cancelling);  // resolved
}

// D24 at activation: the robot drives at an obstacle ahead-right with the tracker turning right (toward it), from
// inactive through I = J into the band and beyond. The yaw of u_c + u_o is continuous through activation, and is
// the tracker's plus the turning term minus the share min(1, (I - J) / (band J)) clamp(2 - |u_a| / v_p, 0, 1) of
// the tracker's yaw (v_p = precedence_speed): the turning term alone once past the band at a creep, the printed
// sum for a robot that moves at 2 v_p or more.
TEST(CbfLaw, YawPrecedenceIsContinuousAtActivationAndOnlyForASlowRobot) {
  ObstacleSet obs;
  obs.push(Obstacle{0.0, 0.0, 0, 0, 0.6});
  const double r_c = -0.4;
  for (double u_c : {0.7, 0.2}) {
    CbfParams p;
    p.rate_fraction = u_c > 0.5 ? 1.0 : 0.1;  // surge of u_a = beta J / L0: about u_c at activation, or a creep
    double prev = r_c;
    int full = 0, partial = 0, printed = 0;
    for (int k = 0; k <= 4000; ++k) {
      const double x = -6.0 + 1e-3 * k;  // towards the obstacle along y = 0.3
      const CbfOutput out = cbf_avoidance(Pose2{x, 0.3, 0.0}, VelocityCommand{u_c, r_c}, obs, p);
      const double r = r_c + out.u_o.r;
      ASSERT_LT(std::abs(r - prev), 0.02) << "yaw jumps at x = " << x;
      prev = r;
      if (!out.active) {
        ASSERT_EQ(r, r_c);
        continue;
      }
      ASSERT_GT(out.r_turn, 0.0);  // left, away from the obstacle on the right
      const double u_a = u_c + out.u_o.u;
      const double share = std::min(1.0, (out.I - out.J) / (p.precedence_band * out.J)) *
                           std::clamp(2.0 - std::abs(u_a) / p.precedence_speed, 0.0, 1.0);
      ASSERT_NEAR(r, out.r_turn + (1.0 - share) * r_c, 1e-12);
      full += share == 1.0;
      printed += share == 0.0;
      partial += share > 0.0 && share < 1.0;
    }
    EXPECT_GT(partial, 5) << u_c;
    if (u_c > 0.5) EXPECT_GT(printed, 50) << "fast: the printed sum";
    else EXPECT_GT(full, 100) << "creeping: the turning term alone";
  }
}

// L_gB_0 -> 0 with a moving obstacle (robot broadside to an obstacle closing in from the side): u_o stays
// finite, bounded by |I| / lgb_floor, and continuous in the heading through L_gB_0 = 0.
TEST(CbfLaw, VanishingSurgeAuthorityIsBoundedAndContinuous) {
  ObstacleSet obs;
  obs.push(Obstacle{0.0, 1.5, 0.0, -1.0, 0.6});  // 1.5 m to the left, approaching at 1 m/s
  const CbfParams p;
  CbfOutput prev;
  bool first = true;
  for (int k = -2000; k <= 2000; ++k) {
    const double psi = 2e-5 * k;  // heading through 0: L_gB_0 ~ sin(psi) crosses zero
    const CbfOutput out = cbf_avoidance(Pose2{0, 0, psi}, VelocityCommand{0.0, 0.0}, obs, p);
    ASSERT_TRUE(out.active);
    ASSERT_LE(std::abs(out.u_o.u), std::abs(out.I) / p.lgb_floor * (1 + 1e-12));
    ASSERT_LE(std::abs(out.u_o.r), p.k_cbf * p.r_max);
    if (!first) {
      // Lipschitz in L_gB_0 with constant 1 / lgb_floor^2 (I and J do not depend on the heading here).
      const double dL = std::abs(out.LgB0 - prev.LgB0);
      const double lip = dL / (p.lgb_floor * p.lgb_floor) * (1 + 1e-9);
      ASSERT_LE(std::abs(out.u_o.u - prev.u_o.u), out.I * lip + 1e-12);
      ASSERT_LE(std::abs(out.u_o.r - prev.u_o.r), p.k_cbf * (out.I - out.J) * lip + 1e-12);
    }
    first = false;
    prev = out;
  }
  const CbfOutput zero = cbf_avoidance(Pose2{0, 0, 0}, VelocityCommand{0.0, 0.0}, obs, p);
  EXPECT_EQ(zero.LgB0, 0.0);
  EXPECT_EQ(zero.u_o.u, 0.0);
}

// D26: near L_gB_0's floor a moving obstacle makes the surge of (32) tens of m/s (robust_exp2a run 47: 88 m/s).
// Bounded, the surge of u_c + u_o stays within [min(-surge_limit, u_c.u), max(surge_limit, u_c.u)]; where the
// unbounded law's surge lies inside, the two agree exactly; where it lies outside, the bounded one is the end of the
// interval with the least B_dot (B_dot is linear in the surge), which is never above I (u_c alone).
TEST(CbfLaw, SurgeStaysWithinTheBaseLimitWithTheLeastBarrierRateThere) {
  CbfParams bounded;
  bounded.K = 1.0;
  bounded.C = 0.2;
  CbfParams unbounded = bounded;
  unbounded.surge_limit = 1e9;
  Rng rng(26);
  int clamped = 0, inside = 0;
  for (int t = 0; t < 3000; ++t) {
    const Scene s = random_scene(rng, true);
    const VelocityCommand u_c{rng.uniform(-1.5, 1.5), rng.uniform(-1, 1)};
    const CbfOutput b = cbf_avoidance(s.pose, u_c, s.obstacles, bounded);
    const CbfOutput f = cbf_avoidance(s.pose, u_c, s.obstacles, unbounded);
    if (!b.active) continue;
    const double lo = std::min(-bounded.surge_limit, u_c.u), hi = std::max(bounded.surge_limit, u_c.u);
    const double u_b = u_c.u + b.u_o.u, u_f = u_c.u + f.u_o.u;
    ASSERT_GE(u_b, lo - 1e-12);
    ASSERT_LE(u_b, hi + 1e-12);
    const BarrierState bs = barrier_state(s.pose, s.obstacles, bounded);
    const double rate = barrier_rate(bs, VelocityCommand{u_b, 0.0});
    if (u_f >= lo && u_f <= hi) {
      ++inside;
      ASSERT_EQ(b.u_o.u, f.u_o.u);
      ASSERT_EQ(b.u_o.r, f.u_o.r);
    } else {
      ++clamped;
      ASSERT_NEAR(u_b, u_f > hi ? hi : lo, 1e-12);
      const double ends = std::min(barrier_rate(bs, VelocityCommand{lo, 0.0}), barrier_rate(bs, VelocityCommand{hi, 0.0}));
      ASSERT_LE(rate, ends + 1e-9 * (1.0 + std::abs(ends)));
    }
    ASSERT_LE(rate, b.I + 1e-9 * (1.0 + std::abs(b.I)));
  }
  EXPECT_GT(clamped, 20);  // both cases are exercised
  EXPECT_GT(inside, 20);

  // The spike: an obstacle 0.9 m to the left closing in at 0.5 m/s, the robot nearly broadside to it
  // (L_gB_0 = 1.5 lgb_floor). Unbounded, the surge is far beyond any base; bounded, it is the base's 1 m/s.
  ObstacleSet obs;
  obs.push(Obstacle{0.0, 0.9, 0.0, -0.5, 0.6});
  const VelocityCommand u_c{0.5, 0.0};
  const BarrierState at0 = barrier_state(Pose2{0, 0, 0}, obs, bounded);
  const double psi = std::asin(1.5 * bounded.lgb_floor / at0.dB_dy);  // L0 = dB/dy sin(psi) (dB/dx = 0)
  const CbfOutput spike = cbf_avoidance(Pose2{0, 0, psi}, u_c, obs, unbounded);
  const CbfOutput fixed = cbf_avoidance(Pose2{0, 0, psi}, u_c, obs, bounded);
  ASSERT_TRUE(spike.active);
  EXPECT_NEAR(spike.LgB0, 1.5 * bounded.lgb_floor, 1e-9);
  EXPECT_GT(std::abs(u_c.u + spike.u_o.u), 10.0) << "the scene no longer shows the spike";
  EXPECT_NEAR(u_c.u + fixed.u_o.u, -bounded.surge_limit, 1e-12);  // L0 > 0: backing off lowers B_dot most
}

TEST(CbfLaw, FixedCapacity) {
  ObstacleSet obs;
  for (std::size_t i = 0; i < kMaxObstacles; ++i) {
    ASSERT_TRUE(obs.push(Obstacle{10.0 + static_cast<double>(i), 0.0, 0, 0, 0.6}));
  }
  EXPECT_FALSE(obs.push(Obstacle{}));
  EXPECT_EQ(obs.count, kMaxObstacles);
  const BarrierState b = barrier_state(Pose2{}, obs, CbfParams{});
  EXPECT_EQ(b.nearest, 0);
  EXPECT_GT(b.B, 0.0);
}

}  // namespace
}  // namespace trellis::laws
