// The stick link under a flood, a second writer and a stall (issue 15): dds.remote_stick judging every Joy of a
// tick and binding one operator, dds.cmd_vel_reader refusing commands beyond the robot's limits, and
// dds.cmd_vel_writer ramping a command that resumes. The laws (S1..S4, R1, R2) first, then the blocks on loopback:
// domain ids 210..219, a discovery tag unique to this process, an alarm per test, every wait bounded.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "deploy_test_support.h"
#include "io/dds/blocks/command_ramp.h"
#include "io/dds/blocks/stick_link.h"
#include "runtime/block_harness.h"
#include "runtime/metrics.h"

namespace {

using namespace trellis;
using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;
namespace sl = trellis::dds::blocks;

const bool kAlarm = install_alarm(120);
const std::string kTag = dds::unique_discovery_tag("trellis-stick-link");
constexpr double kInf = std::numeric_limits<double>::infinity();

HarnessOptions tick() {
  HarnessOptions o;
  o.period = 0.01;
  return o;
}
std::string params(std::uint32_t domain, const std::string& extra = "") {
  return "{" + block_dds_params(domain, kTag) + (extra.empty() ? "" : ", " + extra) + "}";
}
std::shared_ptr<const dds::Participant> participant(std::uint32_t domain) {
  return dds::blocks::shared_participant(loopback_settings(domain, kTag));
}

// A Joy in ROS's layout (axes[0] yaw, axes[1] forward) stamped now, `extra_axes` zeros after the two.
dds::Sample<m::Joy> joy(float yaw, float forward, std::uint32_t extra_axes = 0) {
  dds::Sample<m::Joy> j;
  dds::seq_resize(j->axes, 2 + extra_axes);
  j->axes._buffer[0] = yaw;
  j->axes._buffer[1] = forward;
  dds::seq_resize(j->buttons, 1);
  dds::blocks::stamp_header(j->header, "operator_stick");
  return j;
}

// ---- the laws -------------------------------------------------------------------------------------------------

TEST(StickLinkLaws, SizeAndStampWindow) {
  EXPECT_TRUE(sl::joy_fits(8, 13, 32, 32));
  EXPECT_TRUE(sl::joy_fits(32, 32, 32, 32));
  EXPECT_FALSE(sl::joy_fits(33, 0, 32, 32));
  EXPECT_FALSE(sl::joy_fits(2, 1000000, 32, 32));
  using V = sl::StampVerdict;
  EXPECT_EQ(sl::check_stamp_window(100.0, 100.4, 0.5, 0.1), V::in_time);
  EXPECT_EQ(sl::check_stamp_window(100.0, 100.6, 0.5, 0.1), V::late);
  EXPECT_EQ(sl::check_stamp_window(100.09, 100.0, 0.5, 0.1), V::in_time);
  EXPECT_EQ(sl::check_stamp_window(100.2, 100.0, 0.5, 0.1), V::future);
  EXPECT_EQ(sl::check_stamp_window(103600.0, 100.0, 0.5, 0.0), V::in_time) << "future side off";
  EXPECT_EQ(sl::check_stamp_window(0.0, 1.7e9, 0.0, 0.1), V::in_time) << "past side off";
  EXPECT_EQ(sl::check_stamp_window(kInf, 100.0, 0.5, 0.1), V::non_finite);
  EXPECT_EQ(sl::check_stamp_window(kInf, 100.0, 0.0, 0.0), V::in_time) << "both off: no check at all";
}

TEST(StickLinkLaws, BindingAndRebinding) {
  sl::OperatorBinding b;
  EXPECT_TRUE(sl::from_operator(b, 7)) << "nothing bound: anyone may make first contact";
  b.bound = true;
  b.writer = 7;
  b.last_valid_s = 10.0;
  EXPECT_TRUE(sl::from_operator(b, 7));
  EXPECT_FALSE(sl::from_operator(b, 8));
  EXPECT_FALSE(sl::may_rebind(b, false, 10.5, 1.0)) << "silent for less than rebind_after";
  EXPECT_FALSE(sl::may_rebind(b, true, 100.0, 1.0)) << "still matched (a paused station): never displaced";
  EXPECT_TRUE(sl::may_rebind(b, false, 11.0, 1.0));
  EXPECT_FALSE(sl::may_rebind(b, false, 1e6, 0.0)) << "rebind_after 0: never";
}

TEST(CommandRampLaws, RisesAtTheLimitFallsAtOnce) {
  EXPECT_DOUBLE_EQ(sl::ramp_axis(0.65, 0.0, 3.0, 0.01), 0.03);
  EXPECT_DOUBLE_EQ(sl::ramp_axis(0.65, 0.6, 3.0, 0.01), 0.63);
  EXPECT_DOUBLE_EQ(sl::ramp_axis(0.1, 0.6, 3.0, 0.01), 0.1) << "slowing down is immediate";
  EXPECT_DOUBLE_EQ(sl::ramp_axis(0.0, 0.6, 3.0, 0.01), 0.0) << "stopping is immediate";
  EXPECT_DOUBLE_EQ(sl::ramp_axis(-0.5, 0.1, 3.0, 0.01), -0.03) << "a reversal ramps from zero";
  EXPECT_DOUBLE_EQ(sl::ramp_axis(-1.0, -0.5, 6.0, 0.01), -0.56);
  EXPECT_DOUBLE_EQ(sl::ramp_axis(0.65, 0.0, 0.0, 0.01), 0.65) << "no ramp";
  EXPECT_DOUBLE_EQ(sl::base_holds(0.65, 0.2, 0.5), 0.65);
  EXPECT_DOUBLE_EQ(sl::base_holds(0.65, 0.6, 0.5), 0.0) << "the base's command timeout zeroed it";
  EXPECT_DOUBLE_EQ(sl::base_holds(0.65, kInf, 0.5), 0.0) << "nothing sent yet";
  // Randomised: from any held value, one tick moves at most a dt beyond the span [min(0, v_base), max(0, v_base)].
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> v(-2.0, 2.0);
  for (int i = 0; i < 10000; ++i) {
    const double cmd = v(rng), base = v(rng);
    const double out = sl::ramp_axis(cmd, base, 3.0, 0.01);
    EXPECT_LE(out, std::max(0.0, base) + 0.03 + 1e-12);
    EXPECT_GE(out, std::min(0.0, base) - 0.03 - 1e-12);
    EXPECT_LE(std::abs(out - cmd), std::abs(cmd) + 1e-12) << "never further from the command than zero is";
  }
}

// ---- the flood --------------------------------------------------------------------------------------------------

// The 700 hostile samples, 100 of each kind, from the operator's own writer (a broken or compromised
// station: the GUID binding does not help, the validation must) interleaved with its valid samples at 100 Hz.
enum Hostile { kNaN, kInfAxis, kHuge, kOneAxis, kNoAxes, kFuture, kMillionAxes, kKinds };

dds::Sample<m::Joy> hostile(int kind) {
  switch (kind) {
    case kNaN: return joy(std::nanf(""), 0.5f);
    case kInfAxis: return joy(0.1f, INFINITY);
    case kHuge: return joy(3e38f, 1.0f);
    case kOneAxis: {
      dds::Sample<m::Joy> j = joy(1.0f, 1.0f);
      dds::seq_resize(j->axes, 1);
      return j;
    }
    case kNoAxes: {
      dds::Sample<m::Joy> j = joy(1.0f, 1.0f);
      dds::seq_resize(j->axes, 0);
      return j;
    }
    case kFuture: {
      dds::Sample<m::Joy> j = joy(1.0f, 1.0f);
      j->header.stamp = dds::to_ros_time(dds::blocks::ros_now_ns() + 3600LL * 1000000000LL);  // 1 h ahead
      return j;
    }
    default: return joy(1.0f, 1.0f, 1000000 - 2);  // 10^6 axes, a 4 MB message
  }
}

TEST(StickLinkFlood, SevenHundredHostileSamplesAmongTheOperatorsLoseNoTick) {
  // deadline 2 s: the link is judged by what the block accepted, not by how fast this loaded machine runs the loop.
  BlockHarness b("dds.remote_stick", params(210, "deadline: 2.0"), tick());
  b.initialize();
  b.set_input("target", {0.0, 0.0});
  dds::Writer<m::Joy> w(*participant(210), "joy");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  std::mt19937 rng(700);
  double t = 0;
  int wrong_ticks = 0, lost_ticks = 0;
  for (int k = 0; k < 100; ++k) {
    // The operator's sample somewhere among the tick's seven hostile ones: first, last or between.
    const int at = static_cast<int>(rng() % (kKinds + 1));
    const float forward = 0.01f * static_cast<float>(k % 50), yaw = -0.2f;
    for (int i = 0; i <= kKinds; ++i) {
      if (i == at) {
        ASSERT_TRUE(w.write(joy(yaw, forward)));
      }
      if (i < kKinds) {
        ASSERT_TRUE(w.write(hostile((i + k) % kKinds)));
      }
    }
    const double accepted_before = metric(b.block(), "dds.joy.accepted");
    b.step(t);
    t += 0.01;
    // Local delivery is complete when write() returns: this tick saw all eight samples.
    if (metric(b.block(), "dds.joy.accepted") != accepted_before + 1) ++lost_ticks;
    if (b.output("stick")[0] != static_cast<double>(forward) || b.output("stick")[1] != static_cast<double>(yaw))
      ++wrong_ticks;
  }
  EXPECT_EQ(lost_ticks, 0) << "a tick without the operator's sample";
  EXPECT_EQ(wrong_ticks, 0) << "a tick whose stick was not the operator's";
  EXPECT_EQ(b.output("rejected")[0], 700.0);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected"), 700);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_non_finite"), 200);   // NaN, inf
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_out_of_range"), 100);  // 3e38
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_malformed"), 200);     // 1 axis, 0 axes
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_future"), 100);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_oversize"), 100);      // 10^6 axes
  EXPECT_EQ(metric(b.block(), "dds.joy.link_lost_events"), 0);
  EXPECT_EQ(metric(b.block(), "dds.joy.operator_binds"), 1);
  EXPECT_EQ(metric(b.block(), "dds.joy.backlog_ticks"), 0);
  EXPECT_GE(metric(b.block(), "dds.joy.rejection_log_lines"), 1) << "the rejections were reported on stderr";
}

TEST(StickLinkFlood, ASecondWriterIsRejectedAndCounted) {
  BlockHarness b("dds.remote_stick", params(211, "deadline: 2.0"), tick());
  b.initialize();
  b.set_input("target", {0.0, 0.0});
  dds::Writer<m::Joy> op(*participant(211), "joy");
  dds::Writer<m::Joy> foreign(*participant(211), "joy");
  ASSERT_TRUE(op.wait_for_readers(1, 2000ms));
  ASSERT_TRUE(foreign.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(op.write(joy(0.1f, 0.2f)));  // first contact: this writer is the operator
  b.step(t);
  ASSERT_EQ(b.output("valid")[0], 1.0);
  int wrong = 0;
  for (int k = 0; k < 200; ++k) {  // the foreign writer at twice the operator's rate, full deflection
    ASSERT_TRUE(foreign.write(joy(1.0f, 1.0f)));
    if (k % 2 == 0) {
      ASSERT_TRUE(op.write(joy(0.1f, 0.2f)));
    }
    ASSERT_TRUE(foreign.write(joy(-1.0f, 1.0f)));
    t += 0.01;
    b.step(t);
    if (b.output("stick")[0] != static_cast<double>(0.2f) || b.output("stick")[1] != static_cast<double>(0.1f)) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "ticks won by the foreign writer";
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_foreign"), 400);
  EXPECT_EQ(b.output("rejected")[0], 400.0);
  EXPECT_EQ(metric(b.block(), "dds.joy.accepted"), 101);
}

TEST(StickLinkFlood, GarbageFirstDoesNotBindAndAGoneOperatorIsReplacedAfterRebindAfter) {
  BlockHarness b("dds.remote_stick", params(212, "deadline: 0.1, rebind_after: 0.2"), tick());
  b.initialize();
  b.set_input("target", {0.5, 0.0});
  auto p = participant(212);
  auto garbage = std::make_unique<dds::Writer<m::Joy>>(*p, "joy");
  ASSERT_TRUE(garbage->wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(garbage->write(hostile(kNaN)));  // invalid: binds nobody
  b.step(t);
  EXPECT_EQ(b.output("stop")[0], 1.0) << "before_first: stop, still waiting";
  auto station = std::make_unique<dds::Writer<m::Joy>>(*p, "joy");
  ASSERT_TRUE(station->wait_for_readers(1, 2000ms));
  ASSERT_TRUE(station->write(joy(0.0f, 0.4f)));
  t += 0.01;
  b.step(t);
  ASSERT_EQ(b.output("valid")[0], 1.0) << "the first valid sample binds its writer";
  EXPECT_FLOAT_EQ(b.output("stick")[0], 0.4f);
  ASSERT_TRUE(garbage->write(joy(0.0f, 1.0f)));  // now valid, but not the operator
  t += 0.01;
  b.step(t);
  EXPECT_FLOAT_EQ(b.output("stick")[0], 0.4f);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_foreign"), 1);
  // The station goes away (its writer deleted): the other writer is refused until the station is gone for
  // rebind_after (monotonic, at least 0.2 s), then it binds.
  station.reset();
  ASSERT_TRUE(eventually([&] {
    if (!garbage->write(joy(0.0f, 0.9f))) return false;
    t += 0.01;
    b.step(t);
    return b.output("valid")[0] == 1.0 && b.output("stick")[0] == static_cast<double>(0.9f);
  }, 5000ms));
  EXPECT_EQ(metric(b.block(), "dds.joy.operator_binds"), 2);
  EXPECT_GE(metric(b.block(), "dds.joy.rejected_foreign"), 2) << "refused while the station was still recent";
}

TEST(StickLinkFlood, NeverRebindsWhenRebindAfterIsZero) {
  BlockHarness b("dds.remote_stick", params(213, "deadline: 0.05, rebind_after: 0"), tick());
  b.initialize();
  b.set_input("target", {0.5, 0.0});
  auto p = participant(213);
  auto station = std::make_unique<dds::Writer<m::Joy>>(*p, "joy");
  dds::Writer<m::Joy> other(*p, "joy");
  ASSERT_TRUE(station->wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(station->write(joy(0.0f, 0.4f)));
  b.step(t);
  ASSERT_EQ(b.output("valid")[0], 1.0);
  station.reset();
  const double start = monotonic_now_s();
  while (monotonic_now_s() - start < 0.5) {  // well past the deadline: the link is lost, nobody takes over
    ASSERT_TRUE(other.write(joy(0.0f, 0.9f)));
    t += 0.01;
    b.step(t);
    EXPECT_NE(b.output("stick")[0], static_cast<double>(0.9f));
  }
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_EQ(b.output("released")[0], 1.0);
  EXPECT_EQ(metric(b.block(), "dds.joy.operator_binds"), 1);
}

TEST(StickLinkFlood, OperatorFrameIdFiltersAndOversizeButtonsRejected) {
  BlockHarness b("dds.remote_stick", params(214, "operator_frame_id: station_a, max_buttons: 16"), tick());
  b.initialize();
  b.set_input("target", {0.0, 0.0});
  dds::Writer<m::Joy> w(*participant(214), "joy");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(w.write(joy(0.0f, 0.7f)));  // frame_id operator_stick: not the station named
  b.step(t);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_foreign"), 1);
  dds::Sample<m::Joy> j = joy(0.0f, 0.7f);
  dds::set_frame_id(j->header, "station_a");
  dds::seq_resize(j->buttons, 17);
  ASSERT_TRUE(w.write(j));
  t += 0.01;
  b.step(t);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_oversize"), 1);
  dds::seq_resize(j->buttons, 16);
  ASSERT_TRUE(w.write(j));
  t += 0.01;
  b.step(t);
  EXPECT_EQ(b.output("valid")[0], 1.0);
  EXPECT_FLOAT_EQ(b.output("stick")[0], 0.7f);
}

TEST(StickLinkParams, MaxAxesMustCoverTheReadAxes) {
  EXPECT_THROW(BlockHarness("dds.remote_stick", "{max_axes: 1}", tick()), GraphError);
  EXPECT_NO_THROW(BlockHarness("dds.remote_stick", "{max_axes: 2}", tick()));
}

// ---- the velocity command ---------------------------------------------------------------------------------------

TEST(CmdVelReaderLimits, BeyondTheRobotsLimitsRejectedNotClamped) {
  BlockHarness b("dds.cmd_vel_reader", params(215, "deadline: 2.0"), tick());  // defaults: the base's 1 m/s, 2 rad/s
  b.initialize();
  dds::Writer<m::Twist> w(*participant(215), "cmd_vel");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  auto send = [&](double u, double r) {
    m::Twist c{};
    c.linear.x = u;
    c.angular.z = r;
    EXPECT_TRUE(w.write(c));
    b.step(t);
    t += 0.01;
  };
  send(1.0, -2.0);  // exactly at the limits: what dds.cmd_vel_writer sends at saturation
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(1.0, -2.0));
  send(4.9, 0.0);  // the foreign Twist
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(1.0, -2.0)) << "rejected, the last valid command held";
  send(0.5, 2.01);
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(1.0, -2.0));
  send(-1.0000001, 0.0);
  EXPECT_EQ(b.output("rejected")[0], 3.0);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.rejected_out_of_range"), 3);
  send(0.3, 0.1);
  EXPECT_EQ(b.output("u"), Eigen::Vector2d(0.3, 0.1));
}

TEST(CmdVelWriterRamp, ResumingAfterAStallRampsWithTheBasesAcceleration) {
  BlockHarness b("dds.cmd_vel_writer", params(216), tick());  // defaults: 3 m/s^2, 6 rad/s^2, timeout 0.5 s
  const auto p = participant(216);
  dds::Reader<m::Twist> r(*p, "cmd_vel");
  b.initialize();
  ASSERT_TRUE(r.wait_for_writers(1, 2000ms));
  double t = 0;
  m::Twist got{};
  auto step = [&](double u, double yaw, double stop = 0.0) {
    b.set_input("u", {u, yaw});
    b.set_input("stop", {stop});
    b.step(t);
    t += 0.01;
    EXPECT_TRUE(eventually([&] { return r.take_latest(got); }, 2000ms));
    return Eigen::Vector2d(got.linear.x, got.angular.z);
  };
  // From rest: 0 at the first tick (no period elapsed yet), then 0.03 m/s and 0.06 rad/s more per 10 ms tick.
  EXPECT_EQ(step(0.65, 1.0), Eigen::Vector2d(0, 0));
  for (int k = 1; k <= 30; ++k) {
    const Eigen::Vector2d c = step(0.65, 1.0);
    EXPECT_NEAR(c[0], std::min(0.65, 0.03 * k), 1e-12) << k;
    EXPECT_NEAR(c[1], std::min(1.0, 0.06 * k), 1e-12) << k;
    EXPECT_EQ(b.output("command")[0], c[0]) << "the command output is what was sent";
  }
  // A stall longer than the base's command timeout (the robot process stopped): the base zeroed its command, so
  // the command resumes from zero, not at 0.65.
  std::this_thread::sleep_for(600ms);
  EXPECT_NEAR(step(0.65, 1.0)[0], 0.03, 1e-12);
  EXPECT_NEAR(step(0.65, 1.0)[0], 0.06, 1e-12);
  // Slowing down and stopping are immediate; a stop request clears to a ramp from zero.
  EXPECT_NEAR(step(0.05, 0.0)[0], 0.05, 1e-12);
  EXPECT_EQ(step(0.65, 1.0, 1.0), Eigen::Vector2d(0, 0));
  EXPECT_NEAR(step(0.65, 1.0)[0], 0.03, 1e-12);
  EXPECT_GT(metric(b.block(), "dds.cmd_vel.ramped_commands"), 20);
}

}  // namespace
