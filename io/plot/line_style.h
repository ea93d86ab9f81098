#pragma once
// How a series' LineStyle becomes Cairo stroke settings: round caps and joins always, and a dash pattern that
// runs on along the whole polyline, across its vertices, restarting at each new piece.

#include <cairo.h>

#include "io/plot/figure.h"

namespace trellis::plot {

// Lengths along the line, in pixels, measured between the centres of the round caps: a dash of length `on`
// appears `on + width` long and the visible gap is `off - width`. on == 0 gives round dots.
struct DashPattern {
  double on = 0, off = 0;  // off == 0: solid
};

// Patterns scale with the line width, like matplotlib's, with a floor so thin lines still read as dashed.
DashPattern dash_pattern(LineStyle style, double width_px);

// Line width, round caps and joins, and the style's dash pattern on `cr`.
void set_stroke(cairo_t* cr, LineStyle style, double width_px);

}  // namespace trellis::plot
