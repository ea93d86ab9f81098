#pragma once
// Drawing a panel's data into its plot area: bands behind everything, then segments, circles and series in that
// order (paths on top of the scenery they move through), each clipped to the plot area.

#include <cstdint>
#include <vector>

#include "io/plot/coverage_mask.h"
#include "io/plot/figure.h"

namespace trellis::plot {

// The colour each series is drawn in: its own, or the next colour of the cycle among those without one.
std::vector<Color> series_colors(const Panel& panel);

// `mask` covers exactly the plot area of `geometry`.
void draw_bands(Image& image, CoverageMask& mask, const Panel& panel, const PanelGeometry& geometry);

// Marks every pixel the data covers in `occupancy` (one byte per plot-area pixel), for legend placement.
void draw_data(Image& image, CoverageMask& mask, const Panel& panel, const PanelGeometry& geometry,
               const std::vector<Color>& colors, std::vector<std::uint8_t>& occupancy);

}  // namespace trellis::plot
