// Fuzz target: a CAN side stick's message map (YAML, as io/drivers/maps/side_stick_example.yaml), then frames
// decoded and commands encoded with it. The input is the map's text, optionally followed by a NUL byte and raw
// frames of 13 bytes each (CAN id, 4 bytes little endian with SocketCAN's flags; length; 8 data bytes). Without
// frames, every receive frame of the map is decoded with a few fixed payloads and lengths. A map may be rejected
// only with MapError (the block turns it into a ParamError). Promises checked: an accepted frame gives a finite
// pitch and roll in [-1, 1]; an encoded command keeps its length within CAN's 8 bytes.
#include <linux/can.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "fuzz/fuzz_entries.h"
#include "fuzz/support.h"
#include "io/drivers/can_map.h"

namespace trellis::fuzz {
namespace {

namespace can = drivers::can;

constexpr std::size_t kMaxBytes = 16 * 1024;
constexpr std::size_t kFrameBytes = 13;

void decode_checked(const can_frame& f, const can::MessageMap& map, can::StickReading& reading) {
  int index = -1;
  if (can::decode_frame(f, map, 0.05, reading, index) == can::FrameVerdict::accepted) {
    require(index >= 0 && static_cast<std::size_t>(index) < map.receive.size(), "an accepted frame's index");
  }
  require(std::isfinite(reading.pitch) && std::abs(reading.pitch) <= 1.0, "pitch finite in [-1, 1]");
  require(std::isfinite(reading.roll) && std::abs(reading.roll) <= 1.0, "roll finite in [-1, 1]");
  can::BusErrors errors;
  can::decode_error_frame(f, errors);
}

void decode_fixed_frames(const can::MessageMap& map, can::StickReading& reading) {
  for (const can::RxFrame& r : map.receive) {
    for (const std::uint8_t fill : {0x00, 0x7F, 0x80, 0xFF}) {
      for (int len = 0; len <= CAN_MAX_DLEN; ++len) {
        can_frame f{};
        f.can_id = can::socket_id(r.id, r.extended);
        f.len = static_cast<std::uint8_t>(len);
        std::memset(f.data, fill, sizeof f.data);
        decode_checked(f, map, reading);
      }
    }
  }
}

void decode_raw_frames(std::span<const std::uint8_t> bytes, const can::MessageMap& map, can::StickReading& reading) {
  for (; bytes.size() >= kFrameBytes; bytes = bytes.subspan(kFrameBytes)) {
    can_frame f{};
    f.can_id = static_cast<canid_t>(bytes[0] | bytes[1] << 8 | bytes[2] << 16 | static_cast<canid_t>(bytes[3]) << 24);
    f.len = bytes[4];  // may exceed 8: a driver must not trust it
    std::memcpy(f.data, bytes.data() + 5, 8);
    decode_checked(f, map, reading);
  }
}

void encode_commands(const can::MessageMap& map) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const can::TxFrame& t : map.send) {
    for (const double x : {0.0, 0.5, -1.0, 1.0e300, -kInf, kNan}) {
      can::CommandValues v{x, -x, x, x, true, ~std::uint64_t{0}};
      can_frame out{};
      can::encode_command(t, v, out);
      require(out.len <= CAN_MAX_DLEN, "a command frame of at most 8 bytes");
    }
  }
}

}  // namespace

int fuzz_can_map(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxBytes) return 0;
  const auto* text_end = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t text_size = text_end ? static_cast<std::size_t>(text_end - data) : size;
  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), text_size));
  } catch (const YAML::Exception&) {
    return 0;  // load_message_map reports YAML syntax errors as MapError
  }
  can::MessageMap map;
  try {
    map = can::parse_message_map(root, "fuzz.yaml");
  } catch (const can::MapError&) {
    return 0;
  }
  can::StickReading reading;
  if (text_end) {
    decode_raw_frames(std::span<const std::uint8_t>(text_end + 1, size - text_size - 1), map, reading);
  } else {
    decode_fixed_frames(map, reading);
  }
  encode_commands(map);
  return 0;
}

}  // namespace trellis::fuzz
