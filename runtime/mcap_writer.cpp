#include "runtime/mcap_writer.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>

#include "runtime/crc32.h"
#include "runtime/output_file.h"

namespace trellis {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// Opcodes (specification, "Records").
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::size_t kRecordPrefix = 1 + 8;              // opcode, content length
constexpr std::size_t kMessageFixed = 2 + 4 + 8 + 8;      // channel id, sequence, log time, publish time
constexpr std::size_t kChunkFixed = 8 + 8 + 8 + 4 + 4 + 8;  // times, sizes, CRC, "" compression, records length

// Little-endian appends into a byte buffer (specification, "Serialization"). Within reserved capacity they do
// not allocate.
void put_u8(std::vector<std::uint8_t>& out, std::uint8_t v) { out.push_back(v); }
template <typename T>
void put_le(std::vector<std::uint8_t>& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}
void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) { put_le(out, v); }
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) { put_le(out, v); }
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) { put_le(out, v); }
void put_bytes(std::vector<std::uint8_t>& out, std::string_view bytes) { out.insert(out.end(), bytes.begin(), bytes.end()); }
void put_string(std::vector<std::uint8_t>& out, std::string_view text) {
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_bytes(out, text);
}

// A whole record: opcode, content length, content.
std::vector<std::uint8_t> record(std::uint8_t opcode, const std::vector<std::uint8_t>& content) {
  std::vector<std::uint8_t> out;
  out.reserve(kRecordPrefix + content.size());
  put_u8(out, opcode);
  put_u64(out, content.size());
  out.insert(out.end(), content.begin(), content.end());
  return out;
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& library, const McapLimits& limits)
    : path_(path), limits_(limits) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw OutputError(path, errno);
  // The smallest message record is a fixed part and one byte of data, so a chunk holds at most this many.
  const std::size_t most_messages = limits_.chunk_bytes / (kRecordPrefix + kMessageFixed + 1) + 1;
  chunk_.reserve(limits_.chunk_bytes + kRecordPrefix + kMessageFixed + limits_.max_message_bytes);
  chunk_head_.reserve(kRecordPrefix + kChunkFixed);
  entries_.reserve(most_messages);
  write(kMagic.data(), kMagic.size());
  std::vector<std::uint8_t> header;
  put_string(header, "");  // no well-known profile: plain JSON messages
  put_string(header, library);
  write(record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void McapWriter::check_open() const {
  if (error_ != 0) throw OutputError(path_, error_);
  if (file_ == nullptr) throw std::logic_error("MCAP writer for '" + path_ + "' is closed");
}

void McapWriter::write(const std::uint8_t* data, std::size_t size) {
  check_open();
  errno = 0;
  if (std::fwrite(data, 1, size, file_) != size) {
    error_ = errno != 0 ? errno : EIO;
    throw OutputError(path_, error_);
  }
  offset_ += size;
  if (summary_started_) {
    summary_crc_ = crc32_update(summary_crc_, data, size);
  } else {
    data_crc_ = crc32_update(data_crc_, data, size);
  }
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (messages_started_) throw std::logic_error("MCAP: schemas are added before the first message");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::vector<std::uint8_t> content;
  put_u16(content, id);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);  // uint32 length-prefixed bytes, as a string is
  schemas_.push_back(record(kSchema, content));
  write(schemas_.back());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (messages_started_) throw std::logic_error("MCAP: channels are added before the first message");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::vector<std::uint8_t> content;
  put_u16(content, id);
  put_u16(content, schema_id);
  put_string(content, topic);
  put_string(content, message_encoding);
  std::vector<std::uint8_t> map;
  for (const auto& [key, value] : metadata) {
    put_string(map, key);
    put_string(map, value);
  }
  put_u32(content, static_cast<std::uint32_t>(map.size()));
  content.insert(content.end(), map.begin(), map.end());
  ChannelState channel;
  channel.record = record(kChannel, content);
  write(channel.record);
  channels_.push_back(std::move(channel));
  // Room for every channel's Message Index after a chunk: a record prefix, channel id, array length, entries.
  message_indexes_.reserve(channels_.size() * (kRecordPrefix + 2 + 4) + entries_.capacity() * 16);
  index_offsets_.reserve(channels_.size());
  chunk_indexes_.reserve(limits_.expected_chunks * (kRecordPrefix + 8 * 4 + 4 + 10 * channels_.size() + 8 + 4 + 8 + 8));
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
  check_open();
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::logic_error("MCAP: message on unknown channel " + std::to_string(channel_id));
  if (data.size() > limits_.max_message_bytes)
    throw std::length_error("MCAP: a message of " + std::to_string(data.size()) + " bytes exceeds the " +
                            std::to_string(limits_.max_message_bytes) + " the writer was set up for");
  messages_started_ = true;
  const std::size_t size = kRecordPrefix + kMessageFixed + data.size();
  if (!entries_.empty() && (chunk_.size() + size > limits_.chunk_bytes || entries_.size() == entries_.capacity()))
    write_chunk();
  ChannelState& channel = channels_[channel_id - 1];
  if (entries_.empty()) chunk_start_time_ = chunk_end_time_ = log_time_ns;
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (message_count_ == 0) first_time_ = last_time_ = log_time_ns;
  first_time_ = std::min(first_time_, log_time_ns);
  last_time_ = std::max(last_time_, log_time_ns);
  entries_.push_back({channel_id, log_time_ns, chunk_.size()});
  put_u8(chunk_, kMessage);
  put_u64(chunk_, kMessageFixed + data.size());
  put_u16(chunk_, channel_id);
  put_u32(chunk_, channel.sequence++);
  put_u64(chunk_, log_time_ns);
  put_u64(chunk_, log_time_ns);
  put_bytes(chunk_, data);
  ++channel.messages;
  ++channel.messages_in_chunk;
  ++message_count_;
}

// The Chunk record, then one Message Index per channel with messages in it, and the Chunk Index for the summary.
void McapWriter::write_chunk() {
  if (entries_.empty()) return;
  const std::uint64_t chunk_start = offset_;
  chunk_head_.clear();
  put_u8(chunk_head_, kChunk);
  put_u64(chunk_head_, kChunkFixed + chunk_.size());
  put_u64(chunk_head_, chunk_start_time_);
  put_u64(chunk_head_, chunk_end_time_);
  put_u64(chunk_head_, chunk_.size());
  put_u32(chunk_head_, crc32_update(0, chunk_.data(), chunk_.size()));
  put_string(chunk_head_, "");  // uncompressed
  put_u64(chunk_head_, chunk_.size());
  write(chunk_head_);
  write(chunk_);
  const std::uint64_t chunk_length = offset_ - chunk_start;

  // Message indexes, channel by channel, each listing its messages in log-time order (here: write order).
  message_indexes_.clear();
  std::vector<std::pair<std::uint16_t, std::uint64_t>>& index_offsets = index_offsets_;
  index_offsets.clear();
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    ChannelState& channel = channels_[c];
    if (channel.messages_in_chunk == 0) continue;
    const auto id = static_cast<std::uint16_t>(c + 1);
    index_offsets.emplace_back(id, offset_ + message_indexes_.size());
    put_u8(message_indexes_, kMessageIndex);
    put_u64(message_indexes_, 2 + 4 + channel.messages_in_chunk * 16);
    put_u16(message_indexes_, id);
    put_u32(message_indexes_, static_cast<std::uint32_t>(channel.messages_in_chunk * 16));
    for (const IndexEntry& e : entries_) {
      if (e.channel != id) continue;
      put_u64(message_indexes_, e.log_time);
      put_u64(message_indexes_, e.offset);
    }
    channel.messages_in_chunk = 0;
  }
  write(message_indexes_);

  const std::size_t content = 8 * 4 + 4 + 10 * index_offsets.size() + 8 + 4 + 8 + 8;
  put_u8(chunk_indexes_, kChunkIndex);
  put_u64(chunk_indexes_, content);
  put_u64(chunk_indexes_, chunk_start_time_);
  put_u64(chunk_indexes_, chunk_end_time_);
  put_u64(chunk_indexes_, chunk_start);
  put_u64(chunk_indexes_, chunk_length);
  put_u32(chunk_indexes_, static_cast<std::uint32_t>(10 * index_offsets.size()));
  for (const auto& [id, at] : index_offsets) {
    put_u16(chunk_indexes_, id);
    put_u64(chunk_indexes_, at);
  }
  put_u64(chunk_indexes_, message_indexes_.size());
  put_string(chunk_indexes_, "");
  put_u64(chunk_indexes_, chunk_.size());  // compressed size: the same, uncompressed
  put_u64(chunk_indexes_, chunk_.size());
  ++chunk_count_;
  chunk_.clear();
  entries_.clear();
}

void McapWriter::close() {
  check_open();
  write_chunk();
  std::vector<std::uint8_t> data_end;
  put_u32(data_end, data_crc_);
  write(record(kDataEnd, data_end));

  // The summary: one group per opcode, each remembered for its Summary Offset record.
  summary_started_ = true;
  const std::uint64_t summary_start = offset_;
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;  // opcode, (start, length)
  auto group = [&](std::uint8_t opcode, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({opcode, {start, offset_ - start}});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) write(s);
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) write(c.record);
  });
  group(kStatistics, [&] {
    std::vector<std::uint8_t> stats;
    put_u64(stats, message_count_);
    put_u16(stats, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(stats, static_cast<std::uint32_t>(channels_.size()));
    put_u32(stats, 0);  // attachments
    put_u32(stats, 0);  // metadata
    put_u32(stats, chunk_count_);
    put_u64(stats, first_time_);
    put_u64(stats, last_time_);
    put_u32(stats, static_cast<std::uint32_t>(10 * channels_.size()));
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      put_u16(stats, static_cast<std::uint16_t>(c + 1));
      put_u64(stats, channels_[c].messages);
    }
    write(record(kStatistics, stats));
  });
  group(kChunkIndex, [&] { write(chunk_indexes_); });

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [opcode, span] : groups) {
    std::vector<std::uint8_t> entry;
    put_u8(entry, opcode);
    put_u64(entry, span.first);
    put_u64(entry, span.second);
    write(record(kSummaryOffset, entry));
  }
  // The footer's CRC covers the summary through the footer's own summary_offset_start field.
  std::vector<std::uint8_t> footer;
  put_u8(footer, kFooter);
  put_u64(footer, 8 + 8 + 4);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  write(footer);
  std::vector<std::uint8_t> crc;
  put_u32(crc, summary_crc_);
  write(crc);
  write(kMagic.data(), kMagic.size());

  std::FILE* file = file_;
  file_ = nullptr;
  errno = 0;
  const bool flushed = std::fflush(file) == 0;
  const int flush_error = errno;
  if (std::fclose(file) != 0 || !flushed) {
    error_ = !flushed && flush_error != 0 ? flush_error : errno != 0 ? errno : EIO;
    throw OutputError(path_, error_);
  }
}

}  // namespace trellis
