// The fail-safe logic (blocks/controller/failsafe/failsafe.h) and its simulation blocks, without DDS.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/controller/failsafe/failsafe.h"
#include "runtime/block_harness.h"

namespace {

trellis::HarnessOptions tick() {
  trellis::HarnessOptions o;
  o.period = 0.01;
  return o;
}

using namespace trellis;
using namespace trellis::failsafe;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(FailsafeAge, InfiniteBeforeTheFirstSampleAndFreshUpToTheDeadline) {
  EXPECT_EQ(sample_age(false, 10.0, 0.0), kInf);
  EXPECT_DOUBLE_EQ(sample_age(true, 10.0, 9.75), 0.25);
  EXPECT_TRUE(is_fresh(0.25, 0.25));
  EXPECT_FALSE(is_fresh(0.2500001, 0.25));
  EXPECT_FALSE(is_fresh(kInf, 0.25));
  EXPECT_FALSE(is_fresh(kNaN, 0.25));
}

TEST(FailsafePose, YawFromTheQuaternionAndEveryRejection) {
  PlanarPose p;
  const double psi = 2.5;
  ASSERT_EQ(check_pose(1, 2, 0, 0, 0, std::sin(psi / 2), std::cos(psi / 2), {}, p), Verdict::accepted);
  EXPECT_DOUBLE_EQ(p.x, 1);
  EXPECT_DOUBLE_EQ(p.y, 2);
  EXPECT_NEAR(p.psi, psi, 1e-12);
  // A slightly unnormalised quaternion is normalised, not rejected.
  ASSERT_EQ(check_pose(0, 0, 0, 0, 0, 1.05 * std::sin(-1.0), 1.05 * std::cos(-1.0), {}, p), Verdict::accepted);
  EXPECT_NEAR(p.psi, -2.0, 1e-12);
  const PlanarPose before = p;
  EXPECT_EQ(check_pose(kNaN, 0, 0, 0, 0, 0, 1, {}, p), Verdict::non_finite);
  EXPECT_EQ(check_pose(0, kInfinity, 0, 0, 0, 0, 1, {}, p), Verdict::non_finite);
  EXPECT_EQ(check_pose(0, 0, 0, 0, 0, kNaN, 1, {}, p), Verdict::non_finite);
  EXPECT_EQ(check_pose(2e4, 0, 0, 0, 0, 0, 1, {}, p), Verdict::out_of_range);
  EXPECT_EQ(check_pose(0, 0, 5e3, 0, 0, 0, 1, {}, p), Verdict::out_of_range);
  EXPECT_EQ(check_pose(0, 0, 0, 0, 0, 0, 0, {}, p), Verdict::malformed);
  EXPECT_EQ(check_pose(0, 0, 0, 0, 0, 0, 2, {}, p), Verdict::out_of_range);
  EXPECT_EQ(p.psi, before.psi) << "a rejected pose leaves the output alone";
}

TEST(FailsafeTwist, AnyNonFiniteComponentOrOutOfRange) {
  const double ok[6] = {0.5, 0, 0, 0, 0, -0.3};
  EXPECT_EQ(check_twist(ok, {}), Verdict::accepted);
  double bad[6] = {0.5, 0, kNaN, 0, 0, 0};
  EXPECT_EQ(check_twist(bad, {}), Verdict::non_finite);
  const double fast[6] = {6, 0, 0, 0, 0, 0};
  EXPECT_EQ(check_twist(fast, {}), Verdict::out_of_range);
}

TEST(FailsafeStick, AxesSignsToleranceAndRejections) {
  StickAxes cfg;
  cfg.axis_u = 1;
  cfg.axis_r = 3;
  cfg.sign_r = -1;
  double u = 9, r = 9;
  const std::vector<float> axes = {0.0f, 0.5f, 0.0f, 1.03f};
  ASSERT_EQ(check_stick(axes, cfg, u, r), Verdict::accepted);
  EXPECT_DOUBLE_EQ(u, 0.5);
  EXPECT_DOUBLE_EQ(r, -1.0) << "within tolerance, clamped to 1, then signed";
  const std::vector<float> short_axes = {0.0f, 0.5f};
  EXPECT_EQ(check_stick(short_axes, cfg, u, r), Verdict::malformed);
  const std::vector<float> nan_elsewhere = {std::nanf(""), 0.5f, 0.0f, 0.0f};
  EXPECT_EQ(check_stick(nan_elsewhere, cfg, u, r), Verdict::non_finite) << "a NaN anywhere rejects the message";
  const std::vector<float> too_far = {0.0f, 1.2f, 0.0f, 0.0f};
  EXPECT_EQ(check_stick(too_far, cfg, u, r), Verdict::out_of_range);
  EXPECT_DOUBLE_EQ(u, 0.5) << "outputs untouched on rejection";
}

TEST(FailsafeObstacles, FieldChecks) {
  EXPECT_EQ(check_obstacle(10, 2.8, 0.35, 0, 0.1, {}), Verdict::accepted);
  EXPECT_EQ(check_obstacle(10, kNaN, 0, 0, 0.1, {}), Verdict::non_finite);
  EXPECT_EQ(check_obstacle(10, 2, 0, 0, -0.1, {}), Verdict::out_of_range);
  EXPECT_EQ(check_obstacle(10, 2, 50, 0, 0.1, {}), Verdict::out_of_range);
  EXPECT_EQ(check_obstacle(1e5, 2, 0, 0, 0.1, {}), Verdict::out_of_range);
}

TEST(FailsafeForceFeedback, FieldChecks) {
  EXPECT_EQ(check_force_feedback(0.5, -0.2, 1000, 1000), Verdict::accepted);
  EXPECT_EQ(check_force_feedback(kNaN, 0, 1000, 1000), Verdict::non_finite);
  EXPECT_EQ(check_force_feedback(1.5, 0, 1000, 1000), Verdict::out_of_range);
  EXPECT_EQ(check_force_feedback(0, 0, -1, 1000), Verdict::out_of_range);
}

TEST(FailsafeDelay, OffByDefaultLateWhenOlder) {
  EXPECT_EQ(check_delay(0.0, 100.0, 0.0), Verdict::accepted);
  EXPECT_EQ(check_delay(99.9, 100.0, 0.25), Verdict::accepted);
  EXPECT_EQ(check_delay(99.7, 100.0, 0.25), Verdict::late);
  EXPECT_EQ(check_delay(kNaN, 100.0, 0.25), Verdict::non_finite);
}

TEST(FailsafeRejectCounts, ByKind) {
  RejectCounts c;
  for (Verdict v : {Verdict::accepted, Verdict::non_finite, Verdict::non_finite, Verdict::out_of_range,
                    Verdict::malformed, Verdict::late})
    c.add(v);
  EXPECT_EQ(c.non_finite, 2u);
  EXPECT_EQ(c.out_of_range, 1u);
  EXPECT_EQ(c.malformed, 1u);
  EXPECT_EQ(c.late, 1u);
  EXPECT_EQ(c.total(), 5u);
}

TEST(FailsafeStickLink, LiveLinkPassesThrough) {
  const StickDecision d = stick_failsafe(true, 0.3, -0.4, 0.9, 0.1, LinkLossAction::release);
  EXPECT_EQ(d.u_joy, 0.3);
  EXPECT_EQ(d.r_joy, -0.4);
  EXPECT_FALSE(d.released);
  EXPECT_FALSE(d.stop);
}

TEST(FailsafeStickLink, LostLinkReadsAsTheTargetExactly) {
  const StickDecision d = stick_failsafe(false, 0.3, -0.4, 0.9, 0.1, LinkLossAction::release);
  EXPECT_EQ(d.u_joy, 0.9);
  EXPECT_EQ(d.r_joy, 0.1);
  EXPECT_TRUE(d.released);
  EXPECT_FALSE(d.stop);
  const StickDecision s = stick_failsafe(false, 0.3, -0.4, 0.9, 0.1, LinkLossAction::stop);
  EXPECT_TRUE(s.stop);
  EXPECT_EQ(s.u_joy, 0.9);
  const StickDecision n = stick_failsafe(false, 0.3, -0.4, kNaN, 0.1, LinkLossAction::release);
  EXPECT_TRUE(n.stop) << "a non-finite target cannot be followed";
  EXPECT_EQ(n.u_joy, 0.0);
}

TEST(FailsafeGate, StopReasonsNonFiniteAndSaturation) {
  const double none[3] = {0, 0, 0};
  const double pose_stale[3] = {1, 0, 0};
  const double nan_stop[3] = {0, 0, kNaN};
  EXPECT_EQ(stop_mask(none), 0u);
  EXPECT_EQ(stop_mask(pose_stale), 1u);
  EXPECT_EQ(stop_mask(nan_stop), 4u);
  GateResult g = gate_command(0.7, 0.2, 0, {});
  EXPECT_EQ(g.u, 0.7);
  EXPECT_EQ(g.r, 0.2);
  EXPECT_FALSE(g.stopped);
  g = gate_command(0.7, 0.2, 1u, {});
  EXPECT_EQ(g.u, 0.0);
  EXPECT_EQ(g.r, 0.0);
  EXPECT_TRUE(g.stopped);
  EXPECT_EQ(g.stop_reasons, 1u);
  g = gate_command(kNaN, 0.2, 0, {});
  EXPECT_TRUE(g.stopped);
  EXPECT_TRUE(g.non_finite);
  EXPECT_EQ(g.u, 0.0);
  EXPECT_EQ(g.r, 0.0);
  g = gate_command(0.5, kInfinity, 0, {});
  EXPECT_TRUE(g.non_finite);
  EXPECT_EQ(g.r, 0.0);
  g = gate_command(1.7, -3.0, 0, {1.0, 2.0});
  EXPECT_TRUE(g.saturated);
  EXPECT_EQ(g.u, 1.0);
  EXPECT_EQ(g.r, -2.0);
}

TEST(FailsafeConditionLog, EventsAndTime) {
  ConditionLog log;
  const bool seq[] = {false, true, true, false, true, false};
  double t = 0;
  for (bool b : seq) {
    log.record(b, t, 0.01);
    t += 0.01;
  }
  EXPECT_EQ(log.events, 2u);
  EXPECT_NEAR(log.active_time_s, 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(log.first_at_s, 0.01);
}

// ---- the simulation blocks ------------------------------------------------------------------------------------

TEST(CommandGateBlock, ZeroOnStopAndNonFiniteClampOtherwise) {
  BlockHarness b("failsafe.command_gate", "{max_u: 1.0, max_r: 0.5, stop_width: 2}", tick());
  b.initialize();
  b.set_input("u", {0.6, 0.9});
  b.set_input("stop", {0, 0});
  b.step(0);
  EXPECT_DOUBLE_EQ(b.output("u")[0], 0.6);
  EXPECT_DOUBLE_EQ(b.output("u")[1], 0.5);
  EXPECT_EQ(b.output("stopped")[0], 0.0);
  b.set_input("stop", {0, 1});
  b.step(0.01);
  EXPECT_EQ(b.output("u")[0], 0.0);
  EXPECT_EQ(b.output("stopped")[0], 1.0);
  EXPECT_EQ(b.output("stop_reasons")[0], 2.0);
  b.set_input("stop", {0, 0});
  b.set_input("u", {kNaN, 0.1});
  b.step(0.02);
  EXPECT_EQ(b.output("u")[0], 0.0);
  EXPECT_EQ(b.output("u")[1], 0.0);
  EXPECT_EQ(b.output("stopped")[0], 1.0);
}

TEST(StickWatchdogBlock, ReleasedOrStopPastTheDeadline) {
  BlockHarness b("failsafe.stick_watchdog", "{deadline: 0.25}", tick());
  b.initialize();
  b.set_input("stick", {0.1, 0.2});
  b.set_input("target", {0.6, -0.3});
  b.set_input("age", {0.2});
  b.step(0);
  EXPECT_EQ(b.output("stick")[0], 0.1);
  EXPECT_EQ(b.output("released")[0], 0.0);
  b.set_input("age", {0.26});
  b.step(0.01);
  EXPECT_EQ(b.output("stick")[0], 0.6);
  EXPECT_EQ(b.output("stick")[1], -0.3);
  EXPECT_EQ(b.output("released")[0], 1.0);
  EXPECT_EQ(b.output("stop")[0], 0.0);

  BlockHarness s("failsafe.stick_watchdog", "{deadline: 0.25, on_loss: stop}", tick());
  s.initialize();
  s.set_input("target", {0.6, -0.3});
  s.set_input("age", {std::numeric_limits<double>::infinity()});
  s.step(0);
  EXPECT_EQ(s.output("stop")[0], 1.0);
}

}  // namespace
