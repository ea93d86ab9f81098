// The Xsens MT binary protocol (Xbus, "MT Low Level Communication Protocol", MTi 1/10/100/600 series) as far
// as a heading needs it: message framing with its checksum, and the MTData2 packets that carry orientation
// (quaternion or Euler angles, in ENU, NED or NWU) and the status word. Pure, no allocation.
//
// Message: 0xFA (preamble), 0xFF (bus id), MID, LEN (0xFF: two more bytes, big endian), LEN data bytes, checksum
// such that BID + MID + LEN bytes + data + checksum = 0 (mod 256). MTData2 (MID 0x36): a sequence of packets
// [XDI (2 bytes, big endian), size (1 byte), data]; every number is big endian. XDI = data type | precision
// (bits 0-1: 0 float32, 1 fp12.20, 2 fp16.32, 3 float64) | coordinate system (bits 2-3: 0 ENU, 1 NED, 2 NWU).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace trellis::drivers::xsens {

inline constexpr std::uint8_t kPreamble = 0xFA;
inline constexpr std::uint8_t kBusId = 0xFF;
inline constexpr std::uint8_t kMidMtData2 = 0x36;
inline constexpr std::uint8_t kMidError = 0x42;
inline constexpr std::uint16_t kXdiPacketCounter = 0x1020;
inline constexpr std::uint16_t kXdiSampleTimeFine = 0x1060;
inline constexpr std::uint16_t kXdiQuaternion = 0x2010;
inline constexpr std::uint16_t kXdiEulerAngles = 0x2030;
inline constexpr std::uint16_t kXdiStatusWord = 0xE020;
inline constexpr std::uint32_t kStatusFilterValid = 1u << 1;

// Checksum byte of a message with these header fields and data (what makes the sum zero).
std::uint8_t message_checksum(std::uint8_t mid, std::span<const std::uint8_t> data) noexcept;
// A whole message (preamble to checksum) into `out`; returns its length (0 when it does not fit).
std::size_t build_message(std::uint8_t mid, std::span<const std::uint8_t> data,
                          std::span<std::uint8_t> out) noexcept;

// Cuts the byte stream into messages with a valid checksum. Noise before a preamble is skipped and counted; a
// message whose checksum fails is counted and the search resumes one byte after its preamble (so a real message
// that started inside it is found).
class MessageAssembler {
 public:
  static constexpr std::size_t kMaxData = 2048;  // extended length limit of the protocol
  struct Counts {
    std::uint64_t messages = 0;
    std::uint64_t bad_checksum = 0;
    std::uint64_t garbage_bytes = 0;
    std::uint64_t oversized = 0;  // a length beyond kMaxData
  };

  // on_message(std::uint8_t mid, std::span<const std::uint8_t> data) for every good message.
  template <class OnMessage>
  int feed(std::span<const std::uint8_t> bytes, OnMessage&& on_message) {
    int n = 0;
    for (const std::uint8_t b : bytes) {
      if (have_ == buffer_.size()) drop(1);  // cannot happen with kMaxData framing, but stay bounded
      buffer_[have_++] = b;
      n += scan(on_message);
    }
    return n;
  }
  void reset() noexcept { have_ = 0; }
  const Counts& counts() const noexcept { return counts_; }

 private:
  template <class OnMessage>
  int scan(OnMessage& on_message) {
    int n = 0;
    for (;;) {
      // Align to a preamble followed by the bus id.
      std::size_t skip = 0;
      while (skip < have_ && buffer_[skip] != kPreamble) ++skip;
      if (skip > 0) {
        counts_.garbage_bytes += skip;
        drop(skip);
      }
      if (have_ < 2) return n;
      if (buffer_[1] != kBusId) {
        ++counts_.garbage_bytes;
        drop(1);
        continue;
      }
      if (have_ < 4) return n;
      std::size_t len = buffer_[3], header = 4;
      if (len == 0xFF) {
        if (have_ < 6) return n;
        len = (static_cast<std::size_t>(buffer_[4]) << 8) | buffer_[5];
        header = 6;
        if (len > kMaxData) {
          ++counts_.oversized;
          drop(1);
          continue;
        }
      }
      const std::size_t total = header + len + 1;
      if (have_ < total) return n;
      unsigned sum = 0;
      for (std::size_t i = 1; i < total; ++i) sum += buffer_[i];
      if ((sum & 0xFFu) != 0) {
        ++counts_.bad_checksum;
        drop(1);
        continue;
      }
      ++counts_.messages;
      on_message(buffer_[2], std::span<const std::uint8_t>(buffer_.data() + header, len));
      ++n;
      drop(total);
    }
  }
  void drop(std::size_t k) noexcept;

  std::array<std::uint8_t, 6 + kMaxData + 1> buffer_{};
  std::size_t have_ = 0;
  Counts counts_;
};

enum class Frame : std::uint8_t { enu = 0, ned = 1, nwu = 2 };

struct Orientation {
  bool has_quaternion = false;
  double q[4] = {1.0, 0.0, 0.0, 0.0};  // q0 (w), q1, q2, q3
  bool has_euler = false;
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  Frame frame = Frame::enu;
  bool has_status = false;
  std::uint32_t status = 0;
  bool has_counter = false;
  std::uint16_t counter = 0;
  bool unsupported_format = false;  // an orientation packet in fixed point (not decoded)
};

enum class PacketError : std::uint8_t { none, truncated, bad_size };

// Reads the packets of an MTData2 payload. Packets of other types are skipped by their size.
PacketError parse_mtdata2(std::span<const std::uint8_t> data, Orientation& out) noexcept;

// Yaw of the sensor's x axis as an ENU angle (counter-clockwise from east, rad, wrapped), from the quaternion
// when present, else from the Euler angles; nullopt when the packet had neither, or a zero quaternion.
// NED yaw psi (clockwise from north) is pi/2 - psi in ENU; NWU yaw (counter-clockwise from north) is psi + pi/2.
std::optional<double> enu_yaw(const Orientation& o) noexcept;

}  // namespace trellis::drivers::xsens
