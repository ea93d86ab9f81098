#pragma once
// Drawing a panel's data into its plot area with Cairo: bands behind everything, then segments, circles and
// series in that order (paths on top of the scenery they move through), each clipped to the plot area.

#include <cairo.h>

#include <cstdint>
#include <vector>

#include "io/plot/figure.h"

namespace trellis::plot {

// The colour each series is drawn in: its own, or the next colour of the cycle among those without one.
std::vector<Color> series_colors(const Panel& panel);

void draw_bands(cairo_t* cr, const Panel& panel, const PanelGeometry& geometry);

// Ink::Colour paints the data in its colours; Ink::Mask paints it opaque, for measuring what it covers.
enum class Ink { Colour, Mask };
void draw_data(cairo_t* cr, const Panel& panel, const PanelGeometry& geometry, const std::vector<Color>& colors,
               Ink ink = Ink::Colour);

// The data pixels of the plot area (one byte per pixel, row-major, 1 where at least a quarter covered): what
// the legend avoids.
std::vector<std::uint8_t> data_occupancy(const Panel& panel, const PanelGeometry& geometry,
                                         const std::vector<Color>& colors);

}  // namespace trellis::plot
