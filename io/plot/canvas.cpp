#include "io/plot/canvas.h"

#include <algorithm>

namespace trellis::plot {
namespace {

std::uint8_t to_byte(float value) { return static_cast<std::uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f); }

}  // namespace

void fill_image(Image& image, Color color) {
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    image.rgba[i] = color.r;
    image.rgba[i + 1] = color.g;
    image.rgba[i + 2] = color.b;
    image.rgba[i + 3] = color.a;
  }
}

void blend_pixel(Image& image, int x, int y, Color color, float alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  const float source = std::clamp(alpha, 0.0f, 1.0f) * (static_cast<float>(color.a) / 255.0f);
  if (source <= 0) return;
  std::uint8_t* pixel = image.pixel(x, y);
  const float destination = static_cast<float>(pixel[3]) / 255.0f;
  const float out_alpha = source + destination * (1 - source);
  const float weight_under = destination * (1 - source);
  const std::uint8_t channels[3] = {color.r, color.g, color.b};
  for (int c = 0; c < 3; ++c) {
    const float mixed =
        (static_cast<float>(channels[c]) * source + static_cast<float>(pixel[c]) * weight_under) / out_alpha;
    pixel[c] = to_byte(mixed);
  }
  pixel[3] = to_byte(out_alpha * 255.0f);
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Color color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) blend_pixel(image, x, y, color, 1.0f);
  }
}

void draw_bitmap(Image& image, const GrayBitmap& bitmap, int left, int top, Color color, bool turned) {
  for (int row = 0; row < bitmap.height; ++row) {
    for (int column = 0; column < bitmap.width; ++column) {
      const std::uint8_t value = bitmap.coverage[static_cast<std::size_t>(row) * bitmap.width + column];
      if (value == 0) continue;
      // Counter-clockwise: source column c becomes destination row (width - 1 - c), source row r its column.
      const int x = turned ? left + row : left + column;
      const int y = turned ? top + (bitmap.width - 1 - column) : top + row;
      blend_pixel(image, x, y, color, static_cast<float>(value) / 255.0f);
    }
  }
}

}  // namespace trellis::plot
