#include "io/plot/legend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "io/plot/axes_painter.h"
#include "io/plot/cairo_handles.h"
#include "io/plot/line_style.h"

namespace trellis::plot {
namespace {

constexpr int kInset = 6;    // from the plot area's edges
constexpr int kPadding = 6;  // inside the box
constexpr int kSwatchWidth = 28;
constexpr int kSwatchGap = 6;
constexpr double kMaxSwatchLineWidth = 4;
constexpr Color kBoxFill{255, 255, 255, 220};
constexpr Color kBoxBorder{200, 200, 200};

struct Box {
  int x, y, width, height;
};

long covered_pixels(const Box& box, const PanelGeometry& g, const std::vector<std::uint8_t>& occupancy) {
  long count = 0;
  const int x0 = std::max(box.x, g.x) - g.x;
  const int x1 = std::min(box.x + box.width, g.x + g.width) - g.x;
  const int y0 = std::max(box.y, g.y) - g.y;
  const int y1 = std::min(box.y + box.height, g.y + g.height) - g.y;
  for (int row = y0; row < y1; ++row) {
    for (int column = x0; column < x1; ++column)
      count += occupancy[static_cast<std::size_t>(row) * g.width + column];
  }
  return count;
}

Box best_box(int width, int height, const PanelGeometry& g, const std::vector<std::uint8_t>& occupancy) {
  const int left = g.x + kInset;
  const int right = g.x + g.width - kInset - width;
  const int centre_x = g.x + (g.width - width) / 2;
  const int top = g.y + kInset;
  const int bottom = g.y + g.height - kInset - height;
  const int centre_y = g.y + (g.height - height) / 2;
  // upper right, upper left, lower left, lower right, centre right, centre left, lower centre, upper centre,
  // centre
  const std::array<Box, 9> candidates{{{right, top, width, height},
                                       {left, top, width, height},
                                       {left, bottom, width, height},
                                       {right, bottom, width, height},
                                       {right, centre_y, width, height},
                                       {left, centre_y, width, height},
                                       {centre_x, bottom, width, height},
                                       {centre_x, top, width, height},
                                       {centre_x, centre_y, width, height}}};
  Box best = candidates.front();
  long best_cost = covered_pixels(best, g, occupancy);
  for (const Box& candidate : candidates) {
    if (best_cost == 0) break;
    const long cost = covered_pixels(candidate, g, occupancy);
    if (cost < best_cost) {
      best = candidate;
      best_cost = cost;
    }
  }
  return best;
}

void draw_swatch(cairo_t* cr, const LegendEntry& entry, int x, double centre_y, int row_height) {
  const double x1 = x + kSwatchWidth;
  const double width = std::min(entry.width_px, kMaxSwatchLineWidth);
  const double radius = std::max(2.0, row_height / 2.0 - 2);
  const double middle = (x + x1) / 2;
  cairo_new_path(cr);
  set_source(cr, entry.color);
  switch (entry.swatch) {
    case LegendEntry::Swatch::Line:
      set_stroke(cr, entry.style, width);
      cairo_move_to(cr, x + width / 2, centre_y);
      cairo_line_to(cr, x1 - width / 2, centre_y);
      cairo_stroke(cr);
      break;
    case LegendEntry::Swatch::Marker:
      cairo_arc(cr, middle, centre_y, std::min(1.5 * entry.width_px, radius), 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    case LegendEntry::Swatch::Disc:
      cairo_arc(cr, middle, centre_y, radius, 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    case LegendEntry::Swatch::Ring:
      set_stroke(cr, LineStyle::Solid, width);
      cairo_arc(cr, middle, centre_y, radius, 0, 2 * M_PI);
      cairo_stroke(cr);
      break;
    case LegendEntry::Swatch::Patch: fill_rect(cr, x, centre_y - radius, x1, centre_y + radius, entry.color); break;
  }
}

}  // namespace

std::vector<LegendEntry> legend_entries(const Panel& panel, const std::vector<Color>& series_colors) {
  std::vector<LegendEntry> entries;
  std::set<std::string> seen;
  auto add = [&](LegendEntry entry) {
    if (entry.label.empty() || !seen.insert(entry.label).second) return;
    entries.push_back(std::move(entry));
  };
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const Series& s = panel.series[i];
    const auto swatch = s.style == LineStyle::Markers ? LegendEntry::Swatch::Marker : LegendEntry::Swatch::Line;
    add({swatch, series_colors[i], s.style, s.width_px, s.label});
  }
  for (const Circle& c : panel.circles) {
    add({c.filled ? LegendEntry::Swatch::Disc : LegendEntry::Swatch::Ring, c.color, LineStyle::Solid, c.width_px,
         c.label});
  }
  for (const Segment& s : panel.segments)
    add({LegendEntry::Swatch::Line, s.color, LineStyle::Solid, s.width_px, s.label});
  for (const Band& b : panel.bands) add({LegendEntry::Swatch::Patch, b.color, LineStyle::Solid, 1.0, b.label});
  return entries;
}

void draw_legend(cairo_t* cr, Text& text, const std::vector<LegendEntry>& entries,
                 const PanelGeometry& geometry, const std::vector<std::uint8_t>& occupancy, int font_px) {
  if (entries.empty()) return;
  const int row_height = text.line_height(font_px) + 4;
  int widest_label = 0;
  for (const LegendEntry& entry : entries)
    widest_label = std::max(widest_label, text.advance(entry.label, font_px));
  const int width = 2 * kPadding + kSwatchWidth + kSwatchGap + widest_label;
  const int height = 2 * kPadding + static_cast<int>(entries.size()) * row_height;
  const Box box = best_box(width, height, geometry, occupancy);

  fill_rect(cr, box.x, box.y, box.x + box.width, box.y + box.height, kBoxFill);
  fill_rect(cr, box.x, box.y, box.x + box.width, box.y + 1, kBoxBorder);
  fill_rect(cr, box.x, box.y + box.height - 1, box.x + box.width, box.y + box.height, kBoxBorder);
  fill_rect(cr, box.x, box.y + 1, box.x + 1, box.y + box.height - 1, kBoxBorder);
  fill_rect(cr, box.x + box.width - 1, box.y + 1, box.x + box.width, box.y + box.height - 1, kBoxBorder);

  // Swatches are clipped to the box, which itself stays inside the plot area unless it is too big to fit.
  cairo_save(cr);
  cairo_rectangle(cr, box.x + 1, box.y + 1, box.width - 2, box.height - 2);
  cairo_clip(cr);
  const double centre_offset = (text.ascent(font_px) - text.descent(font_px)) / 2.0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double centre_y = box.y + kPadding + (static_cast<double>(i) + 0.5) * row_height;
    draw_swatch(cr, entries[i], box.x + kPadding, centre_y, row_height);
    const int baseline = static_cast<int>(std::lround(centre_y + centre_offset));
    text.draw(entries[i].label, font_px, box.x + kPadding + kSwatchWidth + kSwatchGap, baseline,
              Align::Left, kTextColor);
  }
  cairo_restore(cr);
}

}  // namespace trellis::plot
