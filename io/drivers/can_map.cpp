#include "io/drivers/can_map.h"

#include <linux/can/error.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <set>

#include "runtime/input_file.h"

namespace trellis::drivers::can {
namespace {

// Largest and smallest raw values of a field.
void raw_limits(const SignalLayout& s, std::int64_t& lo, std::int64_t& hi) noexcept {
  if (s.bit >= 0) {
    lo = 0;
    hi = 1;
    return;
  }
  const int bits = 8 * s.size;
  if (bits >= 64) {
    lo = s.is_signed ? std::numeric_limits<std::int64_t>::min() : 0;
    hi = std::numeric_limits<std::int64_t>::max();
    return;
  }
  if (s.is_signed) {
    lo = -(std::int64_t{1} << (bits - 1));
    hi = (std::int64_t{1} << (bits - 1)) - 1;
  } else {
    lo = 0;
    hi = (std::int64_t{1} << bits) - 1;
  }
}

void put_raw(std::int64_t raw, const SignalLayout& s, std::uint8_t* data) noexcept {
  if (s.bit >= 0) {
    const std::uint8_t mask = static_cast<std::uint8_t>(1u << s.bit);
    data[s.byte] = static_cast<std::uint8_t>(raw != 0 ? (data[s.byte] | mask) : (data[s.byte] & ~mask));
    return;
  }
  const auto u = static_cast<std::uint64_t>(raw);
  for (int k = 0; k < s.size; ++k) {
    const int at = s.big_endian ? s.byte + s.size - 1 - k : s.byte + k;
    data[at] = static_cast<std::uint8_t>((u >> (8 * k)) & 0xffu);
  }
}

// ---- YAML ----

std::string where(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
}

[[noreturn]] void fail(const YAML::Node& n, const std::string& file, const std::string& what) {
  throw MapError(where(n, file) + what);
}

void check_keys(const YAML::Node& n, const std::string& file, const std::set<std::string>& allowed,
                const std::string& what) {
  if (!n.IsMap()) fail(n, file, what + " must be a map");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(it->first, file, "unknown key '" + k + "' in " + what + " (expected one of: " + list + ")");
    }
  }
}

long long integer_of(const YAML::Node& n, const std::string& file, long long lo, long long hi,
                     const std::string& what) {
  if (!n.IsScalar()) fail(n, file, what + " must be an integer");
  const std::string s = n.Scalar();
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used, 0);  // 0x.. hexadecimal, 0.. octal is not wanted: reject leading zeros below
  } catch (const std::exception&) {
    fail(n, file, what + " must be an integer, found '" + s + "'");
  }
  if (used != s.size()) fail(n, file, what + " must be an integer, found '" + s + "'");
  if (s.size() > 1 && s[0] == '0' && s[1] != 'x' && s[1] != 'X')
    fail(n, file, what + ": write decimal or 0x.. hexadecimal, not '" + s + "'");
  if (v < lo || v > hi)
    fail(n, file, what + " = " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

double real_of(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar()) fail(n, file, what + " must be a number");
  double v = 0.0;
  try {
    std::size_t used = 0;
    v = std::stod(n.Scalar(), &used);
    if (used != n.Scalar().size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    fail(n, file, what + " must be a number, found '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(n, file, what + " must be finite");
  return v;
}

bool bool_of(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar()) fail(n, file, what + " must be true or false");
  const std::string& s = n.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  fail(n, file, what + " must be true or false, found '" + s + "'");
}

SignalLayout layout_of(const YAML::Node& n, const std::string& file, const std::string& what, bool allow_value) {
  std::set<std::string> keys = {"byte", "size", "bit", "endian", "signed", "scale", "offset"};
  if (allow_value) keys = {"byte", "size", "bit", "endian", "signed", "value"};
  check_keys(n, file, keys, what);
  SignalLayout s;
  if (!n["byte"]) fail(n, file, what + " needs 'byte' (offset of its first byte in the frame, 0..7)");
  s.byte = static_cast<int>(integer_of(n["byte"], file, 0, 7, what + ".byte"));
  if (n["bit"]) {
    if (n["size"]) fail(n["size"], file, what + ": give 'bit' (a one-bit flag) or 'size' (bytes), not both");
    s.bit = static_cast<int>(integer_of(n["bit"], file, 0, 7, what + ".bit"));
    s.is_signed = false;
  } else {
    s.size = n["size"] ? static_cast<int>(integer_of(n["size"], file, 1, 8, what + ".size")) : 2;
    if (s.byte + s.size > 8)
      fail(n, file,
           what + ": bytes " + std::to_string(s.byte) + ".." + std::to_string(s.byte + s.size - 1) +
               " do not fit in 8 data bytes");
  }
  if (n["endian"]) {
    const std::string e = n["endian"].Scalar();
    if (e == "big") {
      s.big_endian = true;
    } else if (e != "little") {
      fail(n["endian"], file, what + ".endian must be 'little' or 'big', found '" + e + "'");
    }
  }
  if (n["signed"]) {
    s.is_signed = bool_of(n["signed"], file, what + ".signed");
    if (s.bit >= 0 && s.is_signed) fail(n["signed"], file, what + ": a one-bit flag is unsigned");
  }
  if (!allow_value) {
    if (n["scale"]) s.scale = real_of(n["scale"], file, what + ".scale");
    if (s.scale == 0.0) fail(n["scale"], file, what + ".scale must not be 0");
    if (n["offset"]) s.offset = real_of(n["offset"], file, what + ".offset");
  }
  return s;
}

struct Ids {
  std::uint32_t id;
  bool extended;
};

Ids id_of(const YAML::Node& frame, const std::string& file, const std::string& what) {
  if (!frame["id"]) fail(frame, file, what + " needs 'id'");
  const bool ext = frame["extended"] ? bool_of(frame["extended"], file, what + ".extended") : false;
  const auto id = static_cast<std::uint32_t>(
      integer_of(frame["id"], file, 0, ext ? CAN_EFF_MASK : CAN_SFF_MASK,
                 what + ".id" + (ext ? " (29-bit)" : " (11-bit; set extended: true for 29-bit ids)")));
  return {id, ext};
}

// Bytes/bits a layout occupies, as a 64-bit mask over the 8 data bytes.
std::uint64_t bits_of(const SignalLayout& s) {
  if (s.bit >= 0) return std::uint64_t{1} << (8 * s.byte + s.bit);
  std::uint64_t m = 0;
  for (int b = 8 * s.byte; b < 8 * (s.byte + s.size); ++b) m |= std::uint64_t{1} << b;
  return m;
}

template <class E, int N>
E signal_named(const YAML::Node& key, const std::string& file, const char* kind) {
  const std::string name = key.Scalar();
  std::string list;
  for (int i = 0; i < N; ++i) {
    if (name == to_string(static_cast<E>(i))) return static_cast<E>(i);
    list += (i ? ", " : "") + std::string(to_string(static_cast<E>(i)));
  }
  fail(key, file, std::string("unknown ") + kind + " signal '" + name + "' (expected one of: " + list + ")");
}

}  // namespace

bool decode_raw(const std::uint8_t* data, int dlc, const SignalLayout& s, std::int64_t& raw) noexcept {
  if (s.end() > dlc) return false;
  if (s.bit >= 0) {
    raw = (data[s.byte] >> s.bit) & 1;
    return true;
  }
  std::uint64_t u = 0;
  for (int k = 0; k < s.size; ++k) {
    const int at = s.big_endian ? s.byte + s.size - 1 - k : s.byte + k;
    u |= static_cast<std::uint64_t>(data[at]) << (8 * k);
  }
  if (s.is_signed && s.size < 8 && (u >> (8 * s.size - 1)) & 1u) u |= ~std::uint64_t{0} << (8 * s.size);
  raw = static_cast<std::int64_t>(u);
  return true;
}

std::optional<double> decode(const std::uint8_t* data, int dlc, const SignalLayout& s) noexcept {
  std::int64_t raw = 0;
  if (!decode_raw(data, dlc, s, raw)) return std::nullopt;
  const double r =
      s.is_signed || s.bit >= 0 ? static_cast<double>(raw) : static_cast<double>(static_cast<std::uint64_t>(raw));
  return r * s.scale + s.offset;
}

bool encode_raw(std::int64_t raw, const SignalLayout& s, std::uint8_t* data) noexcept {
  std::int64_t lo = 0, hi = 0;
  raw_limits(s, lo, hi);
  const std::int64_t c = std::clamp(raw, lo, hi);
  put_raw(c, s, data);
  return c == raw;
}

bool encode(double physical, const SignalLayout& s, std::uint8_t* data) noexcept {
  if (!std::isfinite(physical)) {
    put_raw(0, s, data);
    return false;
  }
  if (s.bit >= 0) {
    put_raw(physical != 0.0 ? 1 : 0, s, data);
    return true;
  }
  std::int64_t lo = 0, hi = 0;
  raw_limits(s, lo, hi);
  const double r = std::round((physical - s.offset) / s.scale);
  if (!std::isfinite(r)) {
    put_raw(0, s, data);
    return false;
  }
  const double c = std::clamp(r, static_cast<double>(lo), static_cast<double>(hi));
  put_raw(static_cast<std::int64_t>(c), s, data);
  return c == r;
}

const char* to_string(RxSignal s) noexcept {
  switch (s) {
    case RxSignal::pitch:
      return "pitch";
    case RxSignal::roll:
      return "roll";
    case RxSignal::deadman:
      return "deadman";
    case RxSignal::estop:
      return "estop";
    case RxSignal::fault:
      return "fault";
  }
  return "?";
}

const char* to_string(TxSignal s) noexcept {
  switch (s) {
    case TxSignal::pitch_target:
      return "pitch_target";
    case TxSignal::roll_target:
      return "roll_target";
    case TxSignal::pitch_stiffness:
      return "pitch_stiffness";
    case TxSignal::roll_stiffness:
      return "roll_stiffness";
    case TxSignal::enable:
      return "enable";
    case TxSignal::counter:
      return "counter";
  }
  return "?";
}

bool MessageMap::has(RxSignal s) const noexcept {
  for (const auto& f : receive)
    for (const auto& [k, l] : f.signals)
      if (k == s) return true;
  return false;
}

bool MessageMap::has(TxSignal s) const noexcept {
  for (const auto& f : send)
    for (const auto& [k, l] : f.signals)
      if (k == s) return true;
  return false;
}

canid_t socket_id(std::uint32_t id, bool extended) noexcept {
  return extended ? (id & CAN_EFF_MASK) | CAN_EFF_FLAG : id & CAN_SFF_MASK;
}

MessageMap parse_message_map(const YAML::Node& root, const std::string& file) {
  check_keys(root, file, {"description", "bitrate", "receive", "send"}, "the message map");
  MessageMap map;
  if (root["description"]) map.description = root["description"].Scalar();
  if (root["bitrate"]) (void)integer_of(root["bitrate"], file, 10000, 1000000, "bitrate");
  const YAML::Node rx = root["receive"];
  if (!rx || !rx.IsSequence() || rx.size() == 0)
    fail(rx ? rx : root, file, "'receive' lists the frames the stick sends (at least one, with pitch and roll)");
  std::set<canid_t> rx_ids, tx_ids;
  std::set<int> rx_seen;  // a received signal comes from one frame; a sent one may go out in several
  for (const YAML::Node& f : rx) {
    check_keys(f, file, {"name", "id", "extended", "min_dlc", "signals"}, "a receive frame");
    RxFrame frame;
    frame.name = f["name"] ? f["name"].Scalar() : "frame" + std::to_string(map.receive.size());
    const std::string what = "receive frame '" + frame.name + "'";
    const Ids ids = id_of(f, file, what);
    frame.id = ids.id;
    frame.extended = ids.extended;
    if (!rx_ids.insert(socket_id(frame.id, frame.extended)).second) fail(f["id"], file, what + ": id used twice");
    const YAML::Node sigs = f["signals"];
    if (!sigs || !sigs.IsMap() || sigs.size() == 0)
      fail(f, file, what + " needs 'signals' (a map of signal name to layout)");
    int end = 0;
    for (auto it = sigs.begin(); it != sigs.end(); ++it) {
      const RxSignal k = signal_named<RxSignal, kRxSignals>(it->first, file, "receive");
      if (!rx_seen.insert(static_cast<int>(k)).second)
        fail(it->first, file, std::string("signal '") + to_string(k) + "' appears twice");
      const SignalLayout l = layout_of(it->second, file, what + "." + to_string(k), false);
      end = std::max(end, l.end());
      frame.signals.emplace_back(k, l);
    }
    frame.min_dlc = f["min_dlc"] ? static_cast<int>(integer_of(f["min_dlc"], file, 0, 8, what + ".min_dlc")) : end;
    if (frame.min_dlc < end)
      fail(f["min_dlc"], file, what + ": min_dlc is smaller than the signals need (" + std::to_string(end) + ")");
    map.receive.push_back(std::move(frame));
  }
  if (!map.has(RxSignal::pitch) || !map.has(RxSignal::roll))
    fail(rx, file, "the receive frames must carry both 'pitch' and 'roll'");
  if (const YAML::Node tx = root["send"]) {
    if (!tx.IsSequence()) fail(tx, file, "'send' lists the frames sent to the stick");
    for (const YAML::Node& f : tx) {
      check_keys(f, file, {"name", "id", "extended", "dlc", "signals", "constants"}, "a send frame");
      TxFrame frame;
      frame.name = f["name"] ? f["name"].Scalar() : "frame" + std::to_string(map.send.size());
      const std::string what = "send frame '" + frame.name + "'";
      const Ids ids = id_of(f, file, what);
      frame.id = ids.id;
      frame.extended = ids.extended;
      if (!tx_ids.insert(socket_id(frame.id, frame.extended)).second)
        fail(f["id"], file, what + ": id used twice");
      frame.dlc = f["dlc"] ? static_cast<int>(integer_of(f["dlc"], file, 0, 8, what + ".dlc")) : 8;
      std::uint64_t used = 0;
      auto claim = [&](const SignalLayout& l, const YAML::Node& at, const std::string& name) {
        if (l.end() > frame.dlc)
          fail(at, file, name + " lies beyond the frame's dlc " + std::to_string(frame.dlc));
        if (used & bits_of(l)) fail(at, file, name + " overlaps another field of the frame");
        used |= bits_of(l);
      };
      if (const YAML::Node sigs = f["signals"]) {
        if (!sigs.IsMap()) fail(sigs, file, what + ".signals must be a map of signal name to layout");
        for (auto it = sigs.begin(); it != sigs.end(); ++it) {
          const TxSignal k = signal_named<TxSignal, kTxSignals>(it->first, file, "send");
          const SignalLayout l = layout_of(it->second, file, what + "." + to_string(k), false);
          claim(l, it->second, what + "." + to_string(k));
          frame.signals.emplace_back(k, l);
        }
      }
      if (const YAML::Node cs = f["constants"]) {
        if (!cs.IsSequence()) fail(cs, file, what + ".constants lists {byte, size, value} fields");
        for (const YAML::Node& c : cs) {
          TxConstant k;
          k.layout = layout_of(c, file, what + " constant", true);
          if (!c["value"]) fail(c, file, what + ": a constant needs 'value'");
          k.value = integer_of(c["value"], file, std::numeric_limits<std::int32_t>::min(),
                               std::numeric_limits<std::uint32_t>::max(), what + " constant value");
          std::uint8_t probe[8] = {};
          if (!encode_raw(k.value, k.layout, probe))
            fail(c["value"], file, what + ": the constant does not fit its field");
          claim(k.layout, c, what + " constant");
          frame.constants.push_back(k);
        }
      }
      if (frame.signals.empty() && frame.constants.empty()) fail(f, file, what + " carries nothing");
      map.send.push_back(std::move(frame));
    }
  }
  return map;
}

MessageMap load_message_map(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = read_input_file(path, why);
  if (!text) throw MapError("cannot read the message map: " + why);
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    throw MapError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                   ": YAML syntax: " + e.msg);
  }
  return parse_message_map(root, path);
}

FrameVerdict decode_frame(const can_frame& f, const MessageMap& map, double tolerance, StickReading& reading,
                          int& index) noexcept {
  index = -1;
  if (f.can_id & CAN_ERR_FLAG) return FrameVerdict::error_frame;
  if (f.can_id & CAN_RTR_FLAG) return FrameVerdict::remote;
  const bool ext = (f.can_id & CAN_EFF_FLAG) != 0;
  const std::uint32_t id = ext ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
  for (std::size_t i = 0; i < map.receive.size(); ++i) {
    const RxFrame& r = map.receive[i];
    if (r.id != id || r.extended != ext) continue;
    index = static_cast<int>(i);
    if (f.len > CAN_MAX_DLEN || f.len < r.min_dlc) return FrameVerdict::truncated;
    StickReading next = reading;
    for (const auto& [k, l] : r.signals) {
      const auto v = decode(f.data, f.len, l);
      if (!v) return FrameVerdict::truncated;
      switch (k) {
        case RxSignal::pitch:
        case RxSignal::roll:
          if (!(std::abs(*v) <= 1.0 + tolerance)) return FrameVerdict::out_of_range;
          (k == RxSignal::pitch ? next.pitch : next.roll) = std::clamp(*v, -1.0, 1.0);
          break;
        case RxSignal::deadman:
          next.deadman = *v != 0.0;
          break;
        case RxSignal::estop:
          next.estop = *v != 0.0;
          break;
        case RxSignal::fault:
          next.fault = *v != 0.0;
          break;
      }
    }
    reading = next;
    return FrameVerdict::accepted;
  }
  return FrameVerdict::unknown_id;
}

bool decode_error_frame(const can_frame& f, BusErrors& out) noexcept {
  out = BusErrors{};
  if (!(f.can_id & CAN_ERR_FLAG)) return false;
  const canid_t c = f.can_id & CAN_ERR_MASK;
  const std::uint8_t ctrl = f.len > 1 ? f.data[1] : 0;
  out.bus_off = (c & CAN_ERR_BUSOFF) != 0;
  out.restarted = (c & CAN_ERR_RESTARTED) != 0;
  out.tx_timeout = (c & CAN_ERR_TX_TIMEOUT) != 0;
  out.no_ack = (c & CAN_ERR_ACK) != 0;
  out.lost_arbitration = (c & CAN_ERR_LOSTARB) != 0;
  out.protocol = (c & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) != 0;
  if (c & CAN_ERR_CRTL) {
    out.overflow = (ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
    out.error_warning = (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    out.error_passive = (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
#ifdef CAN_ERR_CRTL_ACTIVE
    out.back_to_active = (ctrl & CAN_ERR_CRTL_ACTIVE) != 0;
#endif
  }
  return true;
}

bool encode_command(const TxFrame& frame, const CommandValues& v, can_frame& out) noexcept {
  std::memset(&out, 0, sizeof out);
  out.can_id = socket_id(frame.id, frame.extended);
  out.len = static_cast<std::uint8_t>(frame.dlc);
  bool exact = true;
  for (const TxConstant& c : frame.constants) exact &= encode_raw(c.value, c.layout, out.data);
  for (const auto& [k, l] : frame.signals) {
    switch (k) {
      case TxSignal::pitch_target:
        exact &= encode(v.pitch_target, l, out.data);
        break;
      case TxSignal::roll_target:
        exact &= encode(v.roll_target, l, out.data);
        break;
      case TxSignal::pitch_stiffness:
        exact &= encode(v.pitch_stiffness, l, out.data);
        break;
      case TxSignal::roll_stiffness:
        exact &= encode(v.roll_stiffness, l, out.data);
        break;
      case TxSignal::enable:
        exact &= encode(v.enable ? 1.0 : 0.0, l, out.data);
        break;
      case TxSignal::counter: {
        // A rolling counter wraps at the field's width.
        const int bits = l.bit >= 0 ? 1 : 8 * l.size;
        const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
        put_raw(static_cast<std::int64_t>(v.counter & mask), l, out.data);
        break;
      }
    }
  }
  return exact;
}

}  // namespace trellis::drivers::can
