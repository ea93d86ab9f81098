#include "io/plot/coverage_mask.h"

#include <algorithm>
#include <cmath>

#include "io/plot/canvas.h"

namespace trellis::plot {
namespace {

constexpr float kOccupiedCoverage = 0.25f;

float ramp(double value, double cap) { return static_cast<float>(std::clamp(value, 0.0, cap)); }

}  // namespace

CoverageMask::CoverageMask(int left, int top, int width, int height)
    : left_(left),
      top_(top),
      width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      coverage_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0.0f),
      dirty_{width_, height_, 0, 0} {}

// Pixels whose centres may lie within the box (image coordinates), clipped to the mask. The comparisons run in
// floating point first, so huge or infinite boxes are safe; a NaN box is empty.
CoverageMask::PixelRange CoverageMask::range_of(double x0, double y0, double x1, double y1) const {
  if (std::isnan(x0) || std::isnan(y0) || std::isnan(x1) || std::isnan(y1)) return {0, 0, 0, 0};
  auto clamp_to = [](double value, int size) {
    return static_cast<int>(std::clamp(value, 0.0, static_cast<double>(size)));
  };
  return {clamp_to(std::floor(x0 - left_), width_), clamp_to(std::floor(y0 - top_), height_),
          clamp_to(std::ceil(x1 - left_) + 1, width_), clamp_to(std::ceil(y1 - top_) + 1, height_)};
}

void CoverageMask::cover(int x, int y, float amount) {
  if (amount <= 0) return;
  float& cell = coverage_[static_cast<std::size_t>(y) * width_ + x];
  cell = std::max(cell, amount);
  dirty_.x0 = std::min(dirty_.x0, x);
  dirty_.y0 = std::min(dirty_.y0, y);
  dirty_.x1 = std::max(dirty_.x1, x + 1);
  dirty_.y1 = std::max(dirty_.y1, y + 1);
}

void CoverageMask::add_capsule(double ax, double ay, double bx, double by, double width) {
  const double half = std::max(width, 1.0) / 2;
  const double cap = std::min(width, 1.0);
  const double reach = half + 0.5;
  const PixelRange range = range_of(std::min(ax, bx) - reach, std::min(ay, by) - reach, std::max(ax, bx) + reach,
                                    std::max(ay, by) + reach);
  if (range.empty()) return;
  const double dx = bx - ax;
  const double dy = by - ay;
  const double length = std::hypot(dx, dy);
  const double ux = length > 0 ? dx / length : 1.0;
  const double uy = length > 0 ? dy / length : 0.0;
  for (int row = range.y0; row < range.y1; ++row) {
    const double py = top_ + row + 0.5;
    // Only the pixels of this row within `reach` of the infinite line need the exact distance: on a long
    // diagonal that is a few pixels per row instead of the whole bounding box.
    int column_begin = range.x0;
    int column_end = range.x1;
    if (std::abs(uy) > 1e-6) {
      const double centre = ax + (py - ay) * ux / uy;
      const double spread = reach / std::abs(uy);
      column_begin = std::max(range.x0, static_cast<int>(std::clamp(std::floor(centre - spread - left_), -1.0,
                                                                    static_cast<double>(width_))));
      column_end = std::min(range.x1, static_cast<int>(std::clamp(std::ceil(centre + spread - left_) + 1, -1.0,
                                                                  static_cast<double>(width_))));
    }
    for (int column = column_begin; column < column_end; ++column) {
      const double px = left_ + column + 0.5;
      const double along = std::clamp((px - ax) * ux + (py - ay) * uy, 0.0, length);
      const double ex = px - (ax + along * ux);
      const double ey = py - (ay + along * uy);
      const double distance = std::sqrt(ex * ex + ey * ey);  // clipped pixel coordinates: no overflow to fear
      cover(column, row, ramp(reach - distance, cap));
    }
  }
}

// Signed distance to an ellipse, approximated by its implicit function over its gradient: exact for circles,
// within a fraction of a pixel for the mildly stretched circles a non-equal-aspect panel produces.
void CoverageMask::add_ellipse_shape(double cx, double cy, double rx, double ry, double outline_width) {
  const bool outline = outline_width > 0;
  const double half = outline ? std::max(outline_width, 1.0) / 2 : 0.0;
  const double cap = outline ? std::min(outline_width, 1.0) : 1.0;
  const double reach = half + 0.5;
  const PixelRange range = range_of(cx - rx - reach, cy - ry - reach, cx + rx + reach, cy + ry + reach);
  for (int row = range.y0; row < range.y1; ++row) {
    const double qy = (top_ + row + 0.5 - cy) / ry;
    for (int column = range.x0; column < range.x1; ++column) {
      const double qx = (left_ + column + 0.5 - cx) / rx;
      const double q = std::hypot(qx, qy);
      double distance = -std::min(rx, ry);  // at the very centre
      if (q > 0) {
        const double gradient = std::hypot(qx / rx, qy / ry) / q;
        distance = (q - 1) / gradient;
      }
      cover(column, row, outline ? ramp(reach - std::abs(distance), cap) : ramp(0.5 - distance, 1.0));
    }
  }
}

void CoverageMask::add_ellipse(double cx, double cy, double rx, double ry) {
  if (rx > 0 && ry > 0) add_ellipse_shape(cx, cy, rx, ry, 0.0);
}

void CoverageMask::add_ellipse_outline(double cx, double cy, double rx, double ry, double width) {
  if (rx > 0 && ry > 0 && width > 0) add_ellipse_shape(cx, cy, rx, ry, width);
}

void CoverageMask::add_rect(double x0, double y0, double x1, double y1) {
  const PixelRange range = range_of(x0, y0, x1, y1);
  for (int row = range.y0; row < range.y1; ++row) {
    const double top = top_ + row;
    const double overlap_y = std::min(y1, top + 1) - std::max(y0, top);
    if (overlap_y <= 0) continue;
    for (int column = range.x0; column < range.x1; ++column) {
      const double left = left_ + column;
      const double overlap_x = std::min(x1, left + 1) - std::max(x0, left);
      if (overlap_x > 0) cover(column, row, ramp(overlap_x * overlap_y, 1.0));
    }
  }
}

void CoverageMask::composite(Image& image, Color color, std::vector<std::uint8_t>* occupancy) {
  for (int row = dirty_.y0; row < dirty_.y1; ++row) {
    for (int column = dirty_.x0; column < dirty_.x1; ++column) {
      float& cell = coverage_[static_cast<std::size_t>(row) * width_ + column];
      if (cell <= 0) continue;
      blend_pixel(image, left_ + column, top_ + row, color, cell);
      if (occupancy != nullptr && cell >= kOccupiedCoverage) {
        (*occupancy)[static_cast<std::size_t>(row) * width_ + column] = 1;
      }
      cell = 0;
    }
  }
  dirty_ = {width_, height_, 0, 0};
}

}  // namespace trellis::plot
