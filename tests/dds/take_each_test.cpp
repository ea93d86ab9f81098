// Reader::take_each: every sample visited in order with the writer that wrote it, samples without data skipped,
// the batch bound kept, and no allocation once warm. In one process on loopback (local delivery), domain ids
// 217..219; its own binary because the allocation counter replaces malloc.

#include <set>

#include "io/dds/testing/alloc_counter.h"
#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

Sample<m::Joy> joy(float forward) {
  Sample<m::Joy> j;
  seq_resize(j->axes, 2);
  j->axes._buffer[1] = forward;
  return j;
}

TEST(DdsTakeEach, VisitsEverySampleInOrderWithItsWriter) {
  TestDomain d(217);
  Participant p(d.domain);
  Topic<m::Joy> topic(p, "trellis_test/take_each");
  Reader<m::Joy> r(topic, QosProfile::sensor_data().with_depth(16));
  Writer<m::Joy> a(topic), b(topic);
  ASSERT_TRUE(a.wait_for_readers(1, 2000ms));
  ASSERT_TRUE(b.wait_for_readers(1, 2000ms));
  for (int k = 0; k < 6; ++k) ASSERT_TRUE((k % 3 == 2 ? b : a).write(joy(0.1f * static_cast<float>(k))));
  std::vector<float> seen;
  std::vector<dds_instance_handle_t> writers;
  const TakeAllInfo info = r.take_each(
      [&](const m::Joy& j, const dds_sample_info_t& si) {
        seen.push_back(j.axes._buffer[1]);
        writers.push_back(si.publication_handle);
      },
      2);
  ASSERT_EQ(seen.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(seen[static_cast<size_t>(k)], 0.1f * static_cast<float>(k)) << k;
  EXPECT_EQ(info.taken, 6u);
  EXPECT_EQ(info.invalid, 0u);
  EXPECT_TRUE(info.drained);
  EXPECT_EQ(std::set<dds_instance_handle_t>(writers.begin(), writers.end()).size(), 2u) << "two writers, two handles";
  EXPECT_EQ(writers[0], writers[1]);
  EXPECT_NE(writers[1], writers[2]);
  EXPECT_EQ(writers[2], writers[5]);
  // Nothing more: no visit, drained.
  int visits = 0;
  const TakeAllInfo empty = r.take_each([&](const m::Joy&, const dds_sample_info_t&) { ++visits; }, 2);
  EXPECT_EQ(visits, 0);
  EXPECT_EQ(empty.taken, 0u);
  EXPECT_TRUE(empty.drained);
}

TEST(DdsTakeEach, SkipsAndCountsSamplesWithoutData) {
  TestDomain d(218);
  Participant p(d.domain);
  Topic<m::Joy> topic(p, "trellis_test/take_each_lifecycle");
  Reader<m::Joy> r(topic, QosProfile::sensor_data().with_depth(100));  // 101 receive buffers per batch
  ASSERT_EQ(r.batch_capacity(), 101u);
  auto w = std::make_unique<Writer<m::Joy>>(topic);
  ASSERT_TRUE(w->wait_for_readers(1, 2000ms));
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(w->write(joy(0.0f)));
  int visits = 0;
  auto count = [&](const m::Joy&, const dds_sample_info_t&) { ++visits; };
  TakeAllInfo info = r.take_each(count, 1);
  EXPECT_EQ(visits, 100) << "the history held all 100";
  EXPECT_EQ(info.taken, 100u);
  EXPECT_EQ(info.invalid, 0u);
  // The writer goes away: with no data left to carry the instance's state, the reader gets a sample without data
  // (unregistered), which is counted and never visited.
  w.reset();
  ASSERT_TRUE(eventually([&] {
    info = r.take_each(count, 1);
    return info.taken > 0;
  }));
  EXPECT_EQ(visits, 100);
  EXPECT_GE(info.invalid, 1u);
  EXPECT_EQ(info.taken, info.invalid);
}

TEST(DdsTakeEach, FullBatchesReportMoreWaiting) {
  TestDomain d(219);
  Participant p(d.domain);
  Topic<m::Joy> topic(p, "trellis_test/take_each_full");
  // Keep-all: the history can hold more than one batch (16 buffers), so the bound on batches shows.
  const QosProfile all = QosProfile::ros_default().with_history(History::KeepAll);
  Reader<m::Joy> r(topic, all);
  Writer<m::Joy> w(topic, all);
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  const uint32_t batch = r.batch_capacity();
  for (uint32_t k = 0; k < 2 * batch + 8; ++k) ASSERT_TRUE(w.write(joy(static_cast<float>(k))));
  std::vector<float> seen;
  auto visit = [&](const m::Joy& j, const dds_sample_info_t&) { seen.push_back(j.axes._buffer[1]); };
  TakeAllInfo info = r.take_each(visit, 2);
  EXPECT_EQ(seen.size(), 2u * batch);
  EXPECT_FALSE(info.drained) << "two full batches: more may wait";
  info = r.take_each(visit, 2);
  ASSERT_EQ(seen.size(), 2u * batch + 8u) << "the rest on the next call";
  EXPECT_TRUE(info.drained);
  for (uint32_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], static_cast<float>(k)) << "in order";
}

TEST(DdsTakeEach, AllocatesNothingOnceWarm) {
  ASSERT_TRUE(testing::alloc_counter_active());
  TestDomain d(217);
  Participant p(d.domain);
  Topic<m::Joy> topic(p, "trellis_test/take_each_alloc");
  Reader<m::Joy> r(topic, QosProfile::sensor_data().with_depth(64));
  Writer<m::Joy> w(topic);
  ASSERT_TRUE(w.wait_for_readers(1, 2000ms));
  Sample<m::Joy> j = joy(0.5f);
  seq_resize(j->axes, 8);
  seq_resize(j->buttons, 13);
  std::uint64_t allocations = 0, calls = 0, visits = 0;
  for (int k = 0; k < 2200; ++k) {
    for (int i = 0; i < 8; ++i) w.write(j);  // eight samples a tick (a flood), written outside the count
    testing::AllocScope s;
    (void)r.take_each([&](const m::Joy&, const dds_sample_info_t&) { ++visits; }, 2);
    if (k >= 200) {
      allocations += s.count().allocations;
      ++calls;
    }
  }
  std::printf("[alloc] take_each of 8 Joy (8 axes, 13 buttons): %llu allocations over %llu calls\n",
              static_cast<unsigned long long>(allocations), static_cast<unsigned long long>(calls));
  EXPECT_EQ(visits, 2200u * 8u);
  EXPECT_LE(allocations * 100, calls) << "Cyclone's occasional serdata magazine at most (docs/dds.md, Allocation)";
}

}  // namespace
}  // namespace trellis::dds::test
