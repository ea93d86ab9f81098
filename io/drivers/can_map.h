// A CAN side stick described by data, not code: which frames carry the stick's position (and buttons), which
// frames carry what it should follow (target position and stiffness), and for every signal its byte offset,
// size, byte order, signedness and scaling. Loaded once from a YAML "message map" (format in docs/deploy.md,
// "Hardware drivers"; example io/drivers/maps/side_stick_example.yaml); decoding and encoding are pure and
// allocate nothing. Error frames (SocketCAN's CAN_ERR_FLAG) are decoded here too.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace trellis::drivers::can {

// Where a value sits in a frame's data: `size` bytes from `byte` (little or big endian, signed or unsigned), or a
// single bit (`bit` >= 0) of `byte`. physical = raw * scale + offset.
struct SignalLayout {
  int byte = 0;
  int size = 2;  // 1..8 bytes
  int bit = -1;  // >= 0: a one-bit flag, bit 0 = least significant bit of `byte`
  bool big_endian = false;
  bool is_signed = true;
  double scale = 1.0;
  double offset = 0.0;
  int end() const noexcept { return byte + (bit >= 0 ? 1 : size); }  // one past the last byte used
};

// The raw value of a signal (sign-extended when signed) and its physical value. false when the frame is too
// short for it.
bool decode_raw(const std::uint8_t* data, int dlc, const SignalLayout& s, std::int64_t& raw) noexcept;
std::optional<double> decode(const std::uint8_t* data, int dlc, const SignalLayout& s) noexcept;
// Writes round((physical - offset) / scale), clamped to what the field holds (a flag: 1 when physical != 0).
// Returns false when it had to clamp or the value was not finite (then 0 is written).
bool encode(double physical, const SignalLayout& s, std::uint8_t* data) noexcept;
// Writes a raw value (constants of a frame), clamped to the field.
bool encode_raw(std::int64_t raw, const SignalLayout& s, std::uint8_t* data) noexcept;

// What the driver reads from the stick, and what it writes.
enum class RxSignal : std::uint8_t { pitch, roll, deadman, estop, fault };
enum class TxSignal : std::uint8_t { pitch_target, roll_target, pitch_stiffness, roll_stiffness, enable, counter };
inline constexpr int kRxSignals = 5;
inline constexpr int kTxSignals = 6;
const char* to_string(RxSignal s) noexcept;
const char* to_string(TxSignal s) noexcept;

struct RxFrame {
  std::string name;
  std::uint32_t id = 0;
  bool extended = false;
  int min_dlc = 0;  // shorter frames are rejected as truncated (default: the end of the last signal)
  std::vector<std::pair<RxSignal, SignalLayout>> signals;
};

struct TxConstant {
  SignalLayout layout;
  std::int64_t value = 0;
};

struct TxFrame {
  std::string name;
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;
  std::vector<std::pair<TxSignal, SignalLayout>> signals;
  std::vector<TxConstant> constants;
};

struct MessageMap {
  std::string description;
  std::vector<RxFrame> receive;
  std::vector<TxFrame> send;
  // Which signals the map provides (pitch and roll are required).
  bool has(RxSignal s) const noexcept;
  bool has(TxSignal s) const noexcept;
};

// Thrown by the loaders with "file:line:column: what" (the block turns it into a ParamError).
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

MessageMap parse_message_map(const YAML::Node& root, const std::string& file);
MessageMap load_message_map(const std::string& path);

// The CAN id as SocketCAN carries it (with CAN_EFF_FLAG for extended ids).
canid_t socket_id(std::uint32_t id, bool extended) noexcept;

// ---- decoding received frames ---------------------------------------------------------------------------------

enum class FrameVerdict : std::uint8_t { accepted, unknown_id, truncated, out_of_range, remote, error_frame };

struct StickReading {
  double pitch = 0.0, roll = 0.0;
  bool deadman = false, estop = false, fault = false;
};

// Decodes one frame into `reading` (only the signals it carries change) and says which receive frame it was
// (`index`). A position beyond 1 + tolerance in magnitude rejects the frame (out_of_range); within it the value
// is clamped to [-1, 1]. Error and remote frames are reported as such and change nothing.
FrameVerdict decode_frame(const can_frame& f, const MessageMap& map, double tolerance, StickReading& reading,
                          int& index) noexcept;

// ---- error frames ---------------------------------------------------------------------------------------------

struct BusErrors {
  bool bus_off = false;
  bool restarted = false;  // the controller left bus-off
  bool tx_timeout = false;
  bool no_ack = false;         // nobody acknowledged our frames (stick unplugged or unpowered)
  bool error_passive = false;  // rx or tx error counter above 127
  bool error_warning = false;  // above 96
  bool back_to_active = false;
  bool overflow = false;  // controller rx/tx buffer overflow
  bool protocol = false;  // protocol violation / bus error
  bool lost_arbitration = false;
};
// Decodes an error frame (can_id & CAN_ERR_FLAG); false for other frames.
bool decode_error_frame(const can_frame& f, BusErrors& out) noexcept;

// The command the driver sends: fills `out` from the frame layout and the values. Returns false when a value had
// to be clamped (or was not finite).
struct CommandValues {
  double pitch_target = 0.0, roll_target = 0.0;
  double pitch_stiffness = 0.0, roll_stiffness = 0.0;
  bool enable = false;
  std::uint64_t counter = 0;
};
bool encode_command(const TxFrame& frame, const CommandValues& v, can_frame& out) noexcept;

}  // namespace trellis::drivers::can
