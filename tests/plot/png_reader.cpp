#include "tests/plot/png_reader.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace trellis::plot::test_support {
namespace {

const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::vector<std::uint8_t> inflate_all(const std::vector<std::uint8_t>& compressed, std::size_t expected) {
  std::vector<std::uint8_t> out(expected);
  uLongf size = static_cast<uLongf>(expected);
  const int status = uncompress(out.data(), &size, compressed.data(), static_cast<uLong>(compressed.size()));
  if (status != Z_OK || size != expected) {
    throw std::runtime_error("PNG reader: inflate failed (status " + std::to_string(status) + ", " +
                             std::to_string(size) + " of " + std::to_string(expected) + " bytes)");
  }
  return out;
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::uint32_t big_endian_u32(const std::uint8_t* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) | (std::uint32_t{bytes[2]} << 8) |
         std::uint32_t{bytes[3]};
}

std::vector<PngChunk> read_chunks(const std::vector<std::uint8_t>& png) {
  if (png.size() < 8 || !std::equal(std::begin(kSignature), std::end(kSignature), png.begin())) {
    throw std::runtime_error("PNG reader: bad signature");
  }
  std::vector<PngChunk> chunks;
  std::size_t at = 8;
  while (at < png.size()) {
    if (at + 12 > png.size()) throw std::runtime_error("PNG reader: truncated chunk header");
    const std::uint32_t length = big_endian_u32(&png[at]);
    if (at + 12 + length > png.size()) throw std::runtime_error("PNG reader: truncated chunk data");
    PngChunk chunk;
    chunk.type.assign(reinterpret_cast<const char*>(&png[at + 4]), 4);
    chunk.data.assign(png.begin() + static_cast<std::ptrdiff_t>(at + 8),
                      png.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
    chunk.stored_crc = big_endian_u32(&png[at + 8 + length]);
    chunk.computed_crc = static_cast<std::uint32_t>(crc32(0L, &png[at + 4], static_cast<uInt>(length + 4)));
    chunks.push_back(std::move(chunk));
    at += 12 + length;
  }
  return chunks;
}

Image decode_png(const std::vector<std::uint8_t>& png) {
  const std::vector<PngChunk> chunks = read_chunks(png);
  if (chunks.empty() || chunks.front().type != "IHDR" || chunks.front().data.size() != 13) {
    throw std::runtime_error("PNG reader: IHDR missing");
  }
  std::vector<std::uint8_t> compressed;
  for (const PngChunk& chunk : chunks) {
    if (chunk.stored_crc != chunk.computed_crc)
      throw std::runtime_error("PNG reader: CRC mismatch in " + chunk.type);
    if (chunk.type == "IDAT") compressed.insert(compressed.end(), chunk.data.begin(), chunk.data.end());
  }
  const std::vector<std::uint8_t>& header = chunks.front().data;
  const int width = static_cast<int>(big_endian_u32(&header[0]));
  const int height = static_cast<int>(big_endian_u32(&header[4]));
  if (header[8] != 8 || header[9] != 6 || header[12] != 0) {
    throw std::runtime_error("PNG reader: only 8-bit RGBA without interlace is supported");
  }
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  const std::vector<std::uint8_t> raw = inflate_all(compressed, (stride + 1) * static_cast<std::size_t>(height));

  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* line = &raw[static_cast<std::size_t>(y) * (stride + 1)];
    const int filter = line[0];
    std::uint8_t* out = image.pixel(0, y);
    const std::uint8_t* above = y > 0 ? image.pixel(0, y - 1) : nullptr;
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= 4 ? out[i - 4] : 0;
      const int b = above ? above[i] : 0;
      const int c = (above && i >= 4) ? above[i - 4] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: predictor = paeth(a, b, c); break;
        default: throw std::runtime_error("PNG reader: bad filter type " + std::to_string(filter));
      }
      out[i] = static_cast<std::uint8_t>(line[1 + i] + predictor);
    }
  }
  return image;
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

}  // namespace trellis::plot::test_support
