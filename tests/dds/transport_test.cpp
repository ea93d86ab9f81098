// In-process tests of the transport: two participants of one process on one loopback domain.
#include <dds/ddsc/dds_opcodes.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>

#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

// "geometry_msgs/msg/Twist" -> "geometry_msgs::msg::dds_::Twist_"
std::string ros_to_dds_type(const std::string& ros) {
  const size_t a = ros.find('/'), b = ros.rfind('/');
  return ros.substr(0, a) + "::msg::dds_::" + ros.substr(b + 1) + "_";
}

// ---- round trip of every type ----------------------------------------------------------------------------------

template <class T>
class DdsRoundTrip : public ::testing::Test {};
template <class Tuple>
struct ToTestTypes;
template <class... T>
struct ToTestTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};
using TestTypes = ToTestTypes<AllTypes>::type;
TYPED_TEST_SUITE(DdsRoundTrip, TestTypes);

template <class T, class Tuple, size_t I = 0>
constexpr uint32_t type_index() {
  if constexpr (std::is_same_v<T, std::tuple_element_t<I, Tuple>>)
    return I;
  else
    return type_index<T, Tuple, I + 1>();
}

TYPED_TEST(DdsRoundTrip, BetweenTwoParticipantsOfOneProcess) {
  using T = TypeParam;
  TestDomain d(160 + type_index<T, AllTypes>());  // 160..180
  Participant a(d.domain), b(d.domain);
  Writer<T> w(Topic<T>(a, test_topic<T>("")));
  Reader<T> r(Topic<T>(b, test_topic<T>("")));
  ASSERT_TRUE(w.wait_for_readers(1, 5000ms));
  for (int seed = 1; seed <= 3; ++seed) {
    Sample<T> sent;
    fill(*sent, seed);
    ASSERT_TRUE(w.write(sent));
    Sample<T> got;
    TakeInfo info;
    ASSERT_TRUE(eventually([&] { return r.take_latest(got, info); })) << "seed " << seed;
    EXPECT_TRUE(*got == *sent) << "seed " << seed;
    EXPECT_EQ(info.taken, 1u);
    EXPECT_GT(info.source_timestamp, 0);
  }
  EXPECT_EQ(r.stats().samples, 3u);
  EXPECT_EQ(w.stats().written, 3u);
}

// ---- ROS 2 names and wire format -------------------------------------------------------------------------------

TEST(DdsNames, TopicAndTypeNamesAreRos2s) {
  TestDomain d(181);
  Participant p(d.domain);
  Topic<m::Twist> cmd_vel(p, "cmd_vel");
  EXPECT_EQ(cmd_vel.name(), "rt/cmd_vel");
  EXPECT_EQ(detail::entity_name(cmd_vel.handle()), "rt/cmd_vel");
  EXPECT_EQ(cmd_vel.type_name(), "geometry_msgs::msg::dds_::Twist_");
  Topic<m::Joy> joy(p, "/joy");
  EXPECT_EQ(joy.name(), "rt/joy");
  EXPECT_EQ(joy.type_name(), "sensor_msgs::msg::dds_::Joy_");
  EXPECT_EQ(Topic<m::PoseStamped>(p, "pose").type_name(), "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(Topic<m::TwistStamped>(p, "cmd_vel_stamped").type_name(), "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_EQ(Topic<m::Imu>(p, "imu").type_name(), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(Topic<m::Header>(p, "header").type_name(), "std_msgs::msg::dds_::Header_");
  EXPECT_EQ(Topic<m::ObstacleArray>(p, "obstacles").type_name(), "trellis_msgs::msg::dds_::ObstacleArray_");
  EXPECT_EQ(Topic<m::Twist>::raw(p, "plain").name(), "plain");
  // Every type: "<pkg>::msg::dds_::<Name>_", keyless, final (no DHEADER/parameter-list opcodes).
  for_each_type<AllTypes>([](auto* tag, size_t) {
    using T = std::remove_pointer_t<decltype(tag)>;
    const dds_topic_descriptor_t& desc = MessageTraits<T>::descriptor();
    EXPECT_EQ(std::string(dds_type_name<T>()), ros_to_dds_type(MessageTraits<T>::ros_type));
    EXPECT_EQ(desc.m_nkeys, 0u) << desc.m_typename;
    EXPECT_EQ(desc.m_size, sizeof(T)) << desc.m_typename;
    for (uint32_t i = 0; i < desc.m_nops; ++i) {
      const uint32_t op = desc.m_ops[i] & DDS_OP_MASK;
      EXPECT_NE(op, static_cast<uint32_t>(DDS_OP_DLC)) << desc.m_typename << " is not final";
      EXPECT_NE(op, static_cast<uint32_t>(DDS_OP_PLC)) << desc.m_typename << " is not final";
    }
  });
}

// The serialized bytes as a reader receives them (4-byte encapsulation header + CDR body).
template <class T>
std::vector<unsigned char> wire_bytes(const Participant& a, const Participant& b, const T& sample,
                                      const std::string& topic) {
  Writer<T> w(Topic<T>(a, topic));
  Reader<T> r(Topic<T>(b, topic));
  EXPECT_TRUE(w.wait_for_readers(1, 5000ms));
  EXPECT_TRUE(w.write(sample));
  ddsi_serdata* sd[1] = {nullptr};
  dds_sample_info_t si[1];
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(eventually([&] { return dds_takecdr(r.handle(), sd, 1, si, DDS_ANY_STATE) == 1; }));
  if (sd[0]) {
    bytes.resize(ddsi_serdata_size(sd[0]));
    ddsi_serdata_to_ser(sd[0], 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd[0]);
  }
  return bytes;
}

struct Bytes {
  std::vector<unsigned char> v;
  Bytes& u32(uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<unsigned char>(x >> (8 * i)));
    return *this;
  }
  Bytes& i32(int32_t x) { return u32(static_cast<uint32_t>(x)); }
  Bytes& f32(float x) {
    uint32_t u;
    std::memcpy(&u, &x, 4);
    return u32(u);
  }
  Bytes& f64(double x) {
    uint64_t u;
    std::memcpy(&u, &x, 8);
    u32(static_cast<uint32_t>(u));
    return u32(static_cast<uint32_t>(u >> 32));
  }
  Bytes& str(const char* s) {  // CDR string: length with NUL, bytes, NUL
    const uint32_t n = static_cast<uint32_t>(std::strlen(s)) + 1;
    u32(n);
    v.insert(v.end(), s, s + n);
    return *this;
  }
  Bytes& align(size_t a) {  // relative to the CDR body (after the 4-byte encapsulation header)
    while ((v.size() - 4) % a) v.push_back(0);
    return *this;
  }
};

// Plain CDR little-endian (encapsulation 0x0001, options 0), ROS 2's layout of each field: byte for byte what a
// ROS 2 node on rmw_cyclonedds or rmw_fastrtps sends for these messages.
TEST(DdsWire, PlainCdrAsRos2) {
  TestDomain d(182);
  Participant a(d.domain), b(d.domain);

  m::Twist twist{};
  twist.linear.x = 0.5;
  twist.angular.z = -0.25;
  Bytes t;
  t.v = {0x00, 0x01, 0x00, 0x00};
  t.f64(0.5).f64(0).f64(0).f64(0).f64(0).f64(-0.25);
  EXPECT_EQ(wire_bytes(a, b, twist, "trellis_test/wire/twist"), t.v);

  m::PoseStamped pose{};
  pose.header.stamp.sec = 1;
  pose.header.stamp.nanosec = 2;
  set_frame_id(pose.header, "map");
  pose.pose.position.x = 3;
  pose.pose.orientation.w = 1;
  Bytes p;
  p.v = {0x00, 0x01, 0x00, 0x00};
  p.i32(1).u32(2).str("map").align(8).f64(3).f64(0).f64(0).f64(0).f64(0).f64(0).f64(1);
  EXPECT_EQ(wire_bytes(a, b, pose, "trellis_test/wire/pose"), p.v);

  Sample<m::Joy> joy;
  joy->header.stamp.sec = 3;
  joy->header.stamp.nanosec = 4;
  set_frame_id(joy->header, "j");
  seq_resize(joy->axes, 2);
  joy->axes._buffer[0] = 0.5f;
  joy->axes._buffer[1] = -1.0f;
  seq_resize(joy->buttons, 3);
  joy->buttons._buffer[1] = 1;
  Bytes j;
  j.v = {0x00, 0x01, 0x00, 0x00};
  j.i32(3).u32(4).str("j").align(4).u32(2).f32(0.5f).f32(-1.0f).u32(3).i32(0).i32(1).i32(0);
  EXPECT_EQ(wire_bytes(a, b, *joy, "trellis_test/wire/joy"), j.v);
}

// ---- reader semantics ------------------------------------------------------------------------------------------

// How many samples the reader holds (a loaned read: leaves them in place).
uint32_t available(dds_entity_t reader) {
  void* buf[32] = {nullptr};
  dds_sample_info_t si[32];
  const dds_return_t n = dds_read(reader, buf, si, 32, 32);
  if (n > 0) dds_return_loan(reader, buf, n);
  return n > 0 ? static_cast<uint32_t>(n) : 0;
}

TEST(DdsReader, TakeLatestReturnsTheNewestOfABurst) {
  TestDomain d(183);
  Participant a(d.domain), b(d.domain);
  Writer<m::Twist> w(Topic<m::Twist>(a, "trellis_test/burst"));
  Reader<m::Twist> r(Topic<m::Twist>(b, "trellis_test/burst"));
  ASSERT_TRUE(w.wait_for_readers(1, 5000ms));
  m::Twist t{};
  for (int k = 1; k <= 5; ++k) {
    t.linear.x = k;
    ASSERT_TRUE(w.write(t));
  }
  ASSERT_TRUE(eventually([&] { return available(r.handle()) == 5; }));
  m::Twist got{};
  TakeInfo info;
  ASSERT_TRUE(r.take_latest(got, info));
  EXPECT_EQ(got.linear.x, 5.0);
  EXPECT_EQ(info.taken, 5u);
  EXPECT_EQ(info.superseded, 4u);
  EXPECT_FALSE(r.take_latest(got));  // all taken
  EXPECT_EQ(got.linear.x, 5.0);      // untouched

  // A burst longer than the reader's keep-last depth (10): the newest still wins.
  for (int k = 1; k <= 25; ++k) {
    t.linear.x = 100 + k;
    ASSERT_TRUE(w.write(t));
  }
  ASSERT_TRUE(eventually([&] { return available(r.handle()) == 10; }));
  ASSERT_TRUE(r.take_latest(got, info));
  EXPECT_EQ(got.linear.x, 125.0);
  EXPECT_EQ(info.taken, 10u);
  EXPECT_EQ(r.stats().delivered, 2u);
}

TEST(DdsReader, BurstOfSequencesKeepsTheNewest) {
  TestDomain d(184);
  Participant a(d.domain), b(d.domain);
  Writer<m::Joy> w(Topic<m::Joy>(a, "trellis_test/joy_burst"), QosProfile::sensor_data());
  Reader<m::Joy> r(Topic<m::Joy>(b, "trellis_test/joy_burst"), QosProfile::sensor_data());
  ASSERT_TRUE(w.wait_for_readers(1, 5000ms));
  Sample<m::Joy> s;
  for (int k = 0; k < 4; ++k) {
    fill(*s, k);
    ASSERT_TRUE(w.write(s));
  }
  ASSERT_TRUE(eventually([&] { return available(r.handle()) == 4; }));
  Sample<m::Joy> got;
  ASSERT_TRUE(r.take_latest(got));
  EXPECT_TRUE(*got == *s);
  Sample<m::Joy> copy = got;  // deep copy
  EXPECT_TRUE(*copy == *s);
  EXPECT_NE(copy->axes._buffer, got->axes._buffer);
}

// Durations of a loop of calls: the median shows the cost, the worst case shows any waiting (on this shared
// machine a single call can also be preempted for a few tens of milliseconds, hence the loose bound on the worst).
struct CallTimes {
  std::vector<std::chrono::nanoseconds> d;
  std::chrono::nanoseconds median() {
    std::sort(d.begin(), d.end());
    return d[d.size() / 2];
  }
  std::chrono::nanoseconds worst() { return *std::max_element(d.begin(), d.end()); }
};
double us(std::chrono::nanoseconds t) { return std::chrono::duration<double, std::micro>(t).count(); }

TEST(DdsReader, NothingAvailableReturnsFalseImmediately) {
  TestDomain d(185);
  Participant p(d.domain);
  Reader<m::Twist> r(p, "trellis_test/empty");
  Writer<m::Twist> w(p, "trellis_test/empty");  // matched, silent
  ASSERT_TRUE(r.wait_for_writers(1, 5000ms));
  m::Twist t{};
  t.linear.x = 42;
  CallTimes times;
  for (int i = 0; i < 1000; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(r.take_latest(t));
    times.d.push_back(std::chrono::steady_clock::now() - t0);
  }
  EXPECT_EQ(t.linear.x, 42.0);
  EXPECT_FALSE(r.last_received().has_value());
  // dds_take has no timeout at all: a call costs about a microsecond.
  EXPECT_LT(times.median(), 100us) << "median " << us(times.median()) << " us";
  EXPECT_LT(times.worst(), 250ms) << "worst " << us(times.worst()) << " us";
}

TEST(DdsReader, LifecycleSamplesAreSkipped) {
  TestDomain d(186);
  Participant a(d.domain), b(d.domain);
  Reader<m::Twist> r(Topic<m::Twist>(b, "trellis_test/lifecycle"));
  m::Twist got{};
  {
    Writer<m::Twist> w(Topic<m::Twist>(a, "trellis_test/lifecycle"));
    ASSERT_TRUE(w.wait_for_readers(1, 5000ms));
    m::Twist t{};
    t.linear.x = 7;
    ASSERT_TRUE(w.write(t));
    ASSERT_TRUE(eventually([&] { return r.take_latest(got); }));
    EXPECT_EQ(got.linear.x, 7.0);
  }  // the writer leaves: the reader gets a sample without data (disposed / no writers)
  ASSERT_TRUE(eventually([&] { return r.matched_writers() == 0; }));
  TakeInfo info;
  EXPECT_TRUE(eventually([&] {
    const bool g = r.take_latest(got, info);
    EXPECT_FALSE(g);
    return info.invalid > 0;
  }));
  EXPECT_GE(r.stats().invalid, 1u);
  EXPECT_EQ(got.linear.x, 7.0);
}

TEST(DdsReader, ReceptionTimeIsMonotonicAndRecent) {
  TestDomain d(187);
  Participant a(d.domain), b(d.domain);
  Writer<m::Twist> w(Topic<m::Twist>(a, "trellis_test/stamp"));
  Reader<m::Twist> r(Topic<m::Twist>(b, "trellis_test/stamp"));
  ASSERT_TRUE(w.wait_for_readers(1, 5000ms));
  const auto before = MonotonicClock::now();
  ASSERT_TRUE(w.write(m::Twist{}));
  m::Twist got{};
  TakeInfo info;
  ASSERT_TRUE(eventually([&] { return r.take_latest(got, info); }));
  const auto after = MonotonicClock::now();
  EXPECT_GE(info.received, before);
  EXPECT_LE(info.received, after);
  ASSERT_TRUE(r.last_received().has_value());
  EXPECT_EQ(*r.last_received(), info.received);
  // An explicit source timestamp travels with the sample.
  ASSERT_TRUE(w.write(m::Twist{}, 1700000000123456789));
  ASSERT_TRUE(eventually([&] { return r.take_latest(got, info); }));
  EXPECT_EQ(info.source_timestamp, 1700000000123456789);
}

// ---- writer semantics ------------------------------------------------------------------------------------------

TEST(DdsWriter, ReliableWriterWithoutReaderNeverBlocks) {
  TestDomain d(188);
  Participant p(d.domain);
  // A long max_blocking_time, so that blocking, if it happened, could not hide in scheduling noise.
  Writer<m::Twist> w(p, "trellis_test/nobody", QosProfile::ros_default().with_max_blocking_time(2s));
  EXPECT_EQ(w.matched_readers(), 0u);
  m::Twist t{};
  CallTimes times;
  for (int i = 0; i < 10000; ++i) {
    t.linear.x = i;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(w.write(t));
    times.d.push_back(std::chrono::steady_clock::now() - t0);
  }
  EXPECT_EQ(w.stats().written, 10000u);
  EXPECT_EQ(w.stats().failed, 0u);
  EXPECT_LT(times.median(), 1ms) << "median " << us(times.median()) << " us";
  EXPECT_LT(times.worst(), 500ms) << "worst " << us(times.worst()) << " us";
}

TEST(DdsWriter, SequenceLongerThanItsBoundIsRefused) {
  TestDomain d(189);
  Participant p(d.domain);
  Writer<m::ObstacleArray> w(p, "trellis_test/too_many");
  Sample<m::ObstacleArray> s;
  seq_resize(s->obstacles, m::kMaxObstacles);
  EXPECT_TRUE(w.write(s));
  seq_resize(s->obstacles, m::kMaxObstacles + 1);
  EXPECT_FALSE(w.write(s));
  EXPECT_EQ(w.stats().failed, 1u);
  EXPECT_LT(w.stats().last_error, 0);
}

TEST(DdsQos, BestEffortWriterDoesNotServeReliableReader) {
  TestDomain d(190);
  Participant a(d.domain), b(d.domain);
  Writer<m::Twist> be(Topic<m::Twist>(a, "trellis_test/qos"), QosProfile::sensor_data());
  Reader<m::Twist> reliable(Topic<m::Twist>(b, "trellis_test/qos"), QosProfile::ros_default());
  Reader<m::Twist> best_effort(Topic<m::Twist>(b, "trellis_test/qos"), QosProfile::sensor_data());
  ASSERT_TRUE(best_effort.wait_for_writers(1, 5000ms));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(reliable.matched_writers(), 0u);
  EXPECT_EQ(be.matched_readers(), 1u);
}

}  // namespace
}  // namespace trellis::dds::test
