#pragma once
// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final value 0xFFFFFFFF), the checksum MCAP
// records carry, as zlib's crc32() computes it.

#include <cstddef>
#include <cstdint>

namespace trellis {

// Continues `crc` (0 for a fresh checksum) over `size` bytes: crc32(crc32(0, a), b) == crc32(0, a + b).
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace trellis
