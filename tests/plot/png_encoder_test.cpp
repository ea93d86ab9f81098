// The PNG encoder alone: file structure by the specification, pixels back through an independent decoder
// (libpng) and through inflate + unfiltering, and its errors.

#include "io/plot/png_encoder.h"

#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <stdexcept>

#include "tests/plot/png_reader.h"

namespace trellis::plot {
namespace {

using test_support::big_endian_u32;
using test_support::decode_png;
using test_support::read_chunks;

// Pixels that differ from their left, upper and upper-left neighbours in every channel, so all five filter types
// have something to do, plus translucent and fully transparent pixels.
Image pattern_image(int width, int height) {
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 37 + y * 11);
      p[1] = static_cast<std::uint8_t>(x * x + 3 * y);
      p[2] = static_cast<std::uint8_t>((x ^ y) * 29);
      p[3] = static_cast<std::uint8_t>((x + y) % 3 == 0 ? 255 : (x * 13 + y * 7) % 256);
    }
  }
  return image;
}

Image decode_with_libpng(const std::vector<std::uint8_t>& png) {
  png_image info{};
  info.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&info, png.data(), png.size())) {
    throw std::runtime_error(std::string("libpng: ") + info.message);
  }
  info.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(info.width), static_cast<int>(info.height));
  if (!png_image_finish_read(&info, nullptr, image.rgba.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("libpng: ") + info.message);
  }
  return image;
}

TEST(PlotPngEncoder, SignatureHeaderAndChunkCrcs) {
  const std::vector<std::uint8_t> png = encode_png(pattern_image(7, 5));
  const std::vector<std::uint8_t> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ASSERT_GE(png.size(), signature.size());
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png.begin()));

  const auto chunks = read_chunks(png);
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[0].type, "IHDR");
  EXPECT_EQ(chunks[1].type, "IDAT");
  EXPECT_EQ(chunks[2].type, "IEND");
  EXPECT_TRUE(chunks[2].data.empty());
  for (const auto& chunk : chunks) EXPECT_EQ(chunk.stored_crc, chunk.computed_crc) << chunk.type;

  const auto& header = chunks[0].data;
  ASSERT_EQ(header.size(), 13u);
  EXPECT_EQ(big_endian_u32(&header[0]), 7u);  // width
  EXPECT_EQ(big_endian_u32(&header[4]), 5u);  // height
  EXPECT_EQ(header[8], 8);                    // bit depth
  EXPECT_EQ(header[9], 6);                    // RGBA
  EXPECT_EQ(header[10], 0);                   // deflate
  EXPECT_EQ(header[11], 0);                   // adaptive filtering
  EXPECT_EQ(header[12], 0);                   // no interlace
}

TEST(PlotPngEncoder, LibpngDecodesTheSamePixels) {
  const Image image = pattern_image(33, 17);
  const Image decoded = decode_with_libpng(encode_png(image));
  EXPECT_EQ(decoded.width, image.width);
  EXPECT_EQ(decoded.height, image.height);
  EXPECT_EQ(decoded.rgba, image.rgba);
}

TEST(PlotPngEncoder, InflateAndUnfilterGiveTheSamePixels) {
  const Image image = pattern_image(64, 9);
  EXPECT_EQ(decode_png(encode_png(image)).rgba, image.rgba);
}

TEST(PlotPngEncoder, ReaderNoticesACorruptedByte) {
  std::vector<std::uint8_t> png = encode_png(pattern_image(4, 4));
  png[png.size() - 20] ^= 0x40;  // inside the IDAT data
  EXPECT_THROW(decode_png(png), std::runtime_error);
}

TEST(PlotPngEncoder, SameImageSameBytes) {
  EXPECT_EQ(encode_png(pattern_image(20, 20)), encode_png(pattern_image(20, 20)));
}

TEST(PlotPngEncoder, RejectsEmptyOrInconsistentImages) {
  EXPECT_THROW(encode_png(Image{}), std::invalid_argument);
  Image short_buffer(4, 4);
  short_buffer.rgba.pop_back();
  EXPECT_THROW(encode_png(short_buffer), std::invalid_argument);
}

TEST(PlotPngEncoder, WriteFailureNamesThePath) {
  const std::string path = "/nonexistent-trellis-dir/figure.png";
  try {
    write_png_file(pattern_image(2, 2), path);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
}

TEST(PlotPngEncoder, WritesTheEncodedBytes) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "trellis_plot_encoder.png").string();
  const Image image = pattern_image(5, 3);
  write_png_file(image, path);
  EXPECT_EQ(test_support::read_file(path), encode_png(image));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace trellis::plot
