#pragma once
// PNG encoding of an RGBA8 image: 8-bit truecolour with alpha, no interlace, one IDAT chunk, zlib deflate.
// The output depends only on the pixels (no time stamps or other metadata), so equal images give equal bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "io/plot/image.h"

namespace trellis::plot {

// Throws std::invalid_argument for an empty image or a pixel buffer whose size does not match width * height * 4.
std::vector<std::uint8_t> encode_png(const Image& image);

// Encodes and writes the file (through PATH.partial, renamed once whole); throws std::runtime_error naming the
// file and the OS error when it cannot be written.
void write_png_file(const Image& image, const std::string& path);

}  // namespace trellis::plot
