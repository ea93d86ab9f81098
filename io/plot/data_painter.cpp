#include "io/plot/data_painter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "io/plot/cairo_handles.h"
#include "io/plot/clip.h"
#include "io/plot/decimate.h"
#include "io/plot/line_style.h"

namespace trellis::plot {
namespace {

constexpr double kMarkerSpacingPx = 0.5;  // markers closer than this to the previous one would not show
constexpr std::uint8_t kOccupiedAlpha = 64;  // a quarter covered

Point to_pixel(const PanelGeometry& geometry, Point p) {
  return {geometry.x_to_pixel(p.x), geometry.y_to_pixel(p.y)};
}

double x_units_per_pixel(const PanelGeometry& g) { return (g.xlim.second - g.xlim.first) / g.width; }
double y_units_per_pixel(const PanelGeometry& g) { return (g.ylim.second - g.ylim.first) / g.height; }

// The axis limits widened by `reach_px`, in data units: what a line of that half width needs so that its
// edge still shows when its centre lies just outside the plot area. Clipping to it in data units keeps every
// coordinate handed to Cairo (24.8 fixed point inside) a few hundred pixels at most.
Window clip_window(const PanelGeometry& g, double reach_px) {
  const double dx = reach_px * x_units_per_pixel(g);
  const double dy = reach_px * y_units_per_pixel(g);
  return {g.xlim.first - dx, g.xlim.second + dx, g.ylim.first - dy, g.ylim.second + dy};
}

bool inside(const Window& window, Point p) {
  return p.x >= window.x_low && p.x <= window.x_high && p.y >= window.y_low && p.y <= window.y_high;
}

void clip_to_plot_area(cairo_t* cr, const PanelGeometry& g) {
  cairo_rectangle(cr, g.x, g.y, g.width, g.height);
  cairo_clip(cr);
}

void paint(cairo_t* cr, Color color, Ink ink) { set_source(cr, ink == Ink::Mask ? Color{0, 0, 0, 255} : color); }

// One finite run as sub-paths of the current path, clipped in data units.
void add_run(cairo_t* cr, const std::vector<Point>& points, const PanelGeometry& geometry, const Window& window) {
  if (points.size() == 1) {  // an isolated sample shows as a dot (a round-capped zero-length line)
    if (!inside(window, points.front())) return;
    const Point p = to_pixel(geometry, points.front());
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, p.x, p.y);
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
      cairo_move_to(cr, start.x, start.y);
    }
    const Point end = to_pixel(geometry, clipped->second);
    cairo_line_to(cr, end.x, end.y);
    pen = clipped->second;
    pen_down = true;
  }
}

// The whole series is one path stroked once, so a translucent line keeps one opacity where its pieces overlap.
void draw_series(cairo_t* cr, const Series& series, const PanelGeometry& geometry, Color color, Ink ink) {
  const std::vector<std::vector<Point>> runs = finite_runs(series.x, series.y);
  cairo_new_path(cr);
  if (series.style == LineStyle::Markers) {
    const double radius = 1.5 * series.width_px;
    const Window window = clip_window(geometry, radius + 1);
    for (const auto& run : runs) {
      for (const Point& point : thin_by_distance(run, geometry, kMarkerSpacingPx)) {
        if (!inside(window, point)) continue;
        const Point p = to_pixel(geometry, point);
        cairo_new_sub_path(cr);
        cairo_arc(cr, p.x, p.y, radius, 0, 2 * M_PI);
      }
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    paint(cr, color, ink);
    cairo_fill(cr);
    return;
  }
  const Window window = clip_window(geometry, series.width_px / 2 + 2);
  for (const auto& run : runs) add_run(cr, decimate_for_display(run, geometry), geometry, window);
  set_stroke(cr, series.style, series.width_px);
  paint(cr, color, ink);
  cairo_stroke(cr);
}

void draw_segment(cairo_t* cr, const Segment& segment, const PanelGeometry& geometry, Ink ink) {
  const auto clipped = clip_segment({segment.x0, segment.y0}, {segment.x1, segment.y1},
                                    clip_window(geometry, segment.width_px / 2 + 2));
  if (!clipped) return;
  const Point a = to_pixel(geometry, clipped->first);
  const Point b = to_pixel(geometry, clipped->second);
  cairo_move_to(cr, a.x, a.y);
  cairo_line_to(cr, b.x, b.y);
  set_stroke(cr, LineStyle::Solid, segment.width_px);
  paint(cr, segment.color, ink);
  cairo_stroke(cr);
}

// In a panel without equal aspect a data circle is an ellipse on screen; it is drawn as such. A circle far
// larger than the panel (radius 1e308) is skipped where its pixel size is not finite, as before any drawing.
void draw_circle(cairo_t* cr, const Circle& circle, const PanelGeometry& geometry, Ink ink) {
  const Point centre = to_pixel(geometry, {circle.x, circle.y});
  const double rx = circle.radius / x_units_per_pixel(geometry);
  const double ry = circle.radius / y_units_per_pixel(geometry);
  constexpr double kFarPx = 1e6;  // beyond Cairo's fixed-point range, and far outside any figure
  if (!(std::abs(centre.x) < kFarPx && std::abs(centre.y) < kFarPx && rx < kFarPx && ry < kFarPx)) return;
  cairo_save(cr);
  cairo_translate(cr, centre.x, centre.y);
  cairo_scale(cr, rx, ry);
  cairo_new_path(cr);
  cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
  cairo_restore(cr);  // the path stays in pixels; the outline's width is not scaled with it
  paint(cr, circle.color, ink);
  if (circle.filled) {
    cairo_fill(cr);
  } else {
    set_stroke(cr, LineStyle::Solid, circle.width_px);
    cairo_stroke(cr);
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

void draw_bands(cairo_t* cr, const Panel& panel, const PanelGeometry& geometry) {
  cairo_save(cr);
  clip_to_plot_area(cr, geometry);
  for (const Band& band : panel.bands) {
    if (std::isnan(band.x0) || std::isnan(band.x1)) continue;
    // Infinite edges mean "from the edge of the panel"; clamping in data units keeps pixels finite.
    const double low = std::clamp(std::min(band.x0, band.x1), geometry.xlim.first, geometry.xlim.second);
    const double high = std::clamp(std::max(band.x0, band.x1), geometry.xlim.first, geometry.xlim.second);
    if (!(high > low)) continue;
    fill_rect(cr, geometry.x_to_pixel(low), geometry.y, geometry.x_to_pixel(high), geometry.y + geometry.height,
              band.color);
  }
  cairo_restore(cr);
}

void draw_data(cairo_t* cr, const Panel& panel, const PanelGeometry& geometry, const std::vector<Color>& colors,
               Ink ink) {
  cairo_save(cr);
  clip_to_plot_area(cr, geometry);
  for (const Segment& segment : panel.segments)
    if (finite_geometry(segment)) draw_segment(cr, segment, geometry, ink);
  for (const Circle& circle : panel.circles)
    if (finite_geometry(circle)) draw_circle(cr, circle, geometry, ink);
  for (std::size_t i = 0; i < panel.series.size(); ++i) draw_series(cr, panel.series[i], geometry, colors[i], ink);
  cairo_restore(cr);
}

std::vector<std::uint8_t> data_occupancy(const Panel& panel, const PanelGeometry& geometry,
                                         const std::vector<Color>& colors) {
  const SurfaceHandle surface(cairo_image_surface_create(CAIRO_FORMAT_A8, geometry.width, geometry.height));
  const ContextHandle cr(cairo_create(surface.get()));
  cairo_translate(cr.get(), -geometry.x, -geometry.y);
  draw_data(cr.get(), panel, geometry, colors, Ink::Mask);
  cairo_surface_flush(surface.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("plot: Cairo failed measuring the data for the legend: ") +
                             cairo_status_to_string(cairo_status(cr.get())));
  }
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  std::vector<std::uint8_t> occupancy(static_cast<std::size_t>(geometry.width) * geometry.height, 0);
  for (int row = 0; row < geometry.height; ++row) {
    for (int column = 0; column < geometry.width; ++column) {
      occupancy[static_cast<std::size_t>(row) * geometry.width + column] =
          data[static_cast<std::ptrdiff_t>(row) * stride + column] >= kOccupiedAlpha;
    }
  }
  return occupancy;
}

}  // namespace trellis::plot
