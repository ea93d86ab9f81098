// Heap allocations on the hot paths, counted per thread by io/dds/testing/alloc_counter.cpp, against a peer
// process on loopback (the real path: the sample arrives from the network, Cyclone's receive thread stores it, the
// tick's take_latest deserialises it).
#include <cstdio>

#include "io/dds/testing/alloc_counter.h"
#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

const std::string kPeer = TRELLIS_DDS_PEER;
using testing::AllocCount;
using testing::AllocScope;

struct PathAllocs {
  AllocCount write;      // all write() calls
  AllocCount take_hit;   // take_latest() calls that returned a sample
  AllocCount take_miss;  // take_latest() calls that found nothing
  uint64_t writes = 0, hits = 0, misses = 0;
};

// Round trips through the echo peer: write sample, poll take_latest until the echo is back. Counts allocations of
// the calling thread in write and take_latest separately, after `warmup` untimed round trips.
template <class T>
PathAllocs measure(uint32_t domain_id, void (*make)(T&, int), int warmup, int rounds) {
  TestDomain d(domain_id);
  Participant p(d.domain);
  ChildProcess peer(kPeer,
                    {"--mode", "echo", "--domain", std::to_string(domain_id), "--tag", d.tag, "--seconds", "50"});
  EXPECT_TRUE(peer.started());
  Writer<T> w(Topic<T>(p, test_topic<T>("/in")));
  Reader<T> r(Topic<T>(p, test_topic<T>("/out")));
  EXPECT_TRUE(w.wait_for_readers(1, 10000ms));
  EXPECT_TRUE(r.wait_for_writers(1, 10000ms));
  Sample<T> out, got;
  // Handshake: until the peer's reader has matched our writer too, a sample may be missed; resend until one echo
  // comes back.
  make(*out, 0);
  bool ok = false;
  for (int attempt = 0; attempt < 100 && !ok; ++attempt) {
    w.write(out);
    ok = eventually([&] { return r.take_latest(got); }, 100ms);
  }
  EXPECT_TRUE(ok) << "no echo from the peer";
  PathAllocs a;
  for (int k = 0; k < warmup + rounds; ++k) {
    make(*out, k);
    const bool counting = k >= warmup;
    {
      AllocScope s;
      w.write(out);
      if (counting) {
        a.write.allocations += s.count().allocations;
        a.write.frees += s.count().frees;
        ++a.writes;
      }
    }
    const auto deadline = std::chrono::steady_clock::now() + 2000ms;
    for (;;) {
      AllocScope s;
      const bool hit = r.take_latest(got);
      const AllocCount c = s.count();
      if (counting) {
        AllocCount& dst = hit ? a.take_hit : a.take_miss;
        dst.allocations += c.allocations;
        dst.frees += c.frees;
        ++(hit ? a.hits : a.misses);
      }
      if (hit) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "echo " << k << " lost";
        break;
      }
      std::this_thread::sleep_for(50us);
    }
  }
  return a;
}

void report(const char* what, const PathAllocs& a) {
  std::printf(
      "[alloc] %s: write %llu allocs / %llu frees over %llu calls; take_latest hit %llu / %llu over %llu; "
      "miss %llu / %llu over %llu\n",
      what, (unsigned long long)a.write.allocations, (unsigned long long)a.write.frees,
      (unsigned long long)a.writes, (unsigned long long)a.take_hit.allocations,
      (unsigned long long)a.take_hit.frees, (unsigned long long)a.hits,
      (unsigned long long)a.take_miss.allocations, (unsigned long long)a.take_miss.frees,
      (unsigned long long)a.misses);
}

TEST(DdsAlloc, CounterInterposesMalloc) {
  ASSERT_TRUE(testing::alloc_counter_active());
  AllocScope s;
  void* volatile p = std::malloc(10);
  std::free(p);
  EXPECT_EQ(s.count().allocations, 1u);
  EXPECT_EQ(s.count().frees, 1u);
}

// Cyclone keeps serialized samples of up to 256 bytes in a pool whose free list hands out 2 KB "magazines" of
// pointers; a thread that returns samples to the pool now and then allocates one. That is the only allocation seen
// on take_latest: the budget below (1% of calls) allows it and nothing per sample.
bool amortised_zero(uint64_t allocations, uint64_t calls) { return allocations * 100 <= calls; }

TEST(DdsAlloc, TakeLatestOfFlatTypeAllocatesNothing) {
  const PathAllocs a = measure<m::Twist>(
      150, [](m::Twist& t, int k) { t.linear.x = k; }, 200, 2000);
  report("Twist", a);
  EXPECT_EQ(a.take_miss.allocations, 0u);
  EXPECT_TRUE(amortised_zero(a.take_hit.allocations, a.hits)) << a.take_hit.allocations;
  EXPECT_TRUE(amortised_zero(a.write.allocations, a.writes)) << a.write.allocations;
}

TEST(DdsAlloc, TakeLatestOfSequencesAllocatesNothingOnceWarm) {
  const PathAllocs joy = measure<m::Joy>(
      151,
      [](m::Joy& j, int k) {
        fill(j, 0);
        seq_resize(j.axes, 8);  // a gamepad's 8 axes, 13 buttons
        seq_resize(j.buttons, 13);
        j.axes._buffer[0] = static_cast<float>(k);
      },
      200, 2000);
  report("Joy (8 axes, 13 buttons)", joy);
  EXPECT_EQ(joy.take_miss.allocations, 0u);
  EXPECT_TRUE(amortised_zero(joy.take_hit.allocations, joy.hits)) << joy.take_hit.allocations;
  EXPECT_TRUE(amortised_zero(joy.write.allocations, joy.writes)) << joy.write.allocations;

  // 1..64 obstacles, varying: the reader's buffers are reserved for 64, so the deserialiser never reallocates.
  // Samples above 256 bytes bypass Cyclone's pool: write() mallocs them and take_latest() frees them (reported).
  const PathAllocs obs = measure<m::ObstacleArray>(
      152,
      [](m::ObstacleArray& o, int k) {
        fill(o, 0);
        seq_resize(o.obstacles, static_cast<uint32_t>(1 + k % m::kMaxObstacles));
      },
      200, 2000);
  report("ObstacleArray (1..64 obstacles)", obs);
  EXPECT_EQ(obs.take_miss.allocations, 0u);
  EXPECT_TRUE(amortised_zero(obs.take_hit.allocations, obs.hits)) << obs.take_hit.allocations;
}

TEST(DdsAlloc, OtherTypesAreReported) {
  // sensor_msgs/Imu is 320 bytes on the wire: above Cyclone's pool limit.
  const PathAllocs imu = measure<m::Imu>(
      153, [](m::Imu& u, int k) { fill(u, k); }, 200, 2000);
  report("Imu (320 B)", imu);
  EXPECT_EQ(imu.take_miss.allocations, 0u);
  EXPECT_TRUE(amortised_zero(imu.take_hit.allocations, imu.hits)) << imu.take_hit.allocations;
  // What the controller writes every tick besides cmd_vel: telemetry (about 210 B) and the stick target (about 60
  // B).
  const PathAllocs tel = measure<m::SharedControlTelemetry>(
      154, [](m::SharedControlTelemetry& t, int k) { fill(t, k); }, 200, 2000);
  report("SharedControlTelemetry", tel);
  EXPECT_EQ(tel.take_miss.allocations, 0u);
  const PathAllocs ff = measure<m::ForceFeedbackTarget>(
      155, [](m::ForceFeedbackTarget& f, int k) { fill(f, k); }, 200, 2000);
  report("ForceFeedbackTarget", ff);
  EXPECT_EQ(ff.take_miss.allocations, 0u);
}

}  // namespace
}  // namespace trellis::dds::test
