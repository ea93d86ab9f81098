#pragma once
// trellis_plot: report-quality figures from plain data, drawn with Cairo as PNG, SVG or PDF. A Figure is a stack
// of Panels, top to bottom; each panel draws time series or XY data (lines, dashes, dots, markers), circles, line
// segments and shaded time intervals, with nice ticks, grid, labels and a legend. Build the structs, then call
// write_figure().
//
// Non-finite values never crash the renderer: a NaN or infinite point breaks a line into pieces, and circles or
// segments with non-finite geometry are skipped. Bands may use +-infinity for "from the left/right edge".
//
// Every member has an initializer, so designated initializers ({.x = t, .y = u, .label = "u"}) may leave any
// of them out without -Wextra's missing-initializer warnings.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/plot/color.h"

namespace trellis::plot {

// Found through fontconfig; Debian's fonts-dejavu-core provides it.
inline constexpr const char* kDefaultFontFamily = "DejaVu Sans";

enum class LineStyle { Solid, Dashed, Dotted, Markers };

struct Series {
  std::vector<double> x{}, y{};  // same length
  std::string label{};           // empty: not in the legend
  std::optional<Color> color{};  // none: the next colour of the tab10 cycle (counted per panel)
  double width_px = 1.5;         // line width; markers are discs of three times this diameter
  LineStyle style = LineStyle::Solid;
};

struct Circle {
  double x = 0, y = 0, radius = 0;  // data units
  Color color = kTab10[7];
  bool filled = false;  // false: outline of width_px
  std::string label{};
  double width_px = 1.5;
};

struct Segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  Color color{90, 90, 90};
  double width_px = 1.0;
  std::string label{};
};

// A shaded interval x0..x1 across the full height of the panel, drawn behind everything else.
struct Band {
  double x0 = 0, x1 = 0;
  Color color = with_alpha(kTab10[1], 50);
  std::string label{};
};

using Limits = std::pair<double, double>;  // (low, high): low < high, both within +-1e300

struct Panel {
  std::string title{}, xlabel{}, ylabel{};
  std::vector<Series> series{};
  std::vector<Circle> circles{};
  std::vector<Segment> segments{};
  std::vector<Band> bands{};
  bool equal_aspect = false;  // one data unit is as many pixels on x as on y; widens one range to achieve it
  std::optional<Limits> xlim{}, ylim{};   // none: the data range plus the margin below
  double xmargin = 0.05, ymargin = 0.05;  // auto-range padding on each side, as a fraction of the data span
  bool legend = true;  // entries are the labelled items; the box goes to the corner that hides the least data
  std::optional<int> height_px{};  // overrides Figure::panel_height_px (XY panels often want more)
};

struct Figure {
  int width_px = 1000;
  int panel_height_px = 300;
  std::string title{};
  std::vector<Panel> panels{};  // stacked top to bottom, their plot areas aligned on the left
  double font_size_px = 13;     // axis labels; tick labels, titles and legend scale from it
  std::string font_family = kDefaultFontFamily;
};

// Where a panel ended up: its plot area in image pixels ([x, x + width) by [y, y + height), y down; the frame
// lies on the pixels just outside it) and its final axis limits, after auto-ranging and equal-aspect widening.
// The limits map onto the area's edges; pixel i spans [i, i + 1) and its centre is i + 0.5.
struct PanelGeometry {
  int x = 0, y = 0, width = 0, height = 0;
  Limits xlim{0, 1}, ylim{0, 1};

  double x_to_pixel(double value) const { return x + (value - xlim.first) / (xlim.second - xlim.first) * width; }
  double y_to_pixel(double value) const { return y + (ylim.second - value) / (ylim.second - ylim.first) * height; }
};

// The figure's size in pixels (one pixel is one point in SVG and PDF) and where each panel went.
struct FigureGeometry {
  int width = 0, height = 0;
  std::vector<PanelGeometry> panels{};  // one per Figure::panels entry, same order
};

enum class Format { Png, Svg, Pdf };

// "png", "svg", "pdf" (lower case, as in YAML and on the command line); none for anything else.
std::optional<Format> format_named(const std::string& name);
const char* format_name(Format format);  // "png", ...; the file extension without its dot

// Throws std::invalid_argument for an inconsistent figure (mismatched x/y lengths, bad limits or sizes; the
// message names the panel and series).
FigureGeometry figure_geometry(const Figure& figure);

// Draws the figure into `path` as `format`, through PATH.partial renamed once whole, so that a file under its own
// name is never half written. Throws what figure_geometry() throws, and std::runtime_error naming the file and
// the reason when Cairo fails or the file cannot be written.
void write_figure(const Figure& figure, const std::string& path, Format format);

}  // namespace trellis::plot
