#include "tests/plot/rendered_png.h"

#include <cairo.h>

#include <stdexcept>

namespace trellis::plot::test_support {

RenderedPng read_png(const std::string& path) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    throw std::runtime_error("cannot read the PNG '" + path + "': " + why);
  }
  // Cairo hands back premultiplied ARGB32 (or RGB24) in native-endian 32-bit words.
  RenderedPng png;
  png.width = cairo_image_surface_get_width(surface);
  png.height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const bool has_alpha = cairo_image_surface_get_format(surface) == CAIRO_FORMAT_ARGB32;
  const unsigned char* data = cairo_image_surface_get_data(surface);
  png.pixels.resize(static_cast<std::size_t>(png.width) * png.height);
  for (int y = 0; y < png.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < png.width; ++x) {
      const std::uint32_t word = row[x];
      const int a = has_alpha ? static_cast<int>(word >> 24) : 255;
      auto over_white = [a](int premultiplied) { return premultiplied + (255 - a); };
      png.pixels[static_cast<std::size_t>(y) * png.width + x] = {over_white((word >> 16) & 0xff),
                                                                 over_white((word >> 8) & 0xff),
                                                                 over_white(word & 0xff)};
    }
  }
  cairo_surface_destroy(surface);
  return png;
}

}  // namespace trellis::plot::test_support
