#include "io/plot/axes_painter.h"

#include <algorithm>
#include <cmath>

#include "io/plot/cairo_handles.h"

namespace trellis::plot {
namespace {

constexpr Color kFrameColor{64, 64, 64};
constexpr Color kGridColor{0, 0, 0, 28};

// The pixel column (or row) for a crisp line at continuous position p on an axis whose plot area spans pixels
// [start, start + length): positions at or before the first edge go onto the frame just outside it (start - 1),
// the rest onto the pixel containing them, so a tick at either limit lands on the frame.
int crisp_index(double p, int start, int length) {
  if (p <= start) return start - 1;
  return static_cast<int>(std::min(std::floor(p), static_cast<double>(start + length)));
}

}  // namespace

void draw_grid(cairo_t* cr, const PanelLayout& layout) {
  const PanelGeometry& g = layout.geometry;
  for (double tick : layout.x_ticks.ticks.values) {
    const int column = crisp_index(g.x_to_pixel(tick), g.x, g.width);
    if (column >= g.x && column < g.x + g.width)
      fill_rect(cr, column, g.y, column + 1, g.y + g.height, kGridColor);
  }
  for (double tick : layout.y_ticks.ticks.values) {
    const int row = crisp_index(g.y_to_pixel(tick), g.y, g.height);
    if (row >= g.y && row < g.y + g.height) fill_rect(cr, g.x, row, g.x + g.width, row + 1, kGridColor);
  }
}

void draw_axes(cairo_t* cr, Text& text, const FigureLayout& figure, const PanelLayout& layout,
               const Panel& panel) {
  const PanelGeometry& g = layout.geometry;
  const TextSizes& sizes = figure.sizes;
  const int left = g.x - 1;
  const int right = g.x + g.width;
  const int top = g.y - 1;
  const int bottom = g.y + g.height;
  fill_rect(cr, left, top, right + 1, top + 1, kFrameColor);
  fill_rect(cr, left, bottom, right + 1, bottom + 1, kFrameColor);
  fill_rect(cr, left, top + 1, left + 1, bottom, kFrameColor);
  fill_rect(cr, right, top + 1, right + 1, bottom, kFrameColor);

  const int x_label_baseline = bottom + 1 + kTickLength + kTickLabelGap + text.ascent(sizes.tick);
  for (std::size_t i = 0; i < layout.x_ticks.ticks.values.size(); ++i) {
    const double position = g.x_to_pixel(layout.x_ticks.ticks.values[i]);
    const int column = crisp_index(position, g.x, g.width);
    fill_rect(cr, column, bottom + 1, column + 1, bottom + 1 + kTickLength, kFrameColor);
    text.draw(layout.x_ticks.labels[i], sizes.tick, column + 0.5, x_label_baseline, Align::Center,
              kTextColor);
  }
  // Centring a label on a tick puts the middle of its line box there, which is close to the middle of digits.
  const double tick_label_centre_offset = (text.ascent(sizes.tick) - text.descent(sizes.tick)) / 2.0;
  for (std::size_t i = 0; i < layout.y_ticks.ticks.values.size(); ++i) {
    const int row = crisp_index(g.y_to_pixel(layout.y_ticks.ticks.values[i]), g.y, g.height);
    fill_rect(cr, left - kTickLength, row, left, row + 1, kFrameColor);
    const int baseline = static_cast<int>(std::lround(row + 0.5 + tick_label_centre_offset));
    text.draw(layout.y_ticks.labels[i], sizes.tick, left - kTickLength - kTickLabelGap, baseline,
              Align::Right, kTextColor);
  }

  const double centre_x = g.x + g.width / 2.0;
  if (!panel.xlabel.empty()) {
    const int baseline = x_label_baseline + text.descent(sizes.tick) + kAxisLabelGap + text.ascent(sizes.label);
    text.draw(panel.xlabel, sizes.label, centre_x, baseline, Align::Center, kTextColor);
  }
  if (!panel.ylabel.empty()) {
    text.draw_turned(panel.ylabel, sizes.label, figure.ylabel_column, g.y + g.height / 2.0,
                     kTextColor);
  }
  if (!panel.title.empty()) {
    const int baseline = top - kTitleGap - text.descent(sizes.title);
    text.draw(panel.title, sizes.title, centre_x, baseline, Align::Center, kTextColor);
  }
}

void draw_figure_title(Text& text, const FigureLayout& figure, const std::string& title) {
  if (title.empty()) return;
  const int baseline = kOuterPad + text.ascent(figure.sizes.figure_title);
  text.draw(title, figure.sizes.figure_title, figure.width / 2.0, baseline, Align::Center,
            kTextColor);
}

}  // namespace trellis::plot
