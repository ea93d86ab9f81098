#pragma once
// A PNG figure read back with Cairo (not with the code that wrote it): its pixels as straight RGB for tests.

#include <cstdint>
#include <string>
#include <vector>

namespace trellis::plot::test_support {

struct Rgb {
  int r = 0, g = 0, b = 0;
};

struct RenderedPng {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // row-major from the top left, alpha composited over white

  const Rgb& pixel(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// Throws std::runtime_error naming the file when Cairo cannot read it as a PNG.
RenderedPng read_png(const std::string& path);

}  // namespace trellis::plot::test_support
