#pragma once
// Pixel-exact drawing on an Image: alpha blending, crisp rectangles (frames, ticks, grid lines, legend boxes) and
// greyscale coverage bitmaps (rendered text), upright or turned a quarter counter-clockwise. All clip to the
// image.

#include <cstdint>
#include <vector>

#include "io/plot/color.h"
#include "io/plot/image.h"

namespace trellis::plot {

struct GrayBitmap {
  int width = 0, height = 0;
  std::vector<std::uint8_t> coverage;  // row-major, 0 = transparent, 255 = full colour
};

void fill_image(Image& image, Color color);

// Source-over blend of `color` at opacity alpha (0..1) times color.a / 255.
void blend_pixel(Image& image, int x, int y, Color color, float alpha);

// Pixels [x0, x1) x [y0, y1).
void fill_rect(Image& image, int x0, int y0, int x1, int y1, Color color);

// Places the bitmap's top-left pixel at (left, top). Turned: the bitmap is rotated 90 degrees counter-clockwise
// first (text then reads bottom to top), and (left, top) is the top-left of the rotated bitmap.
void draw_bitmap(Image& image, const GrayBitmap& bitmap, int left, int top, Color color, bool turned = false);

}  // namespace trellis::plot
