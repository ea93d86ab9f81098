// The MCAP writer's own checks: the CRC it uses, the file's frame (magic, Data End CRC, footer offsets and CRC),
// chunking, and that every failed write is an OutputError. That readers accept the files is checked with the
// official library in read_back.sh.

#include "runtime/mcap_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "runtime/crc32.h"
#include "runtime/mcap_signal_log.h"
#include "runtime/output_file.h"
#include "runtime/run.h"

namespace trellis {
namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t u64_at(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

std::uint32_t u32_at(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

class McapWriterTest : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("mcap_writer_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

TEST(Crc32, MatchesTheStandardCheckValueAndContinues) {
  EXPECT_EQ(crc32_update(0, "123456789", 9), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32_update(crc32_update(0, "1234", 4), "56789", 5), 0xCBF43926u);
  EXPECT_EQ(crc32_update(0, "", 0), 0u);
}

TEST_F(McapWriterTest, FrameOffsetsAndChecksums) {
  const std::string file = path("frame.mcap");
  McapLimits limits;
  limits.max_message_bytes = 64;
  limits.chunk_bytes = 200;  // a few messages per chunk, so several chunks
  {
    McapWriter writer(file, "test", limits);
    const auto schema = writer.add_schema("s", "jsonschema", "{}");
    const auto a = writer.add_channel(schema, "/a", "json", {{"columns", "a[0]"}});
    const auto b = writer.add_channel(schema, "/b", "json", {});
    for (int i = 0; i < 40; ++i) writer.write_message(i % 3 == 0 ? b : a, 1000u * i, "{\"t\":" + std::to_string(i) + "}");
    EXPECT_EQ(writer.message_count(), 40u);
    writer.close();
  }
  const std::string bytes = read_bytes(file);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(bytes.size(), 2 * magic.size() + 29);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  // Footer: opcode 0x02, length 20, summary_start, summary_offset_start, summary_crc; then the magic.
  const std::size_t footer = bytes.size() - 8 - 29;
  EXPECT_EQ(bytes[footer], '\x02');
  EXPECT_EQ(u64_at(bytes, footer + 1), 20u);
  const std::uint64_t summary_start = u64_at(bytes, footer + 9);
  const std::uint64_t summary_offsets = u64_at(bytes, footer + 17);
  ASSERT_LT(summary_start, summary_offsets);
  ASSERT_LT(summary_offsets, footer);
  EXPECT_EQ(bytes[summary_start], '\x03');    // the summary opens with the Schema group
  EXPECT_EQ(bytes[summary_offsets], '\x0E');  // Summary Offset records
  EXPECT_EQ(u32_at(bytes, footer + 25),
            crc32_update(0, bytes.data() + summary_start, footer + 25 - summary_start));
  // Data End (opcode 0x0F, length 4) just before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(bytes[data_end], '\x0F');
  EXPECT_EQ(u32_at(bytes, data_end + 9), crc32_update(0, bytes.data(), data_end));
  // Summary Offset records (26 bytes each: opcode, length, group opcode, start, length) lead to the groups.
  std::size_t statistics = 0;
  for (std::size_t at = summary_offsets; at < footer; at += 26) {
    ASSERT_EQ(bytes[at], '\x0E');
    const std::uint64_t start = u64_at(bytes, at + 10);
    EXPECT_EQ(static_cast<unsigned char>(bytes[start]), static_cast<unsigned char>(bytes[at + 9])) << "group at " << start;
    if (bytes[at + 9] == '\x0B') statistics = start;
  }
  ASSERT_NE(statistics, 0u);
  // Statistics: message count, schema count (u16), channel count, attachments, metadata, chunk count (u32s).
  EXPECT_EQ(u64_at(bytes, statistics + 9), 40u);
  const std::uint32_t chunks = u32_at(bytes, statistics + 9 + 8 + 2 + 4 + 4 + 4);
  EXPECT_GE(chunks, 5u);  // 40 messages of about 40 bytes in chunks of 200
}

TEST_F(McapWriterTest, AnUnwritableFileIsAnOutputErrorNamingIt) {
  EXPECT_THROW(McapWriter(path("missing/dir/x.mcap"), "test", {}), OutputError);
  try {
    McapWriter writer("/dev/full", "test", {});  // opens, but every write fails with ENOSPC once flushed
    writer.add_channel(0, "/a", "json", {});
    writer.write_message(1, 0, "{}");
    writer.close();
    FAIL() << "writing /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST_F(McapWriterTest, OversizedMessagesAndLateChannelsAreRefused) {
  McapLimits limits;
  limits.max_message_bytes = 8;
  McapWriter writer(path("limits.mcap"), "test", limits);
  const auto channel = writer.add_channel(0, "/a", "json", {});
  EXPECT_THROW(writer.write_message(channel, 0, "123456789"), std::length_error);
  writer.write_message(channel, 0, "12345678");
  EXPECT_THROW(writer.add_channel(0, "/b", "json", {}), std::logic_error);
  EXPECT_THROW(writer.write_message(7, 0, "1"), std::logic_error);
  writer.close();
}

TEST_F(McapWriterTest, AGraphWithMcapOnWritesBothLogsAndNamesItsChannelsByPort) {
  LoadOptions options;
  options.sets = {"clock.duration=2"};
  auto graph = compile_graph(load_graph("graphs/exp7.yaml", options));
  graph->spec.log_formats = {"csv", "mcap"};
  run_simulation(*graph, path("run"));
  EXPECT_TRUE(std::filesystem::exists(path("run/signals.csv")));
  const std::string mcap = read_bytes(path("run/signals.mcap"));
  ASSERT_FALSE(mcap.empty());
  EXPECT_FALSE(std::filesystem::exists(path("run/signals.mcap.partial")));
  // Every logged column's port is a topic; the column names are in the channel metadata.
  for (const LoggedColumn& c : graph->log_columns) {
    std::string topic = "/" + c.name.substr(0, c.name.rfind('['));
    topic[topic.rfind('.')] = '/';  // robot.pose -> /robot/pose
    EXPECT_NE(mcap.find(topic), std::string::npos) << topic;
    EXPECT_NE(mcap.find(c.name), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace trellis
