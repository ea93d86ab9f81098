#pragma once
// Polylines in pixel coordinates, stroked into a CoverageMask as solid, dashed or dotted lines with round caps
// and joins. The dash pattern runs on along the whole polyline, across its vertices, and restarts at move_to().

#include "io/plot/coverage_mask.h"
#include "io/plot/figure.h"

namespace trellis::plot {

// Lengths along the line, in pixels, measured between the centres of the round caps: a dash of length `on`
// appears `on + width` long and the visible gap is `off - width`. on == 0 gives round dots.
struct DashPattern {
  double on = 0, off = 0;  // off == 0: solid
};

// Patterns scale with the line width, like matplotlib's, with a floor so thin lines still read as dashed.
DashPattern dash_pattern(LineStyle style, double width_px);

class Stroker {
 public:
  Stroker(CoverageMask& mask, DashPattern pattern, double width_px);

  void move_to(double x, double y);
  void line_to(double x, double y);

 private:
  void dash(double ax, double ay, double bx, double by);

  CoverageMask& mask_;
  DashPattern pattern_;
  double width_;
  double x_ = 0, y_ = 0;
  double phase_ = 0;  // distance travelled into the current on/off period
};

}  // namespace trellis::plot
