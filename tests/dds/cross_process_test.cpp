// Cross-process tests: this process against trellis_dds_peer, started here on loopback and stopped here.
#include <algorithm>
#include <set>

#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

const std::string kPeer = TRELLIS_DDS_PEER;

std::unique_ptr<ChildProcess> start_peer(const std::string& mode, uint32_t domain, const std::string& tag,
                                         Net net = Net::Loopback) {
  auto child = std::make_unique<ChildProcess>(
      kPeer, std::vector<std::string>{"--mode", mode, "--domain", std::to_string(domain), "--tag", tag, "--net",
                                      net_name(net), "--seconds", "50"});
  EXPECT_TRUE(child->started());
  return child;
}

// Sends one filled sample of every type to the echo peer and checks what comes back.
void echo_every_type(uint32_t domain_id, Net net) {
  TestDomain d(domain_id, net);
  Participant p(d.domain);
  auto peer = start_peer("echo", domain_id, d.tag, net);
  for_each_type<AllTypes>([&](auto* tag, size_t index) {
    using T = std::remove_pointer_t<decltype(tag)>;
    SCOPED_TRACE(MessageTraits<T>::ros_type);
    Writer<T> w(Topic<T>(p, test_topic<T>("/in")));
    Reader<T> r(Topic<T>(p, test_topic<T>("/out")));
    ASSERT_TRUE(w.wait_for_readers(1, 10000ms));
    ASSERT_TRUE(r.wait_for_writers(1, 10000ms));
    Sample<T> sent;
    fill(*sent, static_cast<int>(index) + 11);
    Sample<T> got;
    // The peer polls every 200 us; resend every 100 ms until the echo arrives (the first may race discovery).
    bool ok = false;
    for (int attempt = 0; attempt < 50 && !ok; ++attempt) {
      ASSERT_TRUE(w.write(sent));
      ok = eventually([&] { return r.take_latest(got); }, 100ms);
    }
    ASSERT_TRUE(ok);
    EXPECT_TRUE(*got == *sent);
  });
  const int status = peer->stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "peer status " << status;
}

TEST(DdsCrossProcess, EveryTypeRoundTripsOverLoopback) { echo_every_type(194, Net::Loopback); }

TEST(DdsCrossProcess, MulticastOnLoopback) { echo_every_type(195, Net::LoopbackMulticast); }

TEST(DdsCrossProcess, NetworkConfigOnLo) { echo_every_type(196, Net::NetworkLo); }

// The remote endpoints, as discovery reports them (what ROS 2 tools see): ROS 2 topic and type names, plain CDR.
TEST(DdsCrossProcess, RemoteEndpointsCarryRos2Names) {
  TestDomain d(199);
  Participant p(d.domain);
  auto peer = start_peer("echo", 199, d.tag);
  Reader<m::Twist> r(p, test_topic<m::Twist>("/out"));
  ASSERT_TRUE(r.wait_for_writers(1, 10000ms));
  dds_instance_handle_t handles[4];
  const dds_return_t n = dds_get_matched_publications(r.handle(), handles, 4);
  ASSERT_EQ(n, 1);
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(r.handle(), handles[0]);
  ASSERT_NE(ep, nullptr);
  EXPECT_STREQ(ep->topic_name, "rt/trellis_test/geometry_msgs/msg/Twist/out");
  EXPECT_STREQ(ep->type_name, "geometry_msgs::msg::dds_::Twist_");
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  ASSERT_TRUE(dds_qget_reliability(ep->qos, &rel, &blocking));
  EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
  uint32_t nrep = 0;
  dds_data_representation_id_t* reps = nullptr;
  if (dds_qget_data_representation(ep->qos, &nrep, &reps)) {
    ASSERT_EQ(nrep, 1u);
    EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);
    dds_free(reps);
  }  // absent means the default, XCDR1
  dds_builtintopic_free_endpoint(ep);
}

// A peer that looks like a ROS 2 node (no XTypes type information, unbounded strings): matched by type name,
// data flows both ways, and a frame_id longer than trellis's bound (255) is dropped, never truncated.
TEST(DdsCrossProcess, InteroperatesWithRos2LikeEndpoints) {
  TestDomain d(197);
  Participant p(d.domain);
  auto peer = start_peer("ros2like", 197, d.tag);
  Reader<m::PoseStamped> pose(p, "trellis_test/ros2like/pose");
  Writer<m::Joy> joy_out(p, "trellis_test/ros2like/joy_in");
  Reader<m::Joy> joy_back(p, "trellis_test/ros2like/joy_out");
  ASSERT_TRUE(pose.wait_for_writers(1, 10000ms));
  ASSERT_TRUE(joy_out.wait_for_readers(1, 10000ms));
  ASSERT_TRUE(joy_back.wait_for_writers(1, 10000ms));

  // The peer publishes every 5 ms, frame "map" except a 300-character frame when x % 10 == 5.
  std::set<int> seen;
  m::PoseStamped got{};
  const auto until = std::chrono::steady_clock::now() + 600ms;
  while (std::chrono::steady_clock::now() < until) {
    if (pose.take_latest(got)) {
      seen.insert(static_cast<int>(got.pose.position.x));
      EXPECT_STREQ(got.header.frame_id, "map");
    }
    std::this_thread::sleep_for(500us);
  }
  ASSERT_GE(seen.size(), 20u);
  for (int x : seen) EXPECT_NE(x % 10, 5) << x;

  Sample<m::Joy> sent;
  fill(*sent, 5);
  Sample<m::Joy> back;
  bool ok = false;
  for (int attempt = 0; attempt < 50 && !ok; ++attempt) {
    ASSERT_TRUE(joy_out.write(sent));
    ok = eventually([&] { return joy_back.take_latest(back); }, 100ms);
  }
  ASSERT_TRUE(ok);
  EXPECT_TRUE(*back == *sent);
}

// The operator station freezes (SIGSTOP): its reliable reader stops acknowledging. A keep-last writer keeps
// writing without blocking; a keep-all writer fills its history and then fails within max_blocking_time
// instead of stalling the caller.
TEST(DdsCrossProcess, FrozenReaderNeverStallsTheWriter) {
  TestDomain d(198);
  Participant p(d.domain);
  auto peer = start_peer("echo", 198, d.tag);
  const std::string topic = test_topic<m::Joy>("/in");
  // Long max_blocking_time on the keep-last writer: if it ever blocked, that would show far above scheduling
  // noise.
  Writer<m::Joy> keep_last(Topic<m::Joy>(p, topic), QosProfile::ros_default().with_max_blocking_time(1s));
  Writer<m::Joy> keep_all(Topic<m::Joy>(p, topic), QosProfile::ros_default()
                                                       .with_history(History::KeepAll)
                                                       .with_max_blocking_time(std::chrono::milliseconds(20)));
  ASSERT_TRUE(keep_last.wait_for_readers(1, 10000ms));
  ASSERT_TRUE(keep_all.wait_for_readers(1, 10000ms));
  Sample<m::Joy> big;
  fill(*big, 1);
  seq_resize(big->axes, 2000);  // 8 kB per sample

  peer->signal(SIGSTOP);
  std::this_thread::sleep_for(50ms);

  auto worst = std::chrono::nanoseconds::zero();
  for (int i = 0; i < 1000; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(keep_last.write(big));
    worst = std::max(worst, std::chrono::steady_clock::now() - t0);
  }
  EXPECT_LT(worst, 300ms) << "keep-last worst write " << std::chrono::duration<double, std::milli>(worst).count()
                          << " ms";

  bool failed = false;
  auto failed_after = std::chrono::nanoseconds::zero();
  for (int i = 0; i < 20000 && !failed; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!keep_all.write(big)) {
      failed = true;
      failed_after = std::chrono::steady_clock::now() - t0;
    }
  }
  ASSERT_TRUE(failed) << "keep-all writer never hit its history limit";
  EXPECT_EQ(keep_all.stats().timeouts, 1u);
  EXPECT_EQ(keep_all.stats().last_error, DDS_RETCODE_TIMEOUT);
  EXPECT_GE(failed_after, 19ms);  // it waited its max_blocking_time (20 ms)...
  EXPECT_LT(failed_after, 500ms)  // ...and no more (plus scheduling noise)
      << std::chrono::duration<double, std::milli>(failed_after).count() << " ms";

  peer->signal(SIGKILL);
  peer->stop();
}

}  // namespace
}  // namespace trellis::dds::test
