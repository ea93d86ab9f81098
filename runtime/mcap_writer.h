#pragma once
// A small writer of MCAP files (the container of timestamped pub/sub messages that Foxglove Studio, PlotJuggler and
// rosbag2 read; specification: mcap.dev/spec). It writes:
//
//   magic, Header, the Schema and Channel records, then Chunks (uncompressed) of Message records, each Chunk
//   followed by one Message Index per channel in it; Data End (CRC of the data section); the summary section
//   (Schema, Channel, Statistics and Chunk Index records, grouped by opcode), Summary Offset records, Footer (CRC
//   of the summary) and magic again.
//
// All schemas and channels are added before the first message. Messages are copied into a chunk buffer allocated
// up front, so write_message() allocates nothing; a full chunk is written to the file in one go. Every write is
// checked: the first failure throws OutputError naming the file and the OS error, and nothing more is written.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace trellis {

struct McapLimits {
  std::size_t max_message_bytes = 4096;   // the largest message data write_message() will be given
  std::size_t chunk_bytes = 1 << 20;      // a chunk is written once its records reach this size
  std::size_t expected_chunks = 64;       // chunk index entries reserved up front (more only allocate)
};

class McapWriter {
 public:
  // Opens `path` and writes the magic and Header (profile "", library `library`); throws OutputError.
  McapWriter(const std::string& path, const std::string& library, const McapLimits& limits);
  ~McapWriter();  // closes the file without completing it when close() was not called (never throws)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1, in call order. Both throw std::logic_error after the first message.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);

  // One Message record; log_time is also the publish time. Throws OutputError when writing a full chunk fails,
  // std::length_error for data longer than McapLimits::max_message_bytes.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);

  // Writes the last chunk, Data End, the summary and the Footer, and closes the file; throws OutputError.
  void close();

  std::uint64_t message_count() const { return message_count_; }

 private:
  struct ChannelState {
    std::vector<std::uint8_t> record;  // the Channel record, written into the data section and the summary
    std::uint32_t sequence = 0;
    std::uint64_t messages = 0;
    std::uint64_t messages_in_chunk = 0;
  };
  struct IndexEntry {
    std::uint16_t channel;
    std::uint64_t log_time, offset;  // offset from the start of the chunk's records
  };

  void write(const std::uint8_t* data, std::size_t size);  // to the file, with the CRCs and the offset
  void write(const std::vector<std::uint8_t>& bytes) { write(bytes.data(), bytes.size()); }
  void write_chunk();
  void check_open() const;

  std::string path_;
  std::FILE* file_ = nullptr;
  int error_ = 0;
  McapLimits limits_;
  std::uint64_t offset_ = 0;       // bytes written so far
  std::uint32_t data_crc_ = 0;     // of every byte from the start of the file
  bool summary_started_ = false;
  std::uint32_t summary_crc_ = 0;  // of every byte from the start of the summary section

  std::vector<std::vector<std::uint8_t>> schemas_;  // Schema records
  std::vector<ChannelState> channels_;
  bool messages_started_ = false;

  std::vector<std::uint8_t> chunk_;  // the records of the open chunk
  std::vector<IndexEntry> entries_;  // its messages, in order
  std::vector<std::uint8_t> message_indexes_;  // the Message Index records after a chunk, rebuilt per chunk
  std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets_;  // (channel, file offset) of each
  std::vector<std::uint8_t> chunk_head_;  // the Chunk record up to its records
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::uint64_t chunk_messages_ = 0;
  std::vector<std::uint8_t> chunk_indexes_;  // Chunk Index records, for the summary
  std::uint32_t chunk_count_ = 0;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace trellis
