#include "io/plot/clip.h"

#include <algorithm>
#include <cmath>

namespace trellis::plot {
namespace {

enum Side : unsigned { kLeft = 1, kRight = 2, kBelow = 4, kAbove = 8 };

unsigned outside_sides(Point p, const Window& w) {
  return (p.x < w.x_low ? kLeft : 0u) | (p.x > w.x_high ? kRight : 0u) | (p.y < w.y_low ? kBelow : 0u) |
         (p.y > w.y_high ? kAbove : 0u);
}

// How far along from p to q the coordinate reaches `target` (p and q on opposite sides of it), in [0, 1].
// Differences of halves are used only when the plain difference overflows.
double fraction_to(double from, double to, double target) {
  const double span = to - from;
  const double fraction =
      std::isfinite(span) ? (target - from) / span : (target / 2 - from / 2) / (to / 2 - from / 2);
  return std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 1.0;
}

// (1 - f) * p + f * q cannot overflow where p + f * (q - p) could.
double mix(double p, double q, double f) { return (1 - f) * p + f * q; }

}  // namespace

// Cohen-Sutherland: an end point outside the window moves onto the side it violates, computed from the two end
// points directly. A parametric clip (Liang-Barsky) loses the crossing when one end point is 1e300 away, because
// the parameter then rounds to 0 or 1.
std::optional<std::pair<Point, Point>> clip_segment(Point a, Point b, const Window& window) {
  unsigned sides_a = outside_sides(a, window);
  unsigned sides_b = outside_sides(b, window);
  // Each move settles one side of one end point; four per end point is the most a finite segment can need.
  for (int move = 0; move < 8; ++move) {
    if ((sides_a | sides_b) == 0) return std::make_pair(a, b);
    if ((sides_a & sides_b) != 0) return std::nullopt;  // both beyond the same side
    const bool move_a = sides_a != 0;
    Point& p = move_a ? a : b;
    const Point q = move_a ? b : a;
    const unsigned sides = move_a ? sides_a : sides_b;
    if (sides & (kLeft | kRight)) {
      const double x = (sides & kLeft) ? window.x_low : window.x_high;
      p = {x, mix(p.y, q.y, fraction_to(p.x, q.x, x))};
    } else {
      const double y = (sides & kBelow) ? window.y_low : window.y_high;
      p = {mix(p.x, q.x, fraction_to(p.y, q.y, y)), y};
    }
    (move_a ? sides_a : sides_b) = outside_sides(p, window);
  }
  return std::nullopt;  // rounding kept a point just outside a corner: nothing visible is lost
}

}  // namespace trellis::plot
