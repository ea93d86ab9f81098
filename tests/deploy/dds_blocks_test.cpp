// The DDS blocks in one process: each block driven by the block harness, the other end of its topic a plain
// trellis::dds endpoint on the same (shared) participant. Loopback only, domain ids 100..119, a discovery tag
// unique to this process.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "deploy_test_support.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"
#include "runtime/metrics.h"

namespace {

trellis::HarnessOptions tick(std::map<std::string, int> widths = {}) {
  trellis::HarnessOptions o;
  o.period = 0.01;
  o.input_widths = std::move(widths);
  return o;
}

using namespace trellis;
using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;
using dds::Reader;
using dds::Writer;
using dds::QosProfile;

const bool kAlarm = install_alarm(60);
const std::string kTag = dds::unique_discovery_tag("trellis-deploy-blocks");
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string params(std::uint32_t domain, const std::string& extra = "") {
  return "{" + block_dds_params(domain, kTag) + (extra.empty() ? "" : ", " + extra) + "}";
}
std::shared_ptr<const dds::Participant> participant(std::uint32_t domain) {
  return dds::blocks::shared_participant(loopback_settings(domain, kTag));
}

m::PoseStamped pose_msg(double x, double y, double psi) {
  m::PoseStamped p{};
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.orientation.z = std::sin(psi / 2);
  p.pose.orientation.w = std::cos(psi / 2);
  return p;
}

// Writes `sample` and steps the block until `done` holds (local delivery is immediate; this absorbs scheduling).
template <class W, class S, class F>
bool write_until(W& w, const S& sample, BlockHarness& b, F done, double& t) {
  w.write(sample);
  return eventually([&] {
    b.step(t);
    t += 0.01;
    return done();
  }, 2000ms);
}

// ---- domain and transport -------------------------------------------------------------------------------------

// The settings a pose reader with these parameter values resolves to (defaults for the others).
dds::blocks::DomainSettings resolve(std::int64_t domain_id = -1, const std::string& transport = "auto") {
  const BlockType* type = Registry::global().find("dds.pose_reader");
  std::vector<ParamValue> v;
  for (const auto& p : type->params) {
    if (p.name == "domain_id") v.emplace_back(domain_id);
    else if (p.name == "transport") v.emplace_back(transport);
    else v.push_back(*p.default_value);
  }
  return dds::blocks::resolve_domain(Params(&type->params, v));
}

TEST(DdsBlocksDomain, ParameterThenEnvironmentThenZero) {
  for (const char* e : {"TRELLIS_DDS_DOMAIN", "ROS_DOMAIN_ID", "CYCLONEDDS_URI", "TRELLIS_DDS_TAG"}) ::unsetenv(e);
  EXPECT_EQ(resolve().domain_id, 0u);
  EXPECT_EQ(resolve().transport, dds::blocks::Transport::loopback) << "auto without CYCLONEDDS_URI: loopback only";
  EXPECT_EQ(resolve(7).domain_id, 7u);
  ::setenv("ROS_DOMAIN_ID", "12", 1);
  EXPECT_EQ(resolve().domain_id, 12u);
  ::setenv("TRELLIS_DDS_DOMAIN", "33", 1);
  ::setenv("TRELLIS_DDS_TAG", "tag-from-env", 1);
  EXPECT_EQ(resolve().domain_id, 33u);
  EXPECT_EQ(resolve(7).domain_id, 7u) << "the block's own domain_id wins";
  EXPECT_EQ(resolve().discovery_tag, "tag-from-env");
  ::setenv("CYCLONEDDS_URI", "<CycloneDDS/>", 1);
  EXPECT_EQ(resolve().transport, dds::blocks::Transport::environment) << "auto follows CYCLONEDDS_URI";
  EXPECT_EQ(resolve(-1, "loopback").transport, dds::blocks::Transport::loopback);
  ::setenv("TRELLIS_DDS_DOMAIN", "not-a-number", 1);
  EXPECT_THROW(resolve(), ParamError);
  ::setenv("TRELLIS_DDS_DOMAIN", "400", 1);
  EXPECT_THROW(resolve(), ParamError);
  for (const char* e : {"TRELLIS_DDS_DOMAIN", "ROS_DOMAIN_ID", "CYCLONEDDS_URI", "TRELLIS_DDS_TAG"}) ::unsetenv(e);
}

TEST(DdsBlocksDomain, BadParametersAreGraphErrors) {
  EXPECT_THROW(BlockHarness("dds.pose_reader", "{topic: 'bad topic'}"), GraphError);
  EXPECT_THROW(BlockHarness("dds.pose_reader", "{domain_id: 300}"), GraphError);
  EXPECT_THROW(BlockHarness("dds.remote_stick", "{axis_u: 1, axis_r: 1}", tick()), GraphError);
  EXPECT_THROW(BlockHarness("dds.remote_stick", "{sign_u: 0.5}", tick()), GraphError);
}

TEST(DdsBlocksDomain, OneParticipantPerDomainAndConflictsRefused) {
  auto a = participant(100);
  auto b = participant(100);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_THROW(dds::blocks::shared_participant(loopback_settings(100, kTag + "-other")), std::runtime_error);
  // Two blocks on one domain use it: their initialisation succeeds and they talk to each other.
  BlockHarness w("dds.pose_writer", params(100), tick());
  BlockHarness r("dds.pose_reader", params(100), tick());
  w.initialize();
  r.initialize();
  w.set_input("pose", {1.0, 2.0, 0.5});
  w.set_input("stale", {0.0});
  double t = 0;
  EXPECT_TRUE(eventually([&] {
    w.step(t);
    r.step(t);
    t += 0.01;
    return r.output("stale")[0] == 0.0;
  }));
  EXPECT_NEAR(r.output("pose")[2], 0.5, 1e-12);
  // A block asking for another tag on the same domain fails at initialisation, not silently.
  BlockHarness other("dds.pose_reader", "{domain_id: 100, transport: loopback, discovery_tag: 'x'}", tick());
  EXPECT_THROW(other.initialize(), std::runtime_error);
}

// ---- pose -----------------------------------------------------------------------------------------------------

TEST(DdsPoseReader, HoldsTheLastValidPoseAndCountsEveryRejection) {
  BlockHarness b("dds.pose_reader", params(101, "deadline: 0.5, initial_pose: [1, 2, 3]"), tick());
  b.initialize();
  double t = 0;
  b.step(t);
  EXPECT_EQ(b.output("pose"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(b.output("stale")[0], 1.0);
  EXPECT_EQ(b.output("age")[0], std::numeric_limits<double>::infinity());

  Writer<m::PoseStamped> w(*participant(101), "pose");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  ASSERT_TRUE(write_until(w, pose_msg(5, -1, 0.7), b, [&] { return b.output("stale")[0] == 0.0; }, t));
  EXPECT_DOUBLE_EQ(b.output("pose")[0], 5);
  EXPECT_DOUBLE_EQ(b.output("pose")[1], -1);
  EXPECT_NEAR(b.output("pose")[2], 0.7, 1e-12);
  EXPECT_LT(b.output("age")[0], 0.5);

  auto expect_rejected = [&](m::PoseStamped bad, double count) {
    ASSERT_TRUE(write_until(w, bad, b, [&] { return b.output("rejected")[0] == count; }, t)) << count;
    EXPECT_DOUBLE_EQ(b.output("pose")[0], 5) << "held";
    EXPECT_NEAR(b.output("pose")[2], 0.7, 1e-12);
  };
  m::PoseStamped p = pose_msg(6, 0, 0);
  p.pose.position.x = kNaN;
  expect_rejected(p, 1);
  p = pose_msg(6, 0, 0);
  p.pose.orientation.w = std::numeric_limits<double>::infinity();
  expect_rejected(p, 2);
  expect_rejected(pose_msg(6e4, 0, 0), 3);
  p = pose_msg(6, 0, 0);
  p.pose.orientation = m::Quaternion{};  // all zero: an unset orientation
  expect_rejected(p, 4);
  p = pose_msg(6, 0, 0);
  p.pose.orientation.w = 3.0;
  expect_rejected(p, 5);
  EXPECT_EQ(metric(b.block(), "dds.pose.rejected"), 5);
  EXPECT_EQ(metric(b.block(), "dds.pose.rejected_non_finite"), 2);
  EXPECT_EQ(metric(b.block(), "dds.pose.rejected_out_of_range"), 2);
  EXPECT_EQ(metric(b.block(), "dds.pose.rejected_malformed"), 1);
  EXPECT_EQ(metric(b.block(), "dds.pose.accepted"), 1);
}

TEST(DdsPoseReader, StaleAfterTheDeadlineWhileRejectedMessagesKeepArriving) {
  BlockHarness b("dds.pose_reader", params(102, "deadline: 0.05"), tick());
  b.initialize();
  Writer<m::PoseStamped> w(*participant(102), "pose");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(write_until(w, pose_msg(1, 1, 0), b, [&] { return b.output("stale")[0] == 0.0; }, t));
  // Only NaN poses from now on: they do not refresh the pose, so it goes stale at its deadline.
  m::PoseStamped nan = pose_msg(kNaN, 0, 0);
  const double start = monotonic_now_s();
  ASSERT_TRUE(eventually([&] {
    w.write(nan);
    b.step(t);
    t += 0.01;
    return b.output("stale")[0] == 1.0;
  }, 2000ms));
  const double waited = monotonic_now_s() - start;
  EXPECT_GE(b.output("age")[0], 0.05);
  EXPECT_LT(waited, 0.5);
  EXPECT_GT(b.output("rejected")[0], 0.0);
  EXPECT_EQ(b.output("pose")[0], 1.0);
  EXPECT_EQ(metric(b.block(), "dds.pose.stale_events"), 1);
}

TEST(DdsPoseReader, ReadsOdometry) {
  BlockHarness b("dds.pose_reader", params(103, "message: odometry, topic: odometry/filtered"), tick());
  b.initialize();
  Writer<m::Odometry> w(*participant(103), "odometry/filtered");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  m::Odometry o{};
  o.pose.pose = pose_msg(3, 4, -1.2).pose;
  double t = 0;
  ASSERT_TRUE(write_until(w, o, b, [&] { return b.output("stale")[0] == 0.0; }, t));
  EXPECT_NEAR(b.output("pose")[2], -1.2, 1e-12);
}

// ---- joystick -------------------------------------------------------------------------------------------------

dds::Sample<m::Joy> joy(std::vector<float> axes, std::vector<int> buttons = {}) {
  dds::Sample<m::Joy> j;
  dds::seq_resize(j->axes, static_cast<uint32_t>(axes.size()));
  dds::seq_resize(j->buttons, static_cast<uint32_t>(buttons.size()));
  for (size_t i = 0; i < axes.size(); ++i) j->axes._buffer[i] = axes[i];
  for (size_t i = 0; i < buttons.size(); ++i) j->buttons._buffer[i] = buttons[i];
  dds::blocks::stamp_header(j->header, "");  // the stick refuses a Joy stamped outside [-max_delay, +max_future]
  return j;
}

TEST(DdsRemoteStick, WaitsForTheOperatorThenReadsTheStick) {
  BlockHarness b("dds.remote_stick", params(104, "deadline: 0.2, buttons: 2, axis_u: 1, axis_r: 0, sign_r: -1"),
                 tick());
  b.initialize();
  b.set_input("target", {0.4, -0.2});
  double t = 0;
  b.step(t);
  EXPECT_EQ(b.output("stop")[0], 1.0) << "before_first: stop";
  EXPECT_EQ(b.output("stick")[0], 0.4);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  Writer<m::Joy> w(*participant(104), "joy");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  ASSERT_TRUE(write_until(w, joy({0.25f, -0.5f, 0.0f}, {1, 0, 1}), b, [&] { return b.output("valid")[0] == 1.0; }, t));
  EXPECT_DOUBLE_EQ(b.output("stick")[0], -0.5);
  EXPECT_DOUBLE_EQ(b.output("stick")[1], -0.25);
  EXPECT_EQ(b.output("buttons"), Eigen::Vector2d(1, 0));
  EXPECT_EQ(b.output("stop")[0], 0.0);
  EXPECT_EQ(b.output("released")[0], 0.0);
}

TEST(DdsRemoteStick, MalformedAndNonFiniteJoyRejectedAndCounted) {
  BlockHarness b("dds.remote_stick", params(105, "deadline: 1.0"), tick());
  b.initialize();
  b.set_input("target", {0.0, 0.0});
  Writer<m::Joy> w(*participant(105), "joy");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(write_until(w, joy({0.5f, 0.5f}), b, [&] { return b.output("valid")[0] == 1.0; }, t));
  ASSERT_TRUE(write_until(w, joy({0.9f}), b, [&] { return b.output("rejected")[0] == 1.0; }, t));
  ASSERT_TRUE(write_until(w, joy({std::nanf(""), 0.1f}), b, [&] { return b.output("rejected")[0] == 2.0; }, t));
  ASSERT_TRUE(write_until(w, joy({0.1f, 0.1f, INFINITY}), b, [&] { return b.output("rejected")[0] == 3.0; }, t));
  ASSERT_TRUE(write_until(w, joy({1.5f, 0.1f}), b, [&] { return b.output("rejected")[0] == 4.0; }, t));
  EXPECT_DOUBLE_EQ(b.output("stick")[0], 0.5) << "the last valid stick is held, never the bad one";
  EXPECT_DOUBLE_EQ(b.output("stick")[1], 0.5);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_malformed"), 1);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_non_finite"), 2);
  EXPECT_EQ(metric(b.block(), "dds.joy.rejected_out_of_range"), 1);
}

TEST(DdsRemoteStick, LinkLossReleasesTheStickToItsTargetOrStops) {
  for (const std::string mode : {"release", "stop"}) {
    const std::uint32_t domain = mode == "release" ? 106 : 107;
    BlockHarness b("dds.remote_stick", params(domain, "deadline: 0.05, on_loss: " + mode), tick());
    b.initialize();
    b.set_input("target", {0.7, -0.1});
    Writer<m::Joy> w(*participant(domain), "joy");
    ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
    double t = 0;
    ASSERT_TRUE(write_until(w, joy({0.0f, 0.0f}), b, [&] { return b.output("valid")[0] == 1.0; }, t));
    EXPECT_EQ(b.output("stick")[0], 0.0);
    // No more Joy: past the deadline the stick reads as the target.
    ASSERT_TRUE(eventually([&] {
      b.step(t);
      t += 0.01;
      return b.output("valid")[0] == 0.0;
    }, 2000ms));
    EXPECT_GE(b.output("age")[0], 0.05);
    EXPECT_LT(b.output("age")[0], 0.05 + 0.1);
    EXPECT_EQ(b.output("released")[0], 1.0);
    EXPECT_EQ(b.output("stick")[0], 0.7) << "released: exactly the target, so the blend gives u = u_a";
    EXPECT_EQ(b.output("stick")[1], -0.1);
    EXPECT_EQ(b.output("stop")[0], mode == "stop" ? 1.0 : 0.0);
    EXPECT_EQ(metric(b.block(), "dds.joy.link_lost_events"), 1);
    // The link comes back: the operator's stick again.
    ASSERT_TRUE(write_until(w, joy({0.3f, 0.2f}), b, [&] { return b.output("valid")[0] == 1.0; }, t));
    EXPECT_FLOAT_EQ(b.output("stick")[0], 0.2f);  // ROS layout: axes[1] is u
    EXPECT_EQ(b.output("stop")[0], 0.0);
  }
}

TEST(DdsRemoteStick, PublishesTheForceFeedbackTarget) {
  BlockHarness b("dds.remote_stick", params(108), tick());
  b.initialize();
  Reader<m::ForceFeedbackTarget> r(*participant(108), "trellis/force_feedback");
  ASSERT_TRUE(r.wait_for_writers(1, 2000ms));
  b.set_input("target", {0.35, -1.7});
  m::ForceFeedbackTarget f{};
  double t = 0;
  ASSERT_TRUE(eventually([&] {
    b.step(t);
    t += 0.01;
    return r.take_latest(f);
  }));
  EXPECT_DOUBLE_EQ(f.pitch, 0.35);
  EXPECT_DOUBLE_EQ(f.roll, -1.0) << "clamped";
  EXPECT_DOUBLE_EQ(f.pitch_stiffness, 1000);
  EXPECT_TRUE(f.enabled);
  b.set_input("target", {kNaN, 0.0});
  ASSERT_TRUE(eventually([&] {
    b.step(t);
    t += 0.01;
    return r.take_latest(f);
  }));
  EXPECT_FALSE(f.enabled);
  EXPECT_EQ(f.pitch, 0.0) << "no NaN on the wire";
}

TEST(DdsJoyWriter, RoundTripThroughTheRemoteStick) {
  BlockHarness w("dds.joy_writer", params(109, "axes: 4, axis_u: 2, axis_r: 3, sign_u: -1, buttons: 2"),
                 tick());
  BlockHarness s("dds.remote_stick", params(109, "axis_u: 2, axis_r: 3, sign_u: -1, buttons: 2"), tick());
  w.initialize();
  s.initialize();
  w.set_input("stick", {0.3, -0.6});
  w.set_input("buttons", {0, 1});
  double t = 0;
  ASSERT_TRUE(eventually([&] {
    w.step(t);
    s.step(t);
    t += 0.01;
    return s.output("valid")[0] == 1.0;
  }));
  EXPECT_NEAR(s.output("stick")[0], 0.3, 1e-7);
  EXPECT_NEAR(s.output("stick")[1], -0.6, 1e-7);
  EXPECT_EQ(s.output("buttons"), Eigen::Vector2d(0, 1));
  w.set_input("stick", {kNaN, 0});
  w.step(t);
  EXPECT_EQ(w.output("sent")[0], 0.0) << "a NaN stick is not sent";
}

// ---- obstacles ------------------------------------------------------------------------------------------------

dds::Sample<m::ObstacleArray> obstacles(std::vector<std::array<double, 5>> list) {
  dds::Sample<m::ObstacleArray> a;
  dds::seq_resize(a->obstacles, static_cast<uint32_t>(list.size()));
  for (size_t i = 0; i < list.size(); ++i) {
    m::Obstacle& o = a->obstacles._buffer[i];
    o.id = static_cast<uint32_t>(i);
    o.x = list[i][0];
    o.y = list[i][1];
    o.vx = list[i][2];
    o.vy = list[i][3];
    o.radius = list[i][4];
  }
  return a;
}

TEST(DdsObstacleReader, SlotsAbsentSlotsAndRejections) {
  BlockHarness b("dds.obstacle_reader", params(110, "capacity: 3, margin: 0.5"), tick());
  b.initialize();
  Writer<m::ObstacleArray> w(*participant(110), "obstacles");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(write_until(w, obstacles({{10, 2.8, 0, 0, 0.1}, {5, 0, 0.35, 0, 0.1}}), b,
                          [&] { return b.output("valid")[0] == 1.0; }, t));
  Eigen::VectorXd expected(15);
  expected << 10, 2.8, 0, 0, 0.6, 5, 0, 0.35, 0, 0.6, 0, 0, 0, 0, 0;
  EXPECT_TRUE(b.output("obstacles").isApprox(expected)) << b.output("obstacles").transpose();
  EXPECT_EQ(b.output("count")[0], 2.0);
  ASSERT_TRUE(write_until(w, obstacles({{1, 1, 0, 0, 0.1}, {2, 2, 0, 0, 0.1}, {3, 3, 0, 0, 0.1}, {4, 4, 0, 0, 0.1}}),
                          b, [&] { return b.output("rejected")[0] == 1.0; }, t));
  ASSERT_TRUE(write_until(w, obstacles({{1, kNaN, 0, 0, 0.1}}), b, [&] { return b.output("rejected")[0] == 2.0; }, t));
  ASSERT_TRUE(write_until(w, obstacles({{1, 1, 0, 0, -0.2}}), b, [&] { return b.output("rejected")[0] == 3.0; }, t));
  EXPECT_TRUE(b.output("obstacles").isApprox(expected)) << "the last valid list is held";
  // An empty list is valid: every slot absent.
  ASSERT_TRUE(write_until(w, obstacles({}), b, [&] { return b.output("count")[0] == 0.0; }, t));
  EXPECT_EQ(b.output("obstacles").norm(), 0.0);
  EXPECT_EQ(metric(b.block(), "dds.obstacles.rejected_malformed"), 1);
}

TEST(DdsObstacleWriter, RoundTripWithMargin) {
  BlockHarness w("dds.obstacle_writer", params(111, "margin: 0.5"), tick({{"obstacles", 10}}));
  BlockHarness r("dds.obstacle_reader", params(111, "capacity: 2, margin: 0.5"), tick());
  w.initialize();
  r.initialize();
  w.set_input("obstacles", {10, 2.8, 0, 0, 0.6, 0, 0, 0, 0, 0});
  double t = 0;
  ASSERT_TRUE(eventually([&] {
    w.step(t);
    r.step(t);
    t += 0.01;
    return r.output("valid")[0] == 1.0;
  }));
  EXPECT_EQ(r.output("count")[0], 1.0);
  EXPECT_NEAR(r.output("obstacles")[4], 0.6, 1e-12);
  EXPECT_EQ(r.output("obstacles")[9], 0.0);
}

// ---- velocity command -----------------------------------------------------------------------------------------

TEST(DdsCmdVelWriter, GateNonFiniteSaturationAndZeroAtTerminate) {
  // No ramp here (max_du, max_dr 0): this test is about the gate; tests/deploy/stick_link_test.cpp tests the ramp.
  BlockHarness b("dds.cmd_vel_writer", params(112, "max_u: 1.0, max_r: 1.0, max_du: 0, max_dr: 0, stop_width: 2"),
                 tick());
  const auto p = participant(112);  // keep it: the reader's entities would otherwise outlive the pool's entry
  Reader<m::Twist> r(*p, "cmd_vel");
  b.initialize();
  ASSERT_TRUE(r.wait_for_writers(1, 2000ms));
  m::Twist got{};
  double t = 0;
  auto send = [&](std::vector<double> u, std::vector<double> stop) {
    b.set_input("u", u);
    b.set_input("stop", stop);
    b.step(t);
    t += 0.01;
    return eventually([&] { return r.take_latest(got); }, 2000ms);
  };
  ASSERT_TRUE(send({0.6, -0.2}, {0, 0}));
  EXPECT_EQ(got.linear.x, 0.6);
  EXPECT_EQ(got.angular.z, -0.2);
  EXPECT_EQ(b.output("stopped")[0], 0.0);
  ASSERT_TRUE(send({0.6, -0.2}, {1, 0}));
  EXPECT_EQ(got.linear.x, 0.0) << "pose stale: zero";
  EXPECT_EQ(got.angular.z, 0.0);
  EXPECT_EQ(b.output("stop_reasons")[0], 1.0);
  ASSERT_TRUE(send({kNaN, 0.1}, {0, 0}));
  EXPECT_EQ(got.linear.x, 0.0) << "a NaN command is never sent";
  EXPECT_EQ(got.angular.z, 0.0);
  EXPECT_EQ(b.output("rejected")[0], 1.0);
  ASSERT_TRUE(send({2.5, 0.1}, {0, 0}));
  EXPECT_EQ(got.linear.x, 1.0) << "saturated";
  ASSERT_TRUE(send({0.5, 0.1}, {0, 0}));
  EXPECT_EQ(got.linear.x, 0.5);
  b.block().terminate();
  m::Twist last{};
  int n = 0;
  ASSERT_TRUE(eventually([&] {
    while (r.take_latest(last)) ++n;
    return n > 0;
  }));
  EXPECT_EQ(last.linear.x, 0.0) << "the last command is zero";
  EXPECT_EQ(last.angular.z, 0.0);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.final_zero_sent"), 1);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.final_zero_acked"), 1);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.non_finite_commands"), 1);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.saturated_commands"), 1);
  EXPECT_EQ(metric(b.block(), "dds.cmd_vel.stop_events"), 1);  // stop request and NaN: consecutive ticks
}

TEST(DdsCmdVelReader, TimeoutZeroesTheCommandAndRejectsNaN) {
  BlockHarness b("dds.cmd_vel_reader", params(113, "deadline: 0.05"), tick());
  b.initialize();
  Writer<m::Twist> w(*participant(113), "cmd_vel");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  m::Twist c{};
  c.linear.x = 0.8;
  c.angular.z = 0.1;
  double t = 0;
  ASSERT_TRUE(write_until(w, c, b, [&] { return b.output("valid")[0] == 1.0; }, t));
  EXPECT_EQ(b.output("u")[0], 0.8);
  c.linear.y = kNaN;
  ASSERT_TRUE(write_until(w, c, b, [&] { return b.output("rejected")[0] == 1.0; }, t));
  EXPECT_EQ(b.output("u")[0], 0.8);
  ASSERT_TRUE(eventually([&] {
    b.step(t);
    t += 0.01;
    return b.output("valid")[0] == 0.0;
  }));
  EXPECT_EQ(b.output("u")[0], 0.0) << "command timeout";
}

// ---- telemetry and force feedback -----------------------------------------------------------------------------

TEST(DdsTelemetry, WriterToReaderWithFlags) {
  BlockHarness w("dds.telemetry_writer", params(114, "rejected_width: 2"), tick());
  BlockHarness r("dds.telemetry_reader", params(114), tick());
  w.initialize();
  r.initialize();
  w.set_input("lambda", {0.8});
  w.set_input("epsilon", {0.9});
  w.set_input("weights", {0.5, 0.95});
  w.set_input("u", {0.4, 0.1});
  w.set_input("u_a", {0.6, 0.0});
  w.set_input("pose_stale", {1});
  w.set_input("stopped", {1});
  w.set_input("released", {1});
  w.set_input("rejected", {2, 3});
  w.set_input("B", {std::numeric_limits<double>::infinity()});
  double t = 0;
  ASSERT_TRUE(eventually([&] {
    w.step(t);
    r.step(t);
    t += 0.01;
    return r.output("valid")[0] == 1.0;
  }));
  EXPECT_EQ(r.output("lambda")[0], 0.8);
  EXPECT_EQ(r.output("epsilon")[0], 0.9);
  EXPECT_EQ(r.output("weights"), Eigen::Vector2d(0.5, 0.95));
  EXPECT_EQ(r.output("u"), Eigen::Vector2d(0.4, 0.1));
  const auto flags = static_cast<std::uint32_t>(r.output("flags")[0]);
  EXPECT_TRUE(flags & m::telemetry::kPoseStale);
  EXPECT_TRUE(flags & m::telemetry::kStopped);
  EXPECT_TRUE(flags & m::telemetry::kHumanReleased);
  EXPECT_EQ(r.output("mode")[0], m::telemetry::kModeStopped);
  EXPECT_EQ(r.output("counts")[2], 5.0);
  EXPECT_EQ(r.output("cbf")[1], 0.0) << "an infinite B is sent as 0, never as inf";
  EXPECT_GT(metric(w.block(), "dds.trellis/telemetry.sanitised_values"), 0);
}

TEST(DdsForceFeedbackReader, CentresWhenStale) {
  BlockHarness s("dds.remote_stick", params(115), tick());
  BlockHarness f("dds.force_feedback_reader", params(115, "deadline: 0.05"), tick());
  s.initialize();
  f.initialize();
  s.set_input("target", {0.45, 0.2});
  double t = 0;
  ASSERT_TRUE(eventually([&] {
    s.step(t);
    f.step(t);
    t += 0.01;
    return f.output("valid")[0] == 1.0;
  }));
  EXPECT_EQ(f.output("target"), Eigen::Vector2d(0.45, 0.2));
  EXPECT_EQ(f.output("enabled")[0], 1.0);
  ASSERT_TRUE(eventually([&] {
    f.step(t);
    t += 0.01;
    return f.output("valid")[0] == 0.0;
  }));
  EXPECT_EQ(f.output("target"), Eigen::Vector2d(0, 0));
}

}  // namespace
