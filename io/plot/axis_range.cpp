#include "io/plot/axis_range.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace trellis::plot {
namespace {

constexpr double kLargestAutoValue = 1e300;  // auto-ranged data is clamped to it, explicit limits must keep to it
constexpr double kRelativeDegenerateSpan = 1e-12;  // below this, tick values would be indistinguishable

bool degenerate(double low, double high) {
  const double magnitude = std::max(std::abs(low), std::abs(high));
  return !(high - low > kRelativeDegenerateSpan * magnitude) || high - low < 1e-300;
}

std::string describe(const Limits& limits) {
  std::ostringstream text;
  text << "(" << limits.first << ", " << limits.second << ")";
  return text.str();
}

// Limits within +-1e300 keep every later step finite: margins, equal-aspect widening (at most the ratio of
// the image's sides) and the line-width allowance of the clip window.
void check_explicit(const Limits& limits, const std::string& axis, const std::string& context) {
  const bool in_range =
      std::abs(limits.first) <= kLargestAutoValue && std::abs(limits.second) <= kLargestAutoValue;
  if (!in_range || degenerate(limits.first, limits.second)) {
    throw std::invalid_argument(context + ": " + axis + " " + describe(limits) +
                                " must lie within +-1e300, with low < high and a span that is not negligible");
  }
}

void check_margin(double margin, const std::string& axis, const std::string& context) {
  if (!(margin >= 0 && margin <= 10)) {
    throw std::invalid_argument(context + ": " + axis + " must be between 0 and 10 (a fraction of the data span)");
  }
}

// Widens `limits` around their centre to `span`.
Limits widened(const Limits& limits, double span) {
  const double centre = limits.first / 2 + limits.second / 2;
  return {centre - span / 2, centre + span / 2};
}

}  // namespace

void Bounds::include(double value) {
  if (!std::isfinite(value)) return;
  low = std::min(low, value);
  high = std::max(high, value);
}

PanelBounds data_bounds(const Panel& panel) {
  PanelBounds bounds;
  for (const Series& series : panel.series) {
    const std::size_t count = std::min(series.x.size(), series.y.size());
    for (std::size_t i = 0; i < count; ++i) {
      if (std::isfinite(series.x[i]) && std::isfinite(series.y[i])) {
        bounds.x.include(series.x[i]);
        bounds.y.include(series.y[i]);
      }
    }
  }
  for (const Circle& circle : panel.circles) {
    if (!std::isfinite(circle.x) || !std::isfinite(circle.y) || !(circle.radius >= 0) ||
        !std::isfinite(circle.radius)) {
      continue;
    }
    bounds.x.include(circle.x - circle.radius);
    bounds.x.include(circle.x + circle.radius);
    bounds.y.include(circle.y - circle.radius);
    bounds.y.include(circle.y + circle.radius);
  }
  for (const Segment& segment : panel.segments) {
    if (!std::isfinite(segment.x0) || !std::isfinite(segment.y0) || !std::isfinite(segment.x1) ||
        !std::isfinite(segment.y1)) {
      continue;
    }
    bounds.x.include(segment.x0);
    bounds.x.include(segment.x1);
    bounds.y.include(segment.y0);
    bounds.y.include(segment.y1);
  }
  for (const Band& band : panel.bands) {
    bounds.x.include(band.x0);
    bounds.x.include(band.x1);
  }
  return bounds;
}

Limits auto_limits(const Bounds& bounds, double margin) {
  if (bounds.empty()) return {0.0, 1.0};
  double low = std::clamp(bounds.low, -kLargestAutoValue, kLargestAutoValue);
  double high = std::clamp(bounds.high, -kLargestAutoValue, kLargestAutoValue);
  if (degenerate(low, high)) {
    const double centre = low / 2 + high / 2;
    const double half = centre == 0 ? 1.0 : std::max(0.1 * std::abs(centre), 1e-300);
    return {centre - half, centre + half};
  }
  const double pad = margin * (high - low);
  return {low - pad, high + pad};
}

AxisLimits panel_limits(const Panel& panel, int plot_width, int plot_height, const std::string& context) {
  check_margin(panel.xmargin, "xmargin", context);
  check_margin(panel.ymargin, "ymargin", context);
  if (panel.xlim) check_explicit(*panel.xlim, "xlim", context);
  if (panel.ylim) check_explicit(*panel.ylim, "ylim", context);

  const bool need_data = !panel.xlim || !panel.ylim;
  const PanelBounds bounds = need_data ? data_bounds(panel) : PanelBounds{};
  AxisLimits limits{panel.xlim ? *panel.xlim : auto_limits(bounds.x, panel.xmargin),
                    panel.ylim ? *panel.ylim : auto_limits(bounds.y, panel.ymargin)};

  if (panel.equal_aspect && plot_width > 0 && plot_height > 0) {
    // Units per pixel must agree; the axis that is more zoomed in is widened, so nothing requested is cut off.
    const double x_units = (limits.x.second - limits.x.first) / plot_width;
    const double y_units = (limits.y.second - limits.y.first) / plot_height;
    if (x_units < y_units) {
      limits.x = widened(limits.x, y_units * plot_width);
    } else if (y_units < x_units) {
      limits.y = widened(limits.y, x_units * plot_height);
    }
  }
  return limits;
}

}  // namespace trellis::plot
