#pragma once
// Axis limits of a panel: explicit limits are checked, missing ones come from the data plus a margin, constant
// data gets a range around its value, and equal-aspect panels widen one axis so that units are square.

#include <limits>
#include <string>

#include "io/plot/figure.h"

namespace trellis::plot {

struct Bounds {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();

  void include(double value);  // finite values only; others are ignored
  bool empty() const { return !(low <= high); }
};

struct PanelBounds {
  Bounds x, y;
};

// Finite series points, circles with their radius, segment end points and finite band edges (x only).
PanelBounds data_bounds(const Panel& panel);

// The data range widened by `margin` times its span on each side. Empty bounds give (0, 1); a constant value c
// gives c +- 10 % of |c| (or -1..1 for 0). Data beyond +-1e300 is clamped so that spans stay finite.
Limits auto_limits(const Bounds& bounds, double margin);

struct AxisLimits {
  Limits x, y;
};

// The final limits of a panel whose plot area is plot_width x plot_height pixels. `context` names the panel in
// error messages: std::invalid_argument for explicit limits that are non-finite, beyond +-1e300, reversed or of
// negligible width, or for a margin outside 0..10.
AxisLimits panel_limits(const Panel& panel, int plot_width, int plot_height, const std::string& context);

}  // namespace trellis::plot
