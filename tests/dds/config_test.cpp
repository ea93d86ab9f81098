// Configuration builders, QoS profiles, ROS 2 name mapping, and the errors the wrapper raises.
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(DdsConfig, LoopbackUnicastStaysOnLo) {
  const std::string x = loopback_config({.discovery_tag = "t1"});
  EXPECT_TRUE(contains(x, "<NetworkInterface name=\"lo\" multicast=\"false\"/>")) << x;
  EXPECT_TRUE(contains(x, "<AllowMulticast>false</AllowMulticast>")) << x;
  EXPECT_TRUE(contains(x, "<Tag>t1</Tag>")) << x;
  EXPECT_TRUE(contains(x, "<ParticipantIndex>auto</ParticipantIndex>")) << x;
  EXPECT_TRUE(contains(x, "<MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>")) << x;
  EXPECT_TRUE(contains(x, "<Peer Address=\"127.0.0.1\"/>")) << x;
  // Exactly one peer, the loopback address.
  EXPECT_EQ(x.find("<Peer "), x.rfind("<Peer "));
}

TEST(DdsConfig, LoopbackExtraPeersMustBeLoopback) {
  const std::string x = loopback_config({.discovery_tag = "t3", .extra_peers = {"127.0.0.2"}});
  EXPECT_TRUE(contains(x, "<Peer Address=\"127.0.0.1\"/><Peer Address=\"127.0.0.2\"/>")) << x;
  EXPECT_THROW(loopback_config({.extra_peers = {"192.168.1.2"}}), std::invalid_argument);
  EXPECT_THROW(loopback_config({.extra_peers = {"localhost"}}), std::invalid_argument);
  EXPECT_THROW(loopback_config({.multicast = true, .extra_peers = {"127.0.0.2"}}), std::invalid_argument);
}

TEST(DdsConfig, LoopbackMulticastOnLo) {
  const std::string x = loopback_config({.discovery_tag = "t2", .multicast = true});
  EXPECT_TRUE(contains(x, "<NetworkInterface name=\"lo\" multicast=\"true\"/>")) << x;
  EXPECT_FALSE(contains(x, "<Peer ")) << x;
}

TEST(DdsConfig, TagIsEscaped) {
  const std::string x = loopback_config({.discovery_tag = "a<b>&\"c'"});
  EXPECT_TRUE(contains(x, "<Tag>a&lt;b&gt;&amp;&quot;c&apos;</Tag>")) << x;
  EXPECT_THROW(loopback_config({.discovery_tag = "new\nline"}), std::invalid_argument);
  EXPECT_THROW(loopback_config({.max_auto_participant_index = 500}), std::invalid_argument);
}

TEST(DdsConfig, NetworkConfig) {
  const std::string by_name = network_config({.interface = "wlan0",
                                              .multicast = false,
                                              .peers = {"192.168.131.1", "operator.local"},
                                              .discovery_tag = "husky"});
  EXPECT_TRUE(contains(by_name, "<NetworkInterface name=\"wlan0\" multicast=\"false\"/>")) << by_name;
  EXPECT_TRUE(contains(by_name, "<Peer Address=\"192.168.131.1\"/><Peer Address=\"operator.local\"/>")) << by_name;
  const std::string by_address = network_config({.interface = "192.168.131.20", .multicast = true});
  EXPECT_TRUE(contains(by_address, "<NetworkInterface address=\"192.168.131.20\" multicast=\"true\"/>"))
      << by_address;
  EXPECT_THROW(network_config({.interface = ""}), std::invalid_argument);
  EXPECT_THROW(network_config({.interface = "wlan0", .multicast = false}), std::invalid_argument);  // no peers
}

TEST(DdsConfig, UniqueTags) {
  EXPECT_NE(unique_discovery_tag("x"), unique_discovery_tag("x"));
  EXPECT_EQ(unique_discovery_tag("prefix").rfind("prefix-", 0), 0u);
}

TEST(DdsQos, RosProfiles) {
  const QosProfile d = QosProfile::ros_default();
  EXPECT_EQ(d.reliability, Reliability::Reliable);
  EXPECT_EQ(d.durability, Durability::Volatile);
  EXPECT_EQ(d.history, History::KeepLast);
  EXPECT_EQ(d.depth, 10);
  const QosProfile s = QosProfile::sensor_data();
  EXPECT_EQ(s.reliability, Reliability::BestEffort);
  EXPECT_EQ(s.durability, Durability::Volatile);
  EXPECT_EQ(s.history, History::KeepLast);
  EXPECT_EQ(s.depth, 5);
  EXPECT_EQ(QosProfile::from_name("sensor_data").reliability, Reliability::BestEffort);
  EXPECT_EQ(QosProfile::from_name("default").depth, 10);
  EXPECT_THROW(QosProfile::from_name("fast"), std::invalid_argument);
  EXPECT_THROW(make_qos(QosProfile::ros_default().with_depth(0)), std::invalid_argument);
}

TEST(DdsQos, CycloneQosCarriesTheProfile) {
  const QosPtr q = make_qos(QosProfile::sensor_data());
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  ASSERT_TRUE(dds_qget_reliability(q.get(), &rel, &blocking));
  EXPECT_EQ(rel, DDS_RELIABILITY_BEST_EFFORT);
  dds_history_kind_t hist;
  int32_t depth;
  ASSERT_TRUE(dds_qget_history(q.get(), &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 5);
  uint32_t n = 0;
  dds_data_representation_id_t* reps = nullptr;
  ASSERT_TRUE(dds_qget_data_representation(q.get(), &n, &reps));
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);  // writers offer plain CDR only
  dds_free(reps);
  const QosPtr r = make_qos(QosProfile::ros_default(), Endpoint::Reader);
  ASSERT_TRUE(dds_qget_data_representation(r.get(), &n, &reps));
  ASSERT_EQ(n, 2u);  // readers accept XCDR1, and XCDR2 as well
  EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);
  EXPECT_EQ(reps[1], DDS_DATA_REPRESENTATION_XCDR2);
  dds_free(reps);
}

TEST(DdsNames, RosTopicNames) {
  EXPECT_EQ(ros_topic_to_dds("cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_topic_to_dds("/cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_topic_to_dds("/a200_0000/cmd_vel"), "rt/a200_0000/cmd_vel");
  for (const char* bad : {"", "/", "a//b", "a/", "1abc", "a/2b", "cmd-vel", "cmd vel", "~/x"}) {
    EXPECT_THROW(ros_topic_to_dds(bad), Error) << bad;
  }
  try {
    ros_topic_to_dds("cmd-vel");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_TRUE(contains(e.what(), "cmd-vel")) << e.what();
    EXPECT_TRUE(contains(e.what(), dds_strretcode(DDS_RETCODE_BAD_PARAMETER))) << e.what();
  }
}

TEST(DdsErrors, InvalidDomainId) {
  try {
    Participant p(300);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_TRUE(contains(e.what(), "domain 300")) << e.what();
    EXPECT_TRUE(contains(e.what(), dds_strretcode(DDS_RETCODE_BAD_PARAMETER))) << e.what();
  }
  EXPECT_THROW(Domain(kMaxDomainId + 1, loopback_config({.discovery_tag = "x"})), Error);
}

TEST(DdsErrors, InvalidConfiguration) {
  try {
    Domain d(191,
             "<CycloneDDS><Domain "
             "Id=\"any\"><General><NoSuchElement>1</NoSuchElement></General></Domain></CycloneDDS>");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_LT(e.code(), 0);
    EXPECT_TRUE(contains(e.what(), "create domain 191")) << e.what();
    EXPECT_TRUE(contains(e.what(), dds_strretcode(e.code()))) << e.what();
  }
}

TEST(DdsErrors, DomainTwiceInOneProcess) {
  TestDomain d(192);
  try {
    Domain again(192, loopback_config({.discovery_tag = d.tag}));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_PRECONDITION_NOT_MET) << e.what();
    EXPECT_TRUE(contains(e.what(), "share")) << e.what();
  }
}

TEST(DdsErrors, TopicTypeMismatch) {
  TestDomain d(193);
  Participant p(d.domain);
  Topic<m::Twist> twist(p, "trellis_test/mismatch");
  try {
    Topic<m::Joy> joy(p, "trellis_test/mismatch");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_LT(e.code(), 0);
    EXPECT_TRUE(contains(e.what(), "rt/trellis_test/mismatch")) << e.what();
    EXPECT_TRUE(contains(e.what(), "sensor_msgs::msg::dds_::Joy_")) << e.what();
    EXPECT_TRUE(contains(e.what(), dds_strretcode(e.code()))) << e.what();
  }
}

// ---- the ROS 2 package io/dds/ros2/trellis_msgs matches io/dds/idl/trellis_msgs.idl --------------------------

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// .msg type -> IDL type, as rosidl maps them.
std::string msg_to_idl_type(std::string t) {
  static const std::map<std::string, std::string> prim = {
      {"float64", "double"}, {"float32", "float"}, {"bool", "boolean"},
      {"uint8", "uint8"},    {"int8", "int8"},     {"uint16", "uint16"},
      {"int16", "int16"},    {"uint32", "uint32"}, {"int32", "int32"},
      {"uint64", "uint64"},  {"int64", "int64"},   {"std_msgs/Header", "std_msgs::msg::dds_::Header_"}};
  std::smatch mm;
  if (std::regex_match(t, mm, std::regex(R"((\w+)\[<=(\d+)\])")))
    return "sequence<trellis_msgs::msg::dds_::" + mm[1].str() + "_, " + mm[2].str() + ">";
  const auto it = prim.find(t);
  return it == prim.end() ? "?" + t : it->second;
}

struct Def {
  std::vector<std::string> fields;     // "type name"
  std::vector<std::string> constants;  // "type NAME=value"
};

Def parse_msg(const std::string& text) {
  Def d;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::smatch mm;
    if (std::regex_match(line, mm, std::regex(R"(\s*(\S+)\s+([A-Z0-9_]+)\s*=\s*(\S+)\s*)")))
      d.constants.push_back(msg_to_idl_type(mm[1]) + " " + mm[2].str() + "=" + mm[3].str());
    else if (std::regex_match(line, mm, std::regex(R"(\s*(\S+)\s+(\w+)\s*)")))
      d.fields.push_back(msg_to_idl_type(mm[1]) + " " + mm[2].str());
  }
  return d;
}

Def parse_idl(const std::string& idl, const std::string& name) {
  Def d;
  std::smatch mm;
  const std::regex strip_comments(R"(//[^\n]*)");
  const std::string text = std::regex_replace(idl, strip_comments, "");
  if (std::regex_search(text, mm, std::regex("struct " + name + R"(_\s*\{([^}]*)\})"))) {
    const std::string body = mm[1];
    const std::regex field(R"(([\w:]+(?:<[^>]*>)?)\s+(\w+)\s*;)");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), field); it != std::sregex_iterator(); ++it)
      d.fields.push_back((*it)[1].str() + " " + (*it)[2].str());
  }
  if (std::regex_search(text, mm, std::regex("module " + name + R"(_Constants\s*\{([^}]*)\})"))) {
    const std::string body = mm[1];
    const std::regex c(R"(const\s+(\w+)\s+(\w+)\s*=\s*([^;\s]+)\s*;)");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), c); it != std::sregex_iterator(); ++it)
      d.constants.push_back((*it)[1].str() + " " + (*it)[2].str() + "=" + (*it)[3].str());
  }
  return d;
}

TEST(DdsRos2Package, MsgFilesMatchTheIdl) {
  const std::string idl = read_file("io/dds/idl/trellis_msgs.idl");
  ASSERT_FALSE(idl.empty()) << "run from the repository root";
  for (const char* name : {"Obstacle", "ObstacleArray", "SharedControlTelemetry", "ForceFeedbackTarget"}) {
    SCOPED_TRACE(name);
    const std::string msg = read_file(std::string("io/dds/ros2/trellis_msgs/msg/") + name + ".msg");
    ASSERT_FALSE(msg.empty());
    const Def a = parse_msg(msg), b = parse_idl(idl, name);
    EXPECT_FALSE(b.fields.empty());
    EXPECT_EQ(a.fields, b.fields);
    EXPECT_EQ(a.constants, b.constants);
  }
}

}  // namespace
}  // namespace trellis::dds::test
