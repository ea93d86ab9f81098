#pragma once
// Where everything goes: the figure title band, each panel's band, its plot area (left edges aligned across the
// stack, so time axes line up), final axis limits, and the ticks that fit without their labels colliding.

#include <string>
#include <vector>

#include "io/plot/figure.h"
#include "io/plot/text.h"
#include "io/plot/ticks.h"

namespace trellis::plot {

// Pixel sizes of the text roles, all derived from Figure::font_size_px.
struct TextSizes {
  int tick = 0, label = 0, legend = 0, title = 0, figure_title = 0;
};

struct AxisTicks {
  Ticks ticks;
  std::vector<std::string> labels;
};

struct PanelLayout {
  int top = 0, height = 0;  // the panel's horizontal band of the image
  PanelGeometry geometry;   // plot area and final limits
  AxisTicks x_ticks, y_ticks;
};

struct FigureLayout {
  int width = 0, height = 0;
  int title_height = 0;   // band above the first panel, 0 without a title
  int ylabel_column = 0;  // left edge of the rotated y-axis labels
  TextSizes sizes;
  std::vector<PanelLayout> panels;
};

// Spacing used by layout and painters alike.
inline constexpr int kOuterPad = 8;
inline constexpr int kTickLength = 5;
inline constexpr int kTickLabelGap = 3;
inline constexpr int kAxisLabelGap = 6;
inline constexpr int kTitleGap = 6;

// Throws std::invalid_argument (naming the panel) when a panel leaves no room for its plot area, and whatever
// panel_limits() throws for bad limits.
FigureLayout layout_figure(const Figure& figure, Text& text);

}  // namespace trellis::plot
