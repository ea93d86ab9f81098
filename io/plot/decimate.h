#pragma once
// Reducing a series to what its pixels can show. The rule:
//  - a series is first split at every point with a non-finite x or y; each finite run is drawn on its own;
//  - a run with no more points than the plot area has pixel columns is drawn as is;
//  - a longer run whose x never decreases (a time series) keeps, per pixel column, its first, lowest, highest
//    and last point, in their original order (the "M4" rule): every peak stays visible and the line still
//    enters and leaves each column where the full data would;
//  - a longer run whose x goes back and forth (an XY path) drops each point that lies within a quarter pixel
//    of the previously kept one, and always keeps the last.

#include <vector>

#include "io/plot/figure.h"
#include "io/plot/geometry.h"

namespace trellis::plot {

// Maximal stretches of consecutive points whose x and y are both finite. Uses the first min(x, y) points.
std::vector<std::vector<Point>> finite_runs(const std::vector<double>& x, const std::vector<double>& y);

// Per pixel column of `geometry`: first, lowest, highest and last point. Points left or right of the plot area
// are treated as two more columns, so the line into and out of the area keeps its true slope.
std::vector<Point> decimate_columns(const std::vector<Point>& run, const PanelGeometry& geometry);

// Drops points within `min_distance_px` of the last kept one, measured in pixels of `geometry`.
std::vector<Point> thin_by_distance(const std::vector<Point>& run, const PanelGeometry& geometry,
                                    double min_distance_px);

// The rule above, applied to one finite run.
std::vector<Point> decimate_for_display(const std::vector<Point>& run, const PanelGeometry& geometry);

}  // namespace trellis::plot
