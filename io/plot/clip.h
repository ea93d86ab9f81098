#pragma once
// Clipping of line segments to a window in data coordinates, before anything is converted to pixels: a segment
// from 0 to 1e300 becomes a few hundred pixels long instead of overflowing the pixel arithmetic or sending the
// dash pattern walking along it for ever.

#include <optional>
#include <utility>

#include "io/plot/geometry.h"

namespace trellis::plot {

// The part of segment a-b inside `window`, or nothing when it misses. Both returned points lie inside the
// window. An end point inside the window is returned unchanged (bit for bit), so consecutive segments of a
// polyline still meet. Safe for any finite doubles, including +-1.7e308.
std::optional<std::pair<Point, Point>> clip_segment(Point a, Point b, const Window& window);

}  // namespace trellis::plot
