// The ROS 2 sensor readers (dds.navsatfix_reader, dds.imu_reader, dds.odometry_reader, dds.tf_reader), the /clock
// reader and the node announcement in one process: each block driven by the block harness, the ROS 2 side a plain
// trellis::dds writer on the same participant. Each reader: a valid sample read as the drivers would (geodesy,
// yaw in the orchard frame), hostile samples (NaN, wrong frame, bad covariance, bad status, a zero-initialised
// message) rejected, counted by kind and the valid value held, and a valid sample not displaced by invalid ones
// that arrive in the same tick. Loopback only, domain ids 225..229.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "deploy_test_support.h"
#include "io/drivers/geodesy.h"
#include "io/dds/ros2/sim_clock.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"
#include "runtime/metrics.h"

namespace {

using namespace trellis;
using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;
using dds::Writer;

const bool kAlarm = install_alarm(60);
const std::string kTag = dds::unique_discovery_tag("trellis-ros2-readers");
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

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

// Writes the samples (in this order, before the block's next tick) and steps the block until `done` holds.
template <class T, class F>
bool deliver(Writer<T>& w, std::initializer_list<T> samples, BlockHarness& b, F done, double& t) {
  for (const T& s : samples) w.write(s);
  return eventually([&] {
    b.step(t);
    t += 0.01;
    return done();
  }, 2000ms);
}

m::Time now_stamp() { return dds::to_ros_time(dds::blocks::ros_now_ns()); }

// ---- NavSatFix ------------------------------------------------------------------------------------------------

constexpr double kLat = 46.3821, kLon = 11.2883, kH = 262.0;

m::NavSatFix fix_at(double lat, double lon) {
  m::NavSatFix f{};
  f.header.stamp = now_stamp();
  dds::set_frame_id(f.header, "gps_link");
  f.status.status = m::navsat::kStatusGbasFix;
  f.status.service = 1;  // SERVICE_GPS
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = kH + 1.0;
  f.position_covariance[0] = f.position_covariance[4] = 0.0004;  // 2 cm
  f.position_covariance[8] = 0.0016;
  f.position_covariance_type = m::navsat::kCovarianceDiagonalKnown;
  return f;
}

TEST(Ros2NavSatFixReader, ReadsTheFixInTheOrchardFrameAndRejectsHostileFixes) {
  BlockHarness b("dds.navsatfix_reader",
                 params(225, "datum: [46.3821, 11.2883, 262.0], row_bearing: 30, frame_id: gps_link, "
                             "max_horizontal_std: 0.1, deadline: 1.0"),
                 tick());
  b.initialize();
  Writer<m::NavSatFix> w(*participant(225), "fix", dds::QosProfile::sensor_data());
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  b.step(t);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_TRUE(std::isnan(b.output("stamp")[0]));

  const double lat = kLat + 1e-4, lon = kLon + 2e-4;
  ASSERT_TRUE(deliver(w, {fix_at(lat, lon)}, b, [&] { return b.output("valid")[0] == 1.0; }, t));
  const drivers::geodesy::LocalFrame frame({kLat, kLon, kH}, 30.0);
  const Eigen::Vector3d expected = frame.local({lat, lon, kH + 1.0});
  EXPECT_NEAR(b.output("position")[0], expected.x(), 1e-9);
  EXPECT_NEAR(b.output("position")[1], expected.y(), 1e-9);
  EXPECT_NEAR(b.output("height")[0], expected.z(), 1e-9);
  EXPECT_NEAR(b.output("horizontal_std")[0], 0.02, 1e-12);
  EXPECT_EQ(b.output("status")[0], 2.0);
  EXPECT_GE(b.output("stamp")[0], 0.0);
  const Eigen::VectorXd held = b.output("position");

  double rejected = 0;
  auto expect_rejected = [&](const m::NavSatFix& bad, const char* kind) {
    const double before = metric(b.block(), std::string("dds.fix.rejected_") + kind);
    rejected += 1;
    ASSERT_TRUE(deliver(w, {bad}, b, [&] { return b.output("rejected")[0] == rejected; }, t)) << kind;
    EXPECT_EQ(metric(b.block(), std::string("dds.fix.rejected_") + kind), before + 1) << kind;
    EXPECT_EQ(b.output("position"), held) << "held";
  };
  m::NavSatFix f = fix_at(kNaN, lon);
  expect_rejected(f, "non_finite");
  f = fix_at(lat, lon);
  f.status.status = m::navsat::kStatusNoFix;
  expect_rejected(f, "out_of_range");
  f.status.status = m::navsat::kStatusUnknown;
  expect_rejected(f, "out_of_range");
  f.status.status = 7;
  expect_rejected(f, "malformed");
  f = fix_at(lat, lon);
  f.status.service = m::navsat::kServiceUnknown;
  expect_rejected(f, "out_of_range");
  f = fix_at(lat, lon);
  dds::set_frame_id(f.header, "base_link");
  expect_rejected(f, "malformed");
  f = fix_at(lat, lon);
  f.position_covariance[4] = -1.0;  // a negative variance
  expect_rejected(f, "malformed");
  f = fix_at(lat, lon);
  f.position_covariance[1] = 0.0001;  // off-diagonal in a DIAGONAL_KNOWN covariance
  expect_rejected(f, "malformed");
  f = fix_at(lat, lon);
  f.position_covariance_type = m::navsat::kCovarianceKnown;
  f.position_covariance[1] = 0.0001;  // not symmetric
  expect_rejected(f, "malformed");
  f = fix_at(lat, lon);
  f.position_covariance[2] = kNaN;
  expect_rejected(f, "non_finite");
  f = fix_at(lat, lon);
  f.position_covariance[0] = f.position_covariance[4] = 1.0;  // 1 m: above max_horizontal_std
  expect_rejected(f, "out_of_range");
  f = fix_at(lat, lon);
  f.position_covariance_type = m::navsat::kCovarianceUnknown;  // cannot pass the std gate
  expect_rejected(f, "out_of_range");
  f = fix_at(kLat + 1.0, kLon);  // 111 km from the datum
  expect_rejected(f, "out_of_range");
  f = fix_at(lat, lon);
  f.position_covariance_type = 9;
  expect_rejected(f, "malformed");
  // A zero-initialised message: status 0 (STATUS_FIX) but service 0 and an all-zero stamp.
  m::NavSatFix zero{};
  dds::set_frame_id(zero.header, "gps_link");
  expect_rejected(zero, "malformed");
  EXPECT_EQ(metric(b.block(), "dds.fix.accepted"), 1);

  // A valid fix followed, in the same tick, by invalid ones: the valid one is taken.
  const double lat2 = kLat - 1e-4;
  std::initializer_list<m::NavSatFix> burst = {fix_at(lat2, lon), fix_at(kNaN, lon), zero, fix_at(kNaN, kNaN)};
  ASSERT_TRUE(deliver(w, burst, b, [&] { return metric(b.block(), "dds.fix.accepted") == 2; }, t));
  EXPECT_NEAR(b.output("position")[0], frame.local({lat2, lon, kH + 1.0}).x(), 1e-9);
}

TEST(Ros2NavSatFixReader, ParametersAreChecked) {
  EXPECT_THROW(BlockHarness("dds.navsatfix_reader", "{datum: [91, 0, 0]}", tick()), GraphError);
  EXPECT_THROW(BlockHarness("dds.navsatfix_reader", "{min_status: rtk}", tick()), GraphError);
  EXPECT_THROW(BlockHarness("dds.navsatfix_reader", "{max_horizontal_std: -1}", tick()), GraphError);
}

// ---- Imu ------------------------------------------------------------------------------------------------------

m::Imu imu_with_yaw(double yaw_enu) {
  m::Imu i{};
  i.header.stamp = now_stamp();
  dds::set_frame_id(i.header, "imu_link");
  i.orientation.z = std::sin(yaw_enu / 2);
  i.orientation.w = std::cos(yaw_enu / 2);
  i.orientation_covariance[0] = i.orientation_covariance[4] = i.orientation_covariance[8] = 1e-4;
  i.angular_velocity.z = 0.3;
  i.angular_velocity_covariance[0] = -1.0;  // not provided
  i.linear_acceleration.z = 9.81;
  return i;
}

TEST(Ros2ImuReader, ReadsTheHeadingAndRejectsHostileSamples) {
  // Rows to the north-east (bearing 45): theta_rows = 45 deg; mounting yaw 0.1 rad.
  BlockHarness b("dds.imu_reader",
                 params(226, "row_bearing: 45, mounting_yaw: 0.1, frame_id: imu_link, deadline: 1.0"), tick());
  b.initialize();
  Writer<m::Imu> w(*participant(226), "imu/data", dds::QosProfile::sensor_data());
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  // yaw_enu = 3.0 rad: heading = wrap(3.0 - pi/4 - 0.1).
  ASSERT_TRUE(deliver(w, {imu_with_yaw(3.0)}, b, [&] { return b.output("valid")[0] == 1.0; }, t));
  EXPECT_NEAR(b.output("yaw_enu")[0], 3.0, 1e-12);
  EXPECT_NEAR(b.output("heading")[0], 3.0 - kPi / 4 - 0.1, 1e-12);
  EXPECT_NEAR(b.output("yaw_rate")[0], 0.3, 1e-12);
  // Across +-pi the heading wraps: yaw_enu = -3.0 + pi/4 + 0.1 - 0.2 reads -3.2 wrapped to 2pi - 3.2.
  ASSERT_TRUE(deliver(w, {imu_with_yaw(-3.0 + kPi / 4 + 0.1 - 0.2)}, b,
                      [&] { return metric(b.block(), "dds.imu/data.accepted") == 2; }, t));
  EXPECT_NEAR(b.output("heading")[0], 2 * kPi - 3.2, 1e-9);
  const double held = b.output("heading")[0];

  double rejected = 0;
  auto expect_rejected = [&](const m::Imu& bad, const char* kind) {
    const double before = metric(b.block(), std::string("dds.imu/data.rejected_") + kind);
    rejected += 1;
    ASSERT_TRUE(deliver(w, {bad}, b, [&] { return b.output("rejected")[0] == rejected; }, t)) << kind;
    EXPECT_EQ(metric(b.block(), std::string("dds.imu/data.rejected_") + kind), before + 1) << kind;
    EXPECT_EQ(b.output("heading")[0], held);
  };
  m::Imu i = imu_with_yaw(1.0);
  i.orientation.x = kNaN;
  expect_rejected(i, "non_finite");
  i = imu_with_yaw(1.0);
  i.linear_acceleration.y = std::numeric_limits<double>::infinity();
  expect_rejected(i, "non_finite");
  i = imu_with_yaw(1.0);
  i.orientation_covariance[0] = -1.0;  // no orientation estimate
  expect_rejected(i, "malformed");
  i = imu_with_yaw(1.0);
  i.orientation_covariance[1] = 5.0;  // not symmetric, and |c01| > sqrt(c00 c11)
  i.orientation_covariance[3] = 5.0;
  expect_rejected(i, "malformed");
  i = imu_with_yaw(1.0);
  i.orientation = m::Quaternion{};
  expect_rejected(i, "malformed");
  i = imu_with_yaw(1.0);
  i.orientation.w *= 2.0;
  expect_rejected(i, "out_of_range");
  i = imu_with_yaw(1.0);
  dds::set_frame_id(i.header, "base_link");
  expect_rejected(i, "malformed");
  i = imu_with_yaw(1.0);
  i.header.stamp.nanosec = 1500000000u;
  expect_rejected(i, "malformed");
}

// ---- Odometry -------------------------------------------------------------------------------------------------

m::Odometry odom_at(double x, double y, double psi) {
  m::Odometry o{};
  o.header.stamp = now_stamp();
  dds::set_frame_id(o.header, "map");
  std::strcpy(o.child_frame_id, "base_link");
  o.pose.pose.position.x = x;
  o.pose.pose.position.y = y;
  o.pose.pose.orientation.z = std::sin(psi / 2);
  o.pose.pose.orientation.w = std::cos(psi / 2);
  for (int k = 0; k < 6; ++k) o.pose.covariance[7 * k] = o.twist.covariance[7 * k] = 0.01;
  o.twist.twist.linear.x = 0.8;
  o.twist.twist.angular.z = -0.2;
  return o;
}

TEST(Ros2OdometryReader, ReadsThePoseThroughTheFramePoseAndRejectsHostileSamples) {
  // The map frame sits at (10, 5) in the orchard frame, rotated by pi/2.
  BlockHarness b("dds.odometry_reader",
                 params(227, "frame_id: map, child_frame_id: base_link, frame_pose: [10, 5, 1.5707963267948966], "
                             "deadline: 1.0"),
                 tick());
  b.initialize();
  Writer<m::Odometry> w(*participant(227), "odometry/filtered");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  ASSERT_TRUE(deliver(w, {odom_at(2, 1, 0.5)}, b, [&] { return b.output("valid")[0] == 1.0; }, t));
  EXPECT_NEAR(b.output("pose")[0], 10 - 1, 1e-12);
  EXPECT_NEAR(b.output("pose")[1], 5 + 2, 1e-12);
  EXPECT_NEAR(b.output("pose")[2], 0.5 + kPi / 2, 1e-12);
  EXPECT_EQ(b.output("position"), b.output("pose").head<2>());
  EXPECT_EQ(b.output("heading")[0], b.output("pose")[2]);
  EXPECT_NEAR(b.output("twist")[0], 0.8, 1e-12);
  const Eigen::VectorXd held = b.output("pose");

  double rejected = 0;
  auto expect_rejected = [&](const m::Odometry& bad, const char* kind) {
    const double before = metric(b.block(), std::string("dds.odometry/filtered.rejected_") + kind);
    rejected += 1;
    ASSERT_TRUE(deliver(w, {bad}, b, [&] { return b.output("rejected")[0] == rejected; }, t)) << kind;
    EXPECT_EQ(metric(b.block(), std::string("dds.odometry/filtered.rejected_") + kind), before + 1) << kind;
    EXPECT_EQ(b.output("pose"), held);
  };
  m::Odometry o = odom_at(kNaN, 1, 0);
  expect_rejected(o, "non_finite");
  o = odom_at(2, 1, 0);
  o.twist.twist.angular.z = kNaN;
  expect_rejected(o, "non_finite");
  o = odom_at(2, 1, 0);
  std::strcpy(o.child_frame_id, "someone_else");
  expect_rejected(o, "malformed");
  o = odom_at(2, 1, 0);
  dds::set_frame_id(o.header, "odom");
  expect_rejected(o, "malformed");
  o = odom_at(2, 1, 0);
  o.pose.covariance[1] = 0.5;  // asymmetric and larger than sqrt(c00 c11)
  expect_rejected(o, "malformed");
  o = odom_at(2, 1, 0);
  o.twist.covariance[35] = -0.01;
  expect_rejected(o, "malformed");
  o = odom_at(2e4, 1, 0);
  expect_rejected(o, "out_of_range");
}

// ---- TF -------------------------------------------------------------------------------------------------------

m::TransformStamped transform(const char* parent, const char* child, double x, double y, double psi) {
  m::TransformStamped t{};
  t.header.stamp = now_stamp();
  dds::set_frame_id(t.header, parent);
  std::strcpy(t.child_frame_id, child);
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.rotation.z = std::sin(psi / 2);
  t.transform.rotation.w = std::cos(psi / 2);
  return t;
}
dds::Sample<m::TFMessage> tf_message(std::initializer_list<m::TransformStamped> ts) {
  dds::Sample<m::TFMessage> s;
  dds::seq_resize(s->transforms, static_cast<std::uint32_t>(ts.size()));
  std::uint32_t i = 0;
  for (const auto& t : ts) s->transforms._buffer[i++] = t;
  return s;
}

TEST(Ros2TfReader, SelectsTheFramePairAcrossPublishersAndRejectsHostileTransforms) {
  BlockHarness b("dds.tf_reader",
                 params(228, "parent_frame: map, child_frame: base_link, max_transforms: 4, deadline: 1.0"), tick());
  b.initialize();
  Writer<m::TFMessage> w(*participant(228), "tf");
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  double t = 0;
  // Two publishers in one tick: ours (with a leading '/', as ROS 1 bridges send) and another node's frames after
  // it. The newest-only reader would see only the second.
  auto ours = tf_message({transform("odom", "base_link", 9, 9, 0), transform("/map", "base_link", 3, 4, 0.25)});
  auto other = tf_message({transform("base_link", "laser", 0.2, 0, 0)});
  w.write(ours);
  w.write(other);
  ASSERT_TRUE(eventually([&] {
    b.step(t);
    t += 0.01;
    return b.output("valid")[0] == 1.0;
  }, 2000ms));
  EXPECT_NEAR(b.output("pose")[0], 3, 1e-12);
  EXPECT_NEAR(b.output("pose")[1], 4, 1e-12);
  EXPECT_NEAR(b.output("pose")[2], 0.25, 1e-12);
  EXPECT_EQ(b.output("rejected")[0], 0.0) << "other frame pairs are not rejections";

  auto expect_rejected = [&](const dds::Sample<m::TFMessage>& bad, double count, const char* kind) {
    w.write(bad);
    ASSERT_TRUE(eventually([&] {
      b.step(t);
      t += 0.01;
      return b.output("rejected")[0] == count;
    }, 2000ms)) << kind;
    EXPECT_NEAR(b.output("pose")[0], 3, 1e-12) << "held";
  };
  expect_rejected(tf_message({transform("map", "base_link", kNaN, 0, 0)}), 1, "non_finite");
  auto bad_q = tf_message({transform("map", "base_link", 1, 1, 0)});
  bad_q->transforms._buffer[0].transform.rotation.w = 0.1;
  expect_rejected(bad_q, 2, "out_of_range");
  auto many = tf_message({transform("a", "b", 0, 0, 0), transform("c", "d", 0, 0, 0), transform("e", "f", 0, 0, 0),
                          transform("g", "h", 0, 0, 0), transform("map", "base_link", 1, 1, 0)});
  expect_rejected(many, 3, "malformed (more than max_transforms)");
  EXPECT_EQ(metric(b.block(), "dds.tf.rejected_non_finite"), 1);
  EXPECT_EQ(metric(b.block(), "dds.tf.rejected_out_of_range"), 1);
  EXPECT_EQ(metric(b.block(), "dds.tf.rejected_malformed"), 1);
  EXPECT_THROW(BlockHarness("dds.tf_reader", "{parent_frame: map, child_frame: /map}", tick()), GraphError);
}

// ---- /clock ---------------------------------------------------------------------------------------------------

TEST(Ros2ClockReader, SamplesFromABagAreJudgedAgainstTheBagsClock) {
  constexpr std::int64_t kBag = 1600000000LL * 1000000000LL;  // a bag recorded in 2020
  BlockHarness imu("dds.imu_reader", params(229, "max_delay: 0.5, deadline: 10"), tick());
  imu.initialize();
  Writer<m::Imu> w(*participant(229), "imu/data", dds::QosProfile::sensor_data());
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  auto bag_imu = [&](std::int64_t stamp_ns) {
    m::Imu i = imu_with_yaw(0.5);
    i.header.stamp = dds::to_ros_time(stamp_ns);
    return i;
  };
  double t = 0;
  // Without /clock the bag's samples are years old: late.
  ASSERT_TRUE(deliver(w, {bag_imu(kBag)}, imu, [&] { return imu.output("rejected")[0] == 1; }, t));
  EXPECT_EQ(metric(imu.block(), "dds.imu/data.rejected_late"), 1);

  {
    BlockHarness clock("dds.clock_reader", params(229), tick());
    clock.initialize();
    EXPECT_TRUE(dds::ros2::sim_time_active());
    EXPECT_EQ(dds::blocks::ros_now_ns(), 0) << "ROS time before the first clock sample";
    // Before the first clock sample every stamped sample is late (fail safe).
    ASSERT_TRUE(deliver(w, {bag_imu(kBag)}, imu, [&] { return imu.output("rejected")[0] == 2; }, t));
    Writer<m::Clock> cw(*participant(229), "clock", dds::QosProfile::sensor_data());
    ASSERT_TRUE(cw.wait_for_readers(1, 2000ms));
    m::Clock c{};
    c.clock = dds::to_ros_time(kBag + 200000000);  // the bag's clock: 0.2 s after the sample's stamp
    ASSERT_TRUE(deliver(cw, {c}, clock, [&] { return clock.output("valid")[0] == 1.0; }, t));
    EXPECT_NEAR(clock.output("time")[0], 1e-9 * static_cast<double>(kBag + 200000000), 1e-6);
    EXPECT_EQ(dds::blocks::ros_now_ns(), kBag + 200000000) << "writers stamp with the bag's time";
    ASSERT_TRUE(deliver(w, {bag_imu(kBag)}, imu, [&] { return imu.output("valid")[0] == 1.0; }, t));
    EXPECT_EQ(metric(imu.block(), "dds.imu/data.accepted"), 1);
    // A sample 2 s older than the bag's clock is late against it.
    ASSERT_TRUE(deliver(w, {bag_imu(kBag - 1800000000)}, imu, [&] { return imu.output("rejected")[0] == 3; }, t));
    EXPECT_EQ(metric(imu.block(), "dds.imu/data.rejected_late"), 3);
    // A malformed clock is rejected and does not move the time; a bag played again jumps back and is counted.
    c.clock.nanosec = 2000000000u;
    ASSERT_TRUE(deliver(cw, {c}, clock, [&] { return clock.output("rejected")[0] == 1; }, t));
    EXPECT_EQ(dds::blocks::ros_now_ns(), kBag + 200000000);
    c.clock = dds::to_ros_time(kBag);
    ASSERT_TRUE(deliver(cw, {c}, clock, [&] { return dds::blocks::ros_now_ns() == kBag; }, t));
    EXPECT_EQ(metric(clock.block(), "dds.clock.backward_jumps"), 1);
    clock.block().terminate();
  }
  EXPECT_FALSE(dds::ros2::sim_time_active());
  constexpr std::int64_t kYear = 365LL * 86400 * 1000000000LL;
  EXPECT_GT(dds::blocks::ros_now_ns(), kBag + kYear) << "wall clock again (after 2021) once the clock reader ends";
}

// ---- ros_discovery_info ---------------------------------------------------------------------------------------

TEST(Ros2Node, AnnouncesTheProcesssRosEndpointsOnceAtTheFirstTick) {
  BlockHarness fix("dds.navsatfix_reader", params(224), tick());
  BlockHarness node("dds.ros2_node", "{" + block_dds_params(224, kTag) + ", node_name: robot, namespace: /a200}",
                    tick());
  fix.initialize();
  node.initialize();
  // A ROS 2 tool on the same domain (here: the same participant) reads the announcement.
  const dds_entity_t p = participant(224)->handle();
  const dds_entity_t topic = dds_create_topic(p, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                              "ros_discovery_info", nullptr, nullptr);
  ASSERT_GT(topic, 0);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t reader = dds_create_reader(p, topic, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(reader, 0);
  node.step(0.0);
  EXPECT_EQ(node.output("readers")[0], 1.0) << "the fix reader";
  EXPECT_EQ(node.output("writers")[0], 0.0);
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_TRUE(eventually([&] { return dds_take(reader, samples, &info, 1, 1) == 1; }, 2000ms));
  const auto* got = static_cast<const m::ParticipantEntitiesInfo*>(samples[0]);
  ASSERT_EQ(got->node_entities_info_seq._length, 1u);
  EXPECT_STREQ(got->node_entities_info_seq._buffer[0].node_name, "robot");
  EXPECT_STREQ(got->node_entities_info_seq._buffer[0].node_namespace, "/a200");
  EXPECT_EQ(got->node_entities_info_seq._buffer[0].reader_gid_seq._length, 1u);
  dds_return_loan(reader, samples, 1);
  node.step(0.01);
  EXPECT_NE(dds_take(reader, samples, &info, 1, 1), 1) << "announced once";
  EXPECT_EQ(metric(node.block(), "dds.ros_discovery_info.announced"), 1);
  EXPECT_EQ(metric(node.block(), "dds.ros_discovery_info.failures"), 0);
  dds_delete(reader);
  dds_delete(topic);
  EXPECT_THROW(BlockHarness("dds.ros2_node", "{node_name: 'bad-name'}", tick()), GraphError);
  EXPECT_THROW(BlockHarness("dds.ros2_node", "{namespace: 'no_slash'}", tick()), GraphError);
}

}  // namespace
