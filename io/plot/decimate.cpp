#include "io/plot/decimate.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace trellis::plot {
namespace {

constexpr double kPathTolerancePx = 0.25;

bool x_never_decreases(const std::vector<Point>& run) {
  for (std::size_t i = 1; i < run.size(); ++i) {
    if (run[i].x < run[i - 1].x) return false;
  }
  return true;
}

// Column index, with -1 for everything left of the plot area and `width` for everything right of it. The clamp
// happens in floating point, so huge or infinite pixel positions never reach the integer conversion.
int column_of(double x, const PanelGeometry& geometry) {
  const double column = std::floor(geometry.x_to_pixel(x) - geometry.x);
  return static_cast<int>(std::clamp(column, -1.0, static_cast<double>(geometry.width)));
}

}  // namespace

std::vector<std::vector<Point>> finite_runs(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::vector<Point>> runs;
  std::vector<Point> current;
  const std::size_t count = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      current.push_back({x[i], y[i]});
    } else if (!current.empty()) {
      runs.push_back(std::move(current));
      current.clear();
    }
  }
  if (!current.empty()) runs.push_back(std::move(current));
  return runs;
}

std::vector<Point> decimate_columns(const std::vector<Point>& run, const PanelGeometry& geometry) {
  std::vector<Point> kept;
  std::size_t begin = 0;
  while (begin < run.size()) {
    const int column = column_of(run[begin].x, geometry);
    std::size_t end = begin + 1;
    std::size_t lowest = begin;
    std::size_t highest = begin;
    while (end < run.size() && column_of(run[end].x, geometry) == column) {
      if (run[end].y < run[lowest].y) lowest = end;
      if (run[end].y > run[highest].y) highest = end;
      ++end;
    }
    std::size_t picks[4] = {begin, std::min(lowest, highest), std::max(lowest, highest), end - 1};
    std::size_t previous = run.size();
    for (std::size_t index : picks) {
      if (index != previous) kept.push_back(run[index]);
      previous = index;
    }
    begin = end;
  }
  return kept;
}

std::vector<Point> thin_by_distance(const std::vector<Point>& run, const PanelGeometry& geometry,
                                    double min_distance_px) {
  std::vector<Point> kept;
  if (run.empty()) return kept;
  const double min_squared = min_distance_px * min_distance_px;
  kept.push_back(run.front());
  double last_x = geometry.x_to_pixel(run.front().x);
  double last_y = geometry.y_to_pixel(run.front().y);
  for (std::size_t i = 1; i < run.size(); ++i) {
    const double px = geometry.x_to_pixel(run[i].x);
    const double py = geometry.y_to_pixel(run[i].y);
    const double dx = px - last_x;
    const double dy = py - last_y;
    // Written so that a point far off-screen (infinite pixel distance, or NaN from inf - inf) is kept.
    const bool near = dx * dx + dy * dy < min_squared;
    if (!near || i + 1 == run.size()) {
      kept.push_back(run[i]);
      last_x = px;
      last_y = py;
    }
  }
  return kept;
}

std::vector<Point> decimate_for_display(const std::vector<Point>& run, const PanelGeometry& geometry) {
  if (run.size() <= static_cast<std::size_t>(std::max(geometry.width, 1))) return run;
  if (x_never_decreases(run)) return decimate_columns(run, geometry);
  return thin_by_distance(run, geometry, kPathTolerancePx);
}

}  // namespace trellis::plot
