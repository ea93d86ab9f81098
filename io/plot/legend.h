#pragma once
// The legend of a panel: one row per distinct label (series first, then circles, segments and bands), in a
// box inside the plot area. Nine positions are tried, in matplotlib's "best" order starting top right, and the
// one covering the fewest data pixels wins.

#include <cairo.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/plot/figure.h"
#include "io/plot/text.h"

namespace trellis::plot {

struct LegendEntry {
  enum class Swatch { Line, Marker, Disc, Ring, Patch };
  Swatch swatch = Swatch::Line;
  Color color;
  LineStyle style = LineStyle::Solid;
  double width_px = 1.5;
  std::string label;
};

// Items with an empty label are left out; a label seen before (e.g. many segments labelled "tree row") is
// listed once, with its first item's look.
std::vector<LegendEntry> legend_entries(const Panel& panel, const std::vector<Color>& series_colors);

// `occupancy` marks the data pixels of the plot area (one byte per pixel, row-major).
void draw_legend(cairo_t* cr, Text& text, const std::vector<LegendEntry>& entries,
                 const PanelGeometry& geometry, const std::vector<std::uint8_t>& occupancy, int font_px);

}  // namespace trellis::plot
