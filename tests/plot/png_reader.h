#pragma once
// Test-side PNG reading, written against the PNG specification rather than the encoder: chunk parsing with CRC
// checks, zlib inflate and scanline unfiltering for 8-bit RGBA images.

#include <cstdint>
#include <string>
#include <vector>

#include "io/plot/image.h"

namespace trellis::plot::test_support {

struct PngChunk {
  std::string type;
  std::vector<std::uint8_t> data;
  std::uint32_t stored_crc = 0;
  std::uint32_t computed_crc = 0;  // CRC-32 of type and data
};

// Throws std::runtime_error on a bad signature or a truncated chunk.
std::vector<PngChunk> read_chunks(const std::vector<std::uint8_t>& png);

// Decodes an 8-bit RGBA, non-interlaced PNG. Throws std::runtime_error on CRC mismatch or anything unsupported.
Image decode_png(const std::vector<std::uint8_t>& png);

std::vector<std::uint8_t> read_file(const std::string& path);

std::uint32_t big_endian_u32(const std::uint8_t* bytes);

}  // namespace trellis::plot::test_support
