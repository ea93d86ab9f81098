#include "io/plot/line_style.h"

#include <algorithm>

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

void set_stroke(cairo_t* cr, LineStyle style, double width_px) {
  cairo_set_line_width(cr, width_px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const DashPattern pattern = dash_pattern(style, width_px);
  if (pattern.off > 0) {
    const double dashes[2] = {pattern.on, pattern.off};
    cairo_set_dash(cr, dashes, 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

}  // namespace trellis::plot
