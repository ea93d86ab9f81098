// trellis_dds_peer: the other process of the cross-process DDS tests. Loopback only; exits on SIGTERM or after
// --seconds (default 30), whichever comes first.
//
//   trellis_dds_peer --mode echo     --domain D --tag T [--net loopback|multicast|network-lo] [--seconds S]
//       For every message type T: reads trellis_test/<ros type>/in and writes what it takes to .../out.
//   trellis_dds_peer --mode ros2like --domain D --tag T
//       Behaves like a ROS 2 node on rmw_cyclonedds (types without XTypes information, unbounded strings; see
//       idl/ros2_like.idl): publishes geometry_msgs PoseStamped on trellis_test/ros2like/pose every 5 ms with
//       pose.position.x = k, frame_id "map", except a 300-character frame_id when k % 10 == 5; echoes
//       sensor_msgs Joy from trellis_test/ros2like/joy_in to trellis_test/ros2like/joy_out.
#include <atomic>
#include <csignal>
#include <iostream>
#include <string>

#include "ros2_like.h"
#include "tests/dds/test_support.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using namespace trellis::dds;
using namespace trellis::dds::test;

template <class T>
struct Echo {
  Echo(const Participant& p, const QosProfile& qos)
      : reader(Topic<T>(p, test_topic<T>("/in")), qos), writer(Topic<T>(p, test_topic<T>("/out")), qos) {}
  void poll() {
    if (reader.take_latest(sample)) writer.write(sample);
  }
  Reader<T> reader;
  Writer<T> writer;
  Sample<T> sample;
};

template <class Tuple>
struct EchoAll;
template <class... T>
struct EchoAll<std::tuple<T...>> {
  explicit EchoAll(const Participant& p, const QosProfile& qos) : echoes(Echo<T>(p, qos)...) {}
  void poll() {
    std::apply([](auto&... e) { (e.poll(), ...); }, echoes);
  }
  std::tuple<Echo<T>...> echoes;
};

// A copy of an idlc descriptor under another type name.
dds_topic_descriptor_t renamed(const dds_topic_descriptor_t& d, const char* type_name) {
  return dds_topic_descriptor_t{d.m_size,  d.m_align,          d.m_flagset,    d.m_nkeys,
                                type_name, d.m_keys,           d.m_nops,       d.m_ops,
                                d.m_meta,  d.type_information, d.type_mapping, d.restrict_data_representation};
}

int run_ros2like(const Participant& p, std::chrono::steady_clock::time_point deadline) {
  static const dds_topic_descriptor_t pose_desc =
      renamed(trellis_test_ros2like_PoseStamped__desc, "geometry_msgs::msg::dds_::PoseStamped_");
  static const dds_topic_descriptor_t joy_desc =
      renamed(trellis_test_ros2like_Joy__desc, "sensor_msgs::msg::dds_::Joy_");
  const QosPtr qos = make_qos(QosProfile::ros_default());  // writer QoS (XCDR1), used for the reader as well
  const dds_entity_t pose_topic = check(
      dds_create_topic(p.handle(), &pose_desc, "rt/trellis_test/ros2like/pose", nullptr, nullptr), "pose topic");
  const dds_entity_t joy_in =
      check(dds_create_topic(p.handle(), &joy_desc, "rt/trellis_test/ros2like/joy_in", nullptr, nullptr),
            "joy_in topic");
  const dds_entity_t joy_out =
      check(dds_create_topic(p.handle(), &joy_desc, "rt/trellis_test/ros2like/joy_out", nullptr, nullptr),
            "joy_out topic");
  const dds_entity_t pose_writer =
      check(dds_create_writer(p.handle(), pose_topic, qos.get(), nullptr), "pose writer");
  const dds_entity_t joy_reader = check(dds_create_reader(p.handle(), joy_in, qos.get(), nullptr), "joy reader");
  const dds_entity_t joy_writer = check(dds_create_writer(p.handle(), joy_out, qos.get(), nullptr), "joy writer");

  const std::string long_frame(300, 'x');
  char map_frame[] = "map";
  int64_t k = 0;
  auto next_pose = std::chrono::steady_clock::now();
  while (!g_stop && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_pose) {
      trellis_test_ros2like_PoseStamped_ pose{};
      pose.header.frame_id = (k % 10 != 5) ? map_frame : const_cast<char*>(long_frame.c_str());
      pose.pose.position.x = static_cast<double>(k);
      pose.pose.orientation.w = 1.0;
      dds_write(pose_writer, &pose);
      ++k;
      next_pose += 5ms;
    }
    void* buf[1] = {nullptr};  // loan: Cyclone allocates the (unbounded) sample
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(joy_reader, buf, info, 1, 1);
    if (n > 0) {
      if (info[0].valid_data) dds_write(joy_writer, buf[0]);
      dds_return_loan(joy_reader, buf, n);
    }
    std::this_thread::sleep_for(200us);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = "echo", tag, net = "loopback";
  uint32_t domain_id = 0;
  double seconds = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--mode")
      mode = v;
    else if (k == "--domain")
      domain_id = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--tag")
      tag = v;
    else if (k == "--net")
      net = v;
    else if (k == "--seconds")
      seconds = std::stod(v);
    else {
      std::cerr << "trellis_dds_peer: unknown option " << k << "\n";
      return 2;
    }
  }
  if (tag.empty()) {
    std::cerr << "trellis_dds_peer: --tag is required\n";
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const Net n = net == "multicast" ? Net::LoopbackMulticast : net == "network-lo" ? Net::NetworkLo : Net::Loopback;
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  try {
    const Domain domain(domain_id, test_config(n, tag));
    const Participant participant(domain);
    if (mode == "ros2like") return run_ros2like(participant, deadline);
    if (mode != "echo") {
      std::cerr << "trellis_dds_peer: unknown mode " << mode << "\n";
      return 2;
    }
    EchoAll<AllTypes> echo(participant, QosProfile::ros_default());
    while (!g_stop && std::chrono::steady_clock::now() < deadline) {
      echo.poll();
      std::this_thread::sleep_for(200us);
    }
  } catch (const std::exception& e) {
    std::cerr << "trellis_dds_peer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
