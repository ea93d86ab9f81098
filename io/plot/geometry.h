#pragma once
// Small value types shared by the drawing steps: a point (in data or pixel units) and an axis-aligned window.

namespace trellis::plot {

struct Point {
  double x = 0, y = 0;

  friend bool operator==(const Point&, const Point&) = default;
};

struct Window {
  double x_low = 0, x_high = 0, y_low = 0, y_high = 0;
};

}  // namespace trellis::plot
