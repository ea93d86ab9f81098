#pragma once
// The axes of a panel: grid lines (under the data), then the frame, outward ticks, tick labels, axis labels and
// panel title (over it); and the figure title. Lines here are one pixel wide on whole pixels:
// crisp in a PNG, and exact in SVG and PDF.

#include <cairo.h>

#include "io/plot/figure.h"
#include "io/plot/layout.h"
#include "io/plot/text.h"

namespace trellis::plot {

inline constexpr Color kTextColor{34, 34, 34};

void draw_grid(cairo_t* cr, const PanelLayout& layout);

void draw_axes(cairo_t* cr, Text& text, const FigureLayout& figure, const PanelLayout& layout,
               const Panel& panel);

void draw_figure_title(Text& text, const FigureLayout& figure, const std::string& title);

}  // namespace trellis::plot
