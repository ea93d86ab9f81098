#include "io/drivers/xsens.h"

#include <cmath>
#include <cstring>
#include <numbers>

namespace trellis::drivers::xsens {
namespace {

std::uint32_t be32(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}

std::uint64_t be64(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint64_t>(be32(p)) << 32) | be32(p + 4);
}

float float32_at(const std::uint8_t* p) noexcept {
  const std::uint32_t u = be32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

double float64_at(const std::uint8_t* p) noexcept {
  const std::uint64_t u = be64(p);
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

// Reads n numbers of the packet's precision; false for fixed-point formats or a wrong size.
bool read_reals(const std::uint8_t* p, std::size_t size, int precision, int n, double* out,
                bool& unsupported) noexcept {
  if (precision == 0) {
    if (size != static_cast<std::size_t>(4 * n)) return false;
    for (int i = 0; i < n; ++i) out[i] = float32_at(p + 4 * i);
    return true;
  }
  if (precision == 3) {
    if (size != static_cast<std::size_t>(8 * n)) return false;
    for (int i = 0; i < n; ++i) out[i] = float64_at(p + 8 * i);
    return true;
  }
  unsupported = true;  // fp12.20 / fp16.32: configure the device for float32 or float64
  return true;
}

double wrap(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

std::uint8_t message_checksum(std::uint8_t mid, std::span<const std::uint8_t> data) noexcept {
  unsigned sum = kBusId + mid;
  if (data.size() >= 0xFF) {
    sum += 0xFF + ((data.size() >> 8) & 0xFF) + (data.size() & 0xFF);
  } else {
    sum += static_cast<unsigned>(data.size());
  }
  for (const std::uint8_t b : data) sum += b;
  return static_cast<std::uint8_t>((0x100u - (sum & 0xFFu)) & 0xFFu);
}

std::size_t build_message(std::uint8_t mid, std::span<const std::uint8_t> data,
                          std::span<std::uint8_t> out) noexcept {
  const bool ext = data.size() >= 0xFF;
  const std::size_t total = (ext ? 6 : 4) + data.size() + 1;
  if (total > out.size() || data.size() > MessageAssembler::kMaxData) return 0;
  std::size_t i = 0;
  out[i++] = kPreamble;
  out[i++] = kBusId;
  out[i++] = mid;
  if (ext) {
    out[i++] = 0xFF;
    out[i++] = static_cast<std::uint8_t>(data.size() >> 8);
    out[i++] = static_cast<std::uint8_t>(data.size() & 0xFF);
  } else {
    out[i++] = static_cast<std::uint8_t>(data.size());
  }
  for (const std::uint8_t b : data) out[i++] = b;
  out[i++] = message_checksum(mid, data);
  return i;
}

void MessageAssembler::drop(std::size_t k) noexcept {
  if (k >= have_) {
    have_ = 0;
    return;
  }
  std::memmove(buffer_.data(), buffer_.data() + k, have_ - k);
  have_ -= k;
}

PacketError parse_mtdata2(std::span<const std::uint8_t> data, Orientation& out) noexcept {
  out = Orientation{};
  std::size_t i = 0;
  while (i < data.size()) {
    if (data.size() - i < 3) return PacketError::truncated;
    const std::uint16_t xdi = static_cast<std::uint16_t>((data[i] << 8) | data[i + 1]);
    const std::size_t size = data[i + 2];
    i += 3;
    if (data.size() - i < size) return PacketError::truncated;
    const std::uint8_t* p = data.data() + i;
    const std::uint16_t type = xdi & 0xFFF0;
    const int precision = xdi & 0x3;
    const int frame = (xdi >> 2) & 0x3;
    if (type == kXdiQuaternion) {
      double q[4];
      bool unsupported = false;
      if (!read_reals(p, size, precision, 4, q, unsupported)) return PacketError::bad_size;
      if (unsupported) {
        out.unsupported_format = true;
      } else {
        for (int k = 0; k < 4; ++k) out.q[k] = q[k];
        out.has_quaternion = true;
        out.frame = static_cast<Frame>(frame);
      }
    } else if (type == kXdiEulerAngles) {
      double e[3];
      bool unsupported = false;
      if (!read_reals(p, size, precision, 3, e, unsupported)) return PacketError::bad_size;
      if (unsupported) {
        out.unsupported_format = true;
      } else {
        out.roll_deg = e[0];
        out.pitch_deg = e[1];
        out.yaw_deg = e[2];
        out.has_euler = true;
        if (!out.has_quaternion) out.frame = static_cast<Frame>(frame);
      }
    } else if (xdi == kXdiStatusWord) {
      if (size != 4) return PacketError::bad_size;
      out.status = be32(p);
      out.has_status = true;
    } else if (xdi == kXdiPacketCounter) {
      if (size != 2) return PacketError::bad_size;
      out.counter = static_cast<std::uint16_t>((p[0] << 8) | p[1]);
      out.has_counter = true;
    }
    i += size;
  }
  return PacketError::none;
}

std::optional<double> enu_yaw(const Orientation& o) noexcept {
  double yaw = 0.0;
  if (o.has_quaternion) {
    const double w = o.q[0], x = o.q[1], y = o.q[2], z = o.q[3];
    const double n2 = w * w + x * x + y * y + z * z;
    if (!(n2 > 1e-6) || !std::isfinite(n2)) return std::nullopt;
    // ZYX yaw of the rotation sensor -> reference: atan2(R10, R00), valid for any quaternion norm.
    yaw = std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z);
  } else if (o.has_euler) {
    if (!std::isfinite(o.yaw_deg)) return std::nullopt;
    yaw = o.yaw_deg * std::numbers::pi / 180.0;
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(yaw)) return std::nullopt;
  switch (o.frame) {
    case Frame::enu:
      return wrap(yaw);
    case Frame::ned:
      return wrap(0.5 * std::numbers::pi - yaw);
    case Frame::nwu:
      return wrap(yaw + 0.5 * std::numbers::pi);
  }
  return std::nullopt;
}

}  // namespace trellis::drivers::xsens
