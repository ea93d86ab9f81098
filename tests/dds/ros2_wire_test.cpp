// The ROS 2 messages added for interoperability (sensor_msgs/NavSatFix with its status, tf2_msgs/TFMessage,
// rosgraph_msgs/Clock, rmw_dds_common/ParticipantEntitiesInfo) on the wire: the bytes Cyclone serialises from our
// idlc types against XCDR1 computed by hand from the ROS 2 definitions (little endian, 8-byte alignment of
// doubles, uint32 string lengths with the NUL), and the ros_discovery_info announcement read back by a plain
// Cyclone reader whose type has no XTypes information (as rmw_cyclonedds's), matched by the ROS type name alone.
// No ROS 2 install is needed or used. Loopback only, domain ids 220..224.

#include <gtest/gtest.h>
#include <unistd.h>

#include <dds/ddsi/ddsi_serdata.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/dds/dds.h"
#include "io/dds/ros2/discovery_info.h"
#include "ros2_graph_like.h"
#include "test_support.h"

namespace {

using namespace trellis::dds;
using namespace trellis::dds::test;

const unsigned kAlarm = ::alarm(60);

// XCDR1, little endian, offsets from the start of the payload (after the 4-byte encapsulation header).
struct Cdr {
  std::vector<std::uint8_t> b;
  void align(std::size_t n) {
    while (b.size() % n) b.push_back(0);
  }
  template <class V>
  void put(V v) {
    align(sizeof(V));
    std::uint8_t raw[sizeof(V)];
    std::memcpy(raw, &v, sizeof(V));  // the test host is little endian (x86-64, aarch64)
    b.insert(b.end(), raw, raw + sizeof(V));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void bytes(const std::uint8_t* p, std::size_t n) { b.insert(b.end(), p, p + n); }
};

// What Cyclone puts on the wire for `sample`: written on `topic`, taken as serialised data by a local reader.
template <class T>
std::vector<std::uint8_t> wire_bytes(const Participant& p, const std::string& topic, const T& sample) {
  Topic<T> t(p, topic);
  Reader<T> r(t);
  Writer<T> w(t);
  EXPECT_TRUE(w.write(sample));
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  std::vector<std::uint8_t> out;
  if (!eventually([&] { return dds_takecdr(r.handle(), &sd, 1, &info, DDS_ANY_STATE) == 1; }, 2000ms)) return out;
  out.resize(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
  ddsi_serdata_unref(sd);
  return out;
}

// The payload after the encapsulation header equals `expected`, followed only by the padding to 4 bytes that the
// header's option bits announce; the header says CDR_LE (XCDR1, what ROS 2 sends).
void expect_xcdr1(const std::vector<std::uint8_t>& wire, const Cdr& expected) {
  ASSERT_GE(wire.size(), 4u);
  EXPECT_EQ(wire[0], 0x00);
  EXPECT_EQ(wire[1], 0x01) << "encapsulation CDR_LE (XCDR1)";
  const std::size_t padding = wire[3] & 0x3u;
  ASSERT_EQ(wire.size() - 4 - padding, expected.b.size());
  EXPECT_EQ(std::vector<std::uint8_t>(wire.begin() + 4, wire.begin() + 4 + static_cast<long>(expected.b.size())),
            expected.b);
  for (std::size_t i = 4 + expected.b.size(); i < wire.size(); ++i) EXPECT_EQ(wire[i], 0) << i;
}

TEST(Ros2Wire, TypeNamesAreRos2s) {
  EXPECT_STREQ(dds_type_name<msg::TFMessage>(), "tf2_msgs::msg::dds_::TFMessage_");
  EXPECT_STREQ(dds_type_name<msg::Clock>(), "rosgraph_msgs::msg::dds_::Clock_");
  EXPECT_STREQ(dds_type_name<msg::NavSatFix>(), "sensor_msgs::msg::dds_::NavSatFix_");
  EXPECT_STREQ(rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc.m_typename,
               "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  EXPECT_EQ(msg::navsat::kStatusUnknown, -2);
  EXPECT_EQ(msg::navsat::kServiceUnknown, 0);
  EXPECT_EQ(sizeof(msg::Gid::data), 16u) << "rmw_dds_common >= 2.0 (Iron and later)";
}

TEST(Ros2Wire, NavSatFixIsXcdr1) {
  TestDomain d(220);
  Participant p(d.domain);
  msg::NavSatFix f{};
  f.header.stamp = {1, 2};
  set_frame_id(f.header, "gps");
  f.status.status = msg::navsat::kStatusGbasFix;
  f.status.service = 1;
  f.latitude = 46.5;
  f.longitude = 11.25;
  f.altitude = 262.0;
  const double cov[9] = {1, 0, 0, 0, 1, 0, 0, 0, 4};
  std::memcpy(f.position_covariance, cov, sizeof cov);
  f.position_covariance_type = msg::navsat::kCovarianceDiagonalKnown;
  Cdr e;
  e.put<std::int32_t>(1);
  e.put<std::uint32_t>(2);
  e.str("gps");                      // 8..16
  e.put<std::int8_t>(2);             // 16
  e.put<std::uint16_t>(1);           // 18 (aligned to 2)
  e.put<double>(46.5);               // 24 (aligned to 8: XCDR1; XCDR2 would put it at 20)
  e.put<double>(11.25);
  e.put<double>(262.0);
  for (double c : cov) e.put<double>(c);
  e.put<std::uint8_t>(2);            // 120
  ASSERT_EQ(e.b.size(), 121u);
  expect_xcdr1(wire_bytes(p, "trellis_test/ros2/fix", f), e);
}

TEST(Ros2Wire, TfMessageAndClockAreXcdr1) {
  TestDomain d(221);
  Participant p(d.domain);
  Sample<msg::TFMessage> tf;
  seq_resize(tf->transforms, 1);
  msg::TransformStamped& t = tf->transforms._buffer[0];
  t.header.stamp = {7, 8};
  set_frame_id(t.header, "map");
  std::strcpy(t.child_frame_id, "base_link");
  t.transform.translation = {1.5, -2.0, 0.0};
  t.transform.rotation = {0.0, 0.0, 0.5, 0.75};
  Cdr e;
  e.put<std::uint32_t>(1);           // sequence length
  e.put<std::int32_t>(7);
  e.put<std::uint32_t>(8);
  e.str("map");                      // 12..20
  e.str("base_link");                // 20..34
  for (double v : {1.5, -2.0, 0.0, 0.0, 0.0, 0.5, 0.75}) e.put<double>(v);  // from 40
  ASSERT_EQ(e.b.size(), 96u);
  expect_xcdr1(wire_bytes(p, "trellis_test/ros2/tf", *tf), e);

  msg::Clock c{};
  c.clock = {1700000000, 250000000};
  Cdr ec;
  ec.put<std::int32_t>(1700000000);
  ec.put<std::uint32_t>(250000000);
  expect_xcdr1(wire_bytes(p, "trellis_test/ros2/clock", c), ec);
}

TEST(Ros2Wire, DiscoveryInfoIsXcdr1AndCarriesTheGuids) {
  TestDomain d(222);
  Participant p(d.domain);
  // Two ROS endpoints of the participant and one non-ROS one, which is not announced.
  Reader<msg::Imu> imu(p, "imu/data");
  Writer<msg::Twist> cmd(p, "cmd_vel");
  Writer<msg::Twist> raw(Topic<msg::Twist>::raw(p, "not_a_ros_topic"));
  const ros2::RosEndpoints e = ros2::ros_endpoints_of(p.handle());
  ASSERT_EQ(e.readers.size(), 1u);
  ASSERT_EQ(e.writers.size(), 1u);
  dds_guid_t g;
  ASSERT_EQ(dds_get_guid(imu.handle(), &g), DDS_RETCODE_OK);
  EXPECT_EQ(std::memcmp(e.readers[0].data, g.v, 16), 0) << "rmw_cyclonedds: the Gid is the DDS GUID";
  ASSERT_EQ(dds_get_guid(cmd.handle(), &g), DDS_RETCODE_OK);
  EXPECT_EQ(std::memcmp(e.writers[0].data, g.v, 16), 0);

  ros2::DiscoveryInfoWriter w(p);
  ASSERT_EQ(dds_get_guid(p.handle(), &g), DDS_RETCODE_OK);
  EXPECT_EQ(std::memcmp(w.participant_gid().data, g.v, 16), 0);

  // The sample, serialised: taken as CDR by a local reader on the same topic.
  const dds_entity_t topic = dds_create_topic(p.handle(), &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                              ros2::kDiscoveryTopic, nullptr, nullptr);
  ASSERT_GT(topic, 0);
  const dds_entity_t local = dds_create_reader(p.handle(), topic, nullptr, nullptr);
  ASSERT_GT(local, 0);
  ASSERT_TRUE(w.publish({"trellis", "/"}, e));
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  ASSERT_TRUE(eventually([&] { return dds_takecdr(local, &sd, 1, &info, DDS_ANY_STATE) == 1; }, 2000ms));
  std::vector<std::uint8_t> wire(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, wire.size(), wire.data());
  ddsi_serdata_unref(sd);
  Cdr x;
  x.bytes(w.participant_gid().data, 16);
  x.put<std::uint32_t>(1);           // one node
  x.str("/");                        // 20..26
  x.str("trellis");                  // 28..40
  x.put<std::uint32_t>(1);
  x.bytes(e.readers[0].data, 16);
  x.put<std::uint32_t>(1);
  x.bytes(e.writers[0].data, 16);
  ASSERT_EQ(x.b.size(), 80u);
  expect_xcdr1(wire, x);
}

// A copy of an idlc descriptor under another type name (the ROS 2 one).
dds_topic_descriptor_t renamed(const dds_topic_descriptor_t& d, const char* type_name) {
  return dds_topic_descriptor_t{d.m_size,  d.m_align,          d.m_flagset,    d.m_nkeys,
                                type_name, d.m_keys,           d.m_nops,       d.m_ops,
                                d.m_meta,  d.type_information, d.type_mapping, d.restrict_data_representation};
}

TEST(Ros2Wire, DiscoveryInfoReadBackByATypelessReaderOfAnotherParticipant) {
  TestDomain d(223);
  Participant robot(d.domain);
  Reader<msg::NavSatFix> fix(robot, "fix");
  Writer<msg::Twist> cmd(robot, "cmd_vel");
  ros2::DiscoveryInfoWriter w(robot);
  const ros2::RosEndpoints e = ros2::ros_endpoints_of(robot.handle());
  ASSERT_TRUE(w.publish({"shared_control", "/a200_0000"}, e));  // before the reader exists: transient local

  // The "ROS 2 tool": its own participant, a type without type information, reliable transient local.
  Participant tool(d.domain.id());
  static const dds_topic_descriptor_t desc = renamed(trellis_test_graphlike_ParticipantEntitiesInfo__desc,
                                                     "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  const dds_entity_t topic = dds_create_topic(tool.handle(), &desc, ros2::kDiscoveryTopic, nullptr, nullptr);
  ASSERT_GT(topic, 0);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(tool.handle(), topic, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(reader, 0);

  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  ASSERT_TRUE(eventually([&] { return dds_take(reader, samples, &info, 1, 1) == 1; }, 5000ms))
      << "the announcement reaches a late, typeless reader";
  const auto* got = static_cast<const trellis_test_graphlike_ParticipantEntitiesInfo_*>(samples[0]);
  EXPECT_EQ(std::memcmp(got->gid.data, w.participant_gid().data, 16), 0);
  ASSERT_EQ(got->node_entities_info_seq._length, 1u);
  const auto& node = got->node_entities_info_seq._buffer[0];
  EXPECT_STREQ(node.node_name, "shared_control");
  EXPECT_STREQ(node.node_namespace, "/a200_0000");
  ASSERT_EQ(node.reader_gid_seq._length, 1u);
  ASSERT_EQ(node.writer_gid_seq._length, 1u);
  dds_guid_t g;
  ASSERT_EQ(dds_get_guid(fix.handle(), &g), DDS_RETCODE_OK);
  EXPECT_EQ(std::memcmp(node.reader_gid_seq._buffer[0].data, g.v, 16), 0);
  ASSERT_EQ(dds_get_guid(cmd.handle(), &g), DDS_RETCODE_OK);
  EXPECT_EQ(std::memcmp(node.writer_gid_seq._buffer[0].data, g.v, 16), 0);
  dds_return_loan(reader, samples, 1);

  // The node leaves: the participant is announced again without nodes.
  ASSERT_TRUE(w.publish_no_nodes());
  ASSERT_TRUE(eventually([&] { return dds_take(reader, samples, &info, 1, 1) == 1; }, 5000ms));
  got = static_cast<const trellis_test_graphlike_ParticipantEntitiesInfo_*>(samples[0]);
  EXPECT_EQ(got->node_entities_info_seq._length, 0u);
  dds_return_loan(reader, samples, 1);
}

TEST(Ros2Wire, NodeNamesAreCheckedAsRos2Does) {
  EXPECT_EQ(ros2::invalid_node_name("trellis_robot"), "");
  EXPECT_NE(ros2::invalid_node_name(""), "");
  EXPECT_NE(ros2::invalid_node_name("9lives"), "");
  EXPECT_NE(ros2::invalid_node_name("a-b"), "");
  EXPECT_EQ(ros2::invalid_node_namespace("/"), "");
  EXPECT_EQ(ros2::invalid_node_namespace("/a200_0000/x"), "");
  EXPECT_NE(ros2::invalid_node_namespace("a200"), "");
  EXPECT_NE(ros2::invalid_node_namespace("/a//b"), "");
  EXPECT_NE(ros2::invalid_node_namespace("/a/"), "");
}

}  // namespace
