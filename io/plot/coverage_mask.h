#pragma once
// Antialiased shapes, accumulated as per-pixel coverage and then blended in one pass. Coverage combines by
// maximum, so the overlapping capsules of one polyline or the dashes of one pattern never darken where they meet,
// and a translucent line looks uniform. Coverage comes from the distance of each pixel centre to the shape's
// edge, ramped over one pixel.

#include <cstdint>
#include <vector>

#include "io/plot/color.h"
#include "io/plot/image.h"

namespace trellis::plot {

class CoverageMask {
 public:
  // Shapes are clipped to pixels [left, left + width) x [top, top + height) of the image.
  CoverageMask(int left, int top, int width, int height);

  // A line of the given width from a to b with round caps (zero length: a dot). Lines thinner than a pixel are
  // drawn one pixel wide and proportionally fainter.
  void add_capsule(double ax, double ay, double bx, double by, double width);
  void add_ellipse(double cx, double cy, double rx, double ry);                        // filled
  void add_ellipse_outline(double cx, double cy, double rx, double ry, double width);  // stroke centred on edge
  void add_rect(double x0, double y0, double x1, double y1);  // fractional edges give partial coverage

  // Blends `color` by the accumulated coverage, then clears it. When `occupancy` is given (one byte per mask
  // pixel, row-major), pixels at least a quarter covered are marked 1 there: the legend avoids them.
  void composite(Image& image, Color color, std::vector<std::uint8_t>* occupancy = nullptr);

  int left() const { return left_; }
  int top() const { return top_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct PixelRange {
    int x0, y0, x1, y1;  // half-open, inside the mask
    bool empty() const { return x0 >= x1 || y0 >= y1; }
  };

  PixelRange range_of(double x0, double y0, double x1, double y1) const;
  void cover(int x, int y, float amount);
  void add_ellipse_shape(double cx, double cy, double rx, double ry, double outline_width);

  int left_, top_, width_, height_;
  std::vector<float> coverage_;
  PixelRange dirty_;
};

}  // namespace trellis::plot
