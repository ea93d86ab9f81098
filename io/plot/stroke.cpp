#include "io/plot/stroke.h"

#include <algorithm>
#include <cmath>

namespace trellis::plot {

DashPattern dash_pattern(LineStyle style, double width_px) {
  const double width = std::max(width_px, 1.0);
  switch (style) {
    case LineStyle::Dashed: return {std::max(3.0 * width, 4.0), std::max(3.0 * width, 4.0)};
    case LineStyle::Dotted: return {0.0, std::max(2.5 * width, 3.0)};
    case LineStyle::Solid:
    case LineStyle::Markers: break;
  }
  return {};
}

Stroker::Stroker(CoverageMask& mask, DashPattern pattern, double width_px)
    : mask_(mask), pattern_(pattern), width_(width_px) {}

void Stroker::move_to(double x, double y) {
  x_ = x;
  y_ = y;
  phase_ = 0;
  if (pattern_.off > 0 && pattern_.on == 0) mask_.add_capsule(x, y, x, y, width_);  // the first dot
}

void Stroker::line_to(double x, double y) {
  if (pattern_.off > 0) {
    dash(x_, y_, x, y);
  } else {
    mask_.add_capsule(x_, y_, x, y, width_);
  }
  x_ = x;
  y_ = y;
}

void Stroker::dash(double ax, double ay, double bx, double by) {
  const double length = std::hypot(bx - ax, by - ay);
  if (length == 0) {
    if (phase_ < pattern_.on) mask_.add_capsule(ax, ay, ax, ay, width_);
    return;
  }
  const double ux = (bx - ax) / length;
  const double uy = (by - ay) / length;
  const double period = pattern_.on + pattern_.off;
  double travelled = 0;
  // Each step ends a dash, a gap or the segment, so the loop runs about length / period times; the caller's
  // segments are clipped to the plot area, which bounds that.
  while (travelled < length) {
    if (phase_ < pattern_.on) {
      const double step = std::min(pattern_.on - phase_, length - travelled);
      mask_.add_capsule(ax + ux * travelled, ay + uy * travelled, ax + ux * (travelled + step),
                        ay + uy * (travelled + step), width_);
      phase_ += step;
      travelled += step;
    } else {
      const double step = std::min(period - phase_, length - travelled);
      phase_ += step;
      travelled += step;
      if (phase_ >= period) {
        phase_ = 0;
        if (pattern_.on == 0)
          mask_.add_capsule(ax + ux * travelled, ay + uy * travelled, ax + ux * travelled, ay + uy * travelled,
                            width_);
      }
    }
  }
}

}  // namespace trellis::plot
