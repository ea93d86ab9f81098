// Fuzz target: bytes as an Xsens MTi sends them, into drivers::xsens::MessageAssembler; every MTData2 message it
// delivers goes through parse_mtdata2 and enu_yaw. The whole input is also decoded as one MTData2 payload, which
// reaches the packet parser without needing a valid checksum. Promises checked: a delivered message fits the
// protocol's length limit, and a yaw is finite and within [-pi, pi].
#include <cmath>
#include <numbers>

#include "fuzz/fuzz_entries.h"
#include "fuzz/support.h"
#include "io/drivers/xsens.h"

namespace trellis::fuzz {
namespace {

namespace xsens = drivers::xsens;

void decode_payload(std::span<const std::uint8_t> payload) {
  xsens::Orientation o;
  if (xsens::parse_mtdata2(payload, o) != xsens::PacketError::none) return;
  if (const auto yaw = xsens::enu_yaw(o)) {
    require(std::isfinite(*yaw) && std::abs(*yaw) <= std::numbers::pi + 1e-9, "yaw finite and wrapped");
  }
}

}  // namespace

int fuzz_xsens(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  decode_payload(bytes);

  xsens::MessageAssembler assembler;
  // Two reads, as a serial port splits a stream: the assembler must carry a message across them.
  const std::size_t half = size / 2;
  for (const auto part : {bytes.first(half), bytes.subspan(half)}) {
    assembler.feed(part, [](std::uint8_t mid, std::span<const std::uint8_t> payload) {
      require(payload.size() <= xsens::MessageAssembler::kMaxData, "a message within the length limit");
      if (mid == xsens::kMidMtData2) decode_payload(payload);
    });
  }
  return 0;
}

}  // namespace trellis::fuzz
