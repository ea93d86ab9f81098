#include "io/plot/png_encoder.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace trellis::plot {
namespace {

constexpr std::array<std::uint8_t, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr int kBytesPerPixel = 4;

void append_u32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

// A chunk is length, type, data, then the CRC-32 of type and data.
void append_chunk(std::vector<std::uint8_t>& out, std::string_view type, const std::vector<std::uint8_t>& data) {
  append_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_start = out.size();
  out.insert(out.end(), type.begin(), type.end());
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + type_start, static_cast<uInt>(out.size() - type_start));
  append_u32(out, static_cast<std::uint32_t>(crc));
}

std::uint8_t paeth(int left, int up, int up_left) {
  const int estimate = left + up - up_left;
  const int d_left = std::abs(estimate - left);
  const int d_up = std::abs(estimate - up);
  const int d_up_left = std::abs(estimate - up_left);
  if (d_left <= d_up && d_left <= d_up_left) return static_cast<std::uint8_t>(left);
  if (d_up <= d_up_left) return static_cast<std::uint8_t>(up);
  return static_cast<std::uint8_t>(up_left);
}

// Residual of one byte under PNG filter type Filter (0 None, 1 Sub, 2 Up, 3 Average, 4 Paeth), given the bytes
// to its left, above, and above-left (zero outside the image, as the standard prescribes).
template <int Filter>
std::uint8_t residual(int value, int left, int up, int up_left) {
  if constexpr (Filter == 0) return static_cast<std::uint8_t>(value);
  if constexpr (Filter == 1) return static_cast<std::uint8_t>(value - left);
  if constexpr (Filter == 2) return static_cast<std::uint8_t>(value - up);
  if constexpr (Filter == 3) return static_cast<std::uint8_t>(value - (left + up) / 2);
  if constexpr (Filter == 4) return static_cast<std::uint8_t>(value - paeth(left, up, up_left));
  return 0;
}

// Filters one row into `out` and returns the sum of the residuals read as signed bytes: the PNG specification's
// recommended heuristic for choosing a filter per row. One instantiation per filter keeps the inner loop simple.
template <int Filter>
unsigned long filter_row(const std::uint8_t* row, const std::uint8_t* previous, std::size_t length,
                         std::uint8_t* out) {
  unsigned long cost = 0;
  for (std::size_t i = 0; i < length; ++i) {
    const int left = i >= kBytesPerPixel ? row[i - kBytesPerPixel] : 0;
    const int up_left = i >= kBytesPerPixel ? previous[i - kBytesPerPixel] : 0;
    out[i] = residual<Filter>(row[i], left, previous[i], up_left);
    cost += static_cast<unsigned long>(std::abs(static_cast<int>(static_cast<std::int8_t>(out[i]))));
  }
  return cost;
}

using RowFilter = unsigned long (*)(const std::uint8_t*, const std::uint8_t*, std::size_t, std::uint8_t*);
constexpr std::array<RowFilter, 5> kRowFilters{filter_row<0>, filter_row<1>, filter_row<2>, filter_row<3>,
                                               filter_row<4>};

// Filtered scanlines, each prefixed by its filter type, the cheapest filter per row. Plots shrink several-fold
// compared with no filtering.
std::vector<std::uint8_t> filtered_scanlines(const Image& image) {
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * kBytesPerPixel;
  std::vector<std::uint8_t> out((row_bytes + 1) * static_cast<std::size_t>(image.height));
  const std::vector<std::uint8_t> zero_row(row_bytes, 0);
  std::vector<std::uint8_t> candidate(row_bytes);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.pixel(0, y);
    const std::uint8_t* previous = y > 0 ? image.pixel(0, y - 1) : zero_row.data();
    std::uint8_t* line = out.data() + (row_bytes + 1) * static_cast<std::size_t>(y);
    unsigned long best_cost = ~0UL;
    for (std::size_t type = 0; type < kRowFilters.size(); ++type) {
      const unsigned long cost = kRowFilters[type](row, previous, row_bytes, candidate.data());
      if (cost < best_cost) {
        best_cost = cost;
        line[0] = static_cast<std::uint8_t>(type);
        std::copy(candidate.begin(), candidate.end(), line + 1);
      }
    }
  }
  return out;
}

// Streams through deflate so that the output buffer grows with the result instead of being sized (and zeroed)
// for the worst case.
std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& raw) {
  z_stream stream{};
  if (deflateInit(&stream, 6) != Z_OK) throw std::runtime_error("PNG encoder: zlib deflateInit failed");
  std::vector<std::uint8_t> out;
  std::array<std::uint8_t, 1 << 16> buffer{};
  stream.next_in = const_cast<Bytef*>(raw.data());  // zlib's API is not const-correct; it does not write here
  stream.avail_in = static_cast<uInt>(raw.size());
  int status = Z_OK;
  while (status == Z_OK) {
    stream.next_out = buffer.data();
    stream.avail_out = static_cast<uInt>(buffer.size());
    status = deflate(&stream, Z_FINISH);
    out.insert(out.end(), buffer.data(), buffer.data() + (buffer.size() - stream.avail_out));
  }
  deflateEnd(&stream);
  if (status != Z_STREAM_END) {
    throw std::runtime_error("PNG encoder: zlib deflate failed with status " + std::to_string(status));
  }
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0) {
    throw std::invalid_argument("PNG encoder: image is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " pixels; PNG needs at least 1x1");
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4;
  if (image.rgba.size() != expected) {
    throw std::invalid_argument("PNG encoder: pixel buffer holds " + std::to_string(image.rgba.size()) +
                                " bytes, expected " + std::to_string(expected) + " for " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) + " RGBA");
  }

  std::vector<std::uint8_t> header;
  append_u32(header, static_cast<std::uint32_t>(image.width));
  append_u32(header, static_cast<std::uint32_t>(image.height));
  header.push_back(8);  // bit depth
  header.push_back(6);  // colour type: truecolour with alpha
  header.push_back(0);  // compression: deflate
  header.push_back(0);  // filter method: adaptive
  header.push_back(0);  // no interlace

  std::vector<std::uint8_t> png(kSignature.begin(), kSignature.end());
  append_chunk(png, "IHDR", header);
  append_chunk(png, "IDAT", deflate_bytes(filtered_scanlines(image)));
  append_chunk(png, "IEND", {});
  return png;
}

namespace {

// Removes the partial file, so that no broken figure is left behind.
[[noreturn]] void fail(const std::string& partial, const std::string& file, int error) {
  std::remove(partial.c_str());
  throw std::runtime_error("cannot write the PNG figure '" + file + "': " + std::strerror(error != 0 ? error : EIO));
}

}  // namespace

// Written to PATH.partial and renamed, so that a figure under its own name is always whole.
void write_png_file(const Image& image, const std::string& path) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  const std::string partial = path + ".partial";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) fail(partial, partial, errno);
  errno = 0;
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size() && std::fflush(file) == 0;
  const int write_error = errno;
  const bool closed = std::fclose(file) == 0;  // a delayed error (ENOSPC, EIO) shows only here
  if (!written) fail(partial, partial, write_error);
  if (!closed) fail(partial, partial, errno);
  if (std::rename(partial.c_str(), path.c_str()) != 0) fail(partial, path, errno);
}

}  // namespace trellis::plot
