#include "io/plot/data_painter.h"

#include <algorithm>
#include <cmath>

#include "io/plot/clip.h"
#include "io/plot/decimate.h"
#include "io/plot/stroke.h"

namespace trellis::plot {
namespace {

constexpr double kMarkerSpacingPx = 0.5;  // markers closer than this to the previous one would not show

Point to_pixel(const PanelGeometry& geometry, Point p) {
  return {geometry.x_to_pixel(p.x), geometry.y_to_pixel(p.y)};
}

double x_units_per_pixel(const PanelGeometry& g) { return (g.xlim.second - g.xlim.first) / g.width; }
double y_units_per_pixel(const PanelGeometry& g) { return (g.ylim.second - g.ylim.first) / g.height; }

// The axis limits widened by `reach_px`, in data units: what a line of that half width needs so that its
// edge still shows when its centre lies just outside the plot area.
Window clip_window(const PanelGeometry& g, double reach_px) {
  const double dx = reach_px * x_units_per_pixel(g);
  const double dy = reach_px * y_units_per_pixel(g);
  return {g.xlim.first - dx, g.xlim.second + dx, g.ylim.first - dy, g.ylim.second + dy};
}

bool inside(const Window& window, Point p) {
  return p.x >= window.x_low && p.x <= window.x_high && p.y >= window.y_low && p.y <= window.y_high;
}

void stroke_run(Stroker& stroker, const std::vector<Point>& points, const PanelGeometry& geometry,
                const Window& window) {
  if (points.size() == 1) {  // an isolated sample shows as a dot rather than vanishing
    if (!inside(window, points.front())) return;
    const Point p = to_pixel(geometry, points.front());
    stroker.move_to(p.x, p.y);
    stroker.line_to(p.x, p.y);
    return;
  }
  bool pen_down = false;
  Point pen{};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const auto clipped = clip_segment(points[i - 1], points[i], window);
    if (!clipped) {
      pen_down = false;
      continue;
    }
    if (!pen_down || !(clipped->first == pen)) {
      const Point start = to_pixel(geometry, clipped->first);
      stroker.move_to(start.x, start.y);
    }
    const Point end = to_pixel(geometry, clipped->second);
    stroker.line_to(end.x, end.y);
    pen = clipped->second;
    pen_down = true;
  }
}

void draw_series(CoverageMask& mask, const Series& series, const PanelGeometry& geometry) {
  const std::vector<std::vector<Point>> runs = finite_runs(series.x, series.y);
  if (series.style == LineStyle::Markers) {
    const double radius = 1.5 * series.width_px;
    const Window window = clip_window(geometry, radius + 1);
    for (const auto& run : runs) {
      for (const Point& point : thin_by_distance(run, geometry, kMarkerSpacingPx)) {
        if (!inside(window, point)) continue;
        const Point p = to_pixel(geometry, point);
        mask.add_ellipse(p.x, p.y, radius, radius);
      }
    }
    return;
  }
  Stroker stroker(mask, dash_pattern(series.style, series.width_px), series.width_px);
  const Window window = clip_window(geometry, series.width_px / 2 + 2);
  for (const auto& run : runs) stroke_run(stroker, decimate_for_display(run, geometry), geometry, window);
}

void draw_segment(CoverageMask& mask, const Segment& segment, const PanelGeometry& geometry) {
  const auto clipped = clip_segment({segment.x0, segment.y0}, {segment.x1, segment.y1},
                                    clip_window(geometry, segment.width_px / 2 + 2));
  if (!clipped) return;
  const Point a = to_pixel(geometry, clipped->first);
  const Point b = to_pixel(geometry, clipped->second);
  mask.add_capsule(a.x, a.y, b.x, b.y, segment.width_px);
}

// In a panel without equal aspect a data circle is an ellipse on screen; it is drawn as such.
void draw_circle(CoverageMask& mask, const Circle& circle, const PanelGeometry& geometry) {
  const Point centre = to_pixel(geometry, {circle.x, circle.y});
  const double rx = circle.radius / x_units_per_pixel(geometry);
  const double ry = circle.radius / y_units_per_pixel(geometry);
  if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(rx) || !std::isfinite(ry)) return;
  if (circle.filled) {
    mask.add_ellipse(centre.x, centre.y, rx, ry);
  } else {
    mask.add_ellipse_outline(centre.x, centre.y, rx, ry, circle.width_px);
  }
}

bool finite_geometry(const Segment& s) {
  return std::isfinite(s.x0) && std::isfinite(s.y0) && std::isfinite(s.x1) && std::isfinite(s.y1);
}

bool finite_geometry(const Circle& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.radius) && c.radius > 0;
}

}  // namespace

std::vector<Color> series_colors(const Panel& panel) {
  std::vector<Color> colors;
  std::size_t cycle = 0;
  for (const Series& series : panel.series) colors.push_back(series.color ? *series.color : cycle_color(cycle++));
  return colors;
}

void draw_bands(Image& image, CoverageMask& mask, const Panel& panel, const PanelGeometry& geometry) {
  for (const Band& band : panel.bands) {
    if (std::isnan(band.x0) || std::isnan(band.x1)) continue;
    // Infinite edges mean "from the edge of the panel"; clamping in data units keeps pixels finite.
    const double low = std::clamp(std::min(band.x0, band.x1), geometry.xlim.first, geometry.xlim.second);
    const double high = std::clamp(std::max(band.x0, band.x1), geometry.xlim.first, geometry.xlim.second);
    if (!(high > low)) continue;
    mask.add_rect(geometry.x_to_pixel(low), geometry.y, geometry.x_to_pixel(high), geometry.y + geometry.height);
    mask.composite(image, band.color);
  }
}

void draw_data(Image& image, CoverageMask& mask, const Panel& panel, const PanelGeometry& geometry,
               const std::vector<Color>& colors, std::vector<std::uint8_t>& occupancy) {
  for (const Segment& segment : panel.segments) {
    if (!finite_geometry(segment)) continue;
    draw_segment(mask, segment, geometry);
    mask.composite(image, segment.color, &occupancy);
  }
  for (const Circle& circle : panel.circles) {
    if (!finite_geometry(circle)) continue;
    draw_circle(mask, circle, geometry);
    mask.composite(image, circle.color, &occupancy);
  }
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    draw_series(mask, panel.series[i], geometry);
    mask.composite(image, colors[i], &occupancy);
  }
}

}  // namespace trellis::plot
