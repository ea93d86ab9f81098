// Whole figures, checked through the PNG file: written with write_figure, read back with Cairo's PNG reader,
// then inspected pixel by pixel, within colour tolerances, at positions computed from the reported panel geometry.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include "io/plot/figure.h"
#include "tests/plot/rendered_png.h"

namespace trellis::plot {
namespace {

constexpr Color kRed{255, 0, 0};
constexpr Color kBlue{0, 0, 255};

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("trellis_plot_" + name + ".png")).string();
}

using test_support::RenderedPng;
using test_support::Rgb;

struct Written {
  RenderedPng image;                  // read back from the file
  std::vector<PanelGeometry> panels;  // from figure_geometry()
};

Written write_and_read(const Figure& figure, const std::string& name) {
  const std::string path = temp_path(name);
  write_figure(figure, path, Format::Png);
  Written written{test_support::read_png(path), figure_geometry(figure).panels};
  std::filesystem::remove(path);
  return written;
}

bool is_colour(const RenderedPng& image, int x, int y, Color c, int tolerance = 60) {
  const Rgb& p = image.pixel(x, y);
  return std::abs(p.r - c.r) <= tolerance && std::abs(p.g - c.g) <= tolerance && std::abs(p.b - c.b) <= tolerance;
}

int row_of(const PanelGeometry& g, double y) { return static_cast<int>(std::floor(g.y_to_pixel(y))); }
int column_of(const PanelGeometry& g, double x) { return static_cast<int>(std::floor(g.x_to_pixel(x))); }

Panel line_panel(std::vector<double> x, std::vector<double> y, Color color, Limits xlim, Limits ylim) {
  Panel panel;
  panel.series.push_back({std::move(x), std::move(y), "", color, 2.0});
  panel.xlim = xlim;
  panel.ylim = ylim;
  panel.legend = false;
  return panel;
}

TEST(PlotRender, HorizontalRedLineAtZeroLightsItsRowInsideTheAxes) {
  Figure figure;
  figure.width_px = 500;
  figure.panels.push_back(line_panel({0, 10}, {0, 0}, kRed, {0, 10}, {-1, 1}));
  const Written out = write_and_read(figure, "red_line");
  const PanelGeometry& g = out.panels.at(0);
  const int row = row_of(g, 0);
  for (int x = g.x + 2; x < g.x + g.width - 2; ++x) {
    EXPECT_TRUE(is_colour(out.image, x, row, kRed, 10)) << "column " << x << " row " << row;
    for (int y = g.y; y < g.y + g.height; ++y) {
      if (std::abs(y - row) < 4) continue;
      ASSERT_FALSE(is_colour(out.image, x, y, kRed)) << "stray red at " << x << "," << y;
    }
  }
  for (int x = 0; x < g.x - 1; ++x) EXPECT_FALSE(is_colour(out.image, x, row, kRed)) << "red left of the axes";
}

TEST(PlotRender, LargerYIsHigherAndLargerXIsFurtherRight) {
  // Expected positions from the plot area alone, not from PanelGeometry's mapping, so a flipped axis shows.
  Figure figure;
  figure.width_px = 500;
  Panel panel = line_panel({0, 1}, {0.8, 0.8}, kRed, {0, 1}, {0, 1});
  panel.series.push_back({.x = {0.2, 0.2}, .y = {0, 1}, .color = kBlue, .width_px = 2.0});
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "orientation");
  const PanelGeometry& g = out.panels.at(0);
  const int red_row = static_cast<int>(g.y + 0.2 * g.height);
  const int blue_column = static_cast<int>(g.x + 0.2 * g.width);
  EXPECT_TRUE(is_colour(out.image, g.x + g.width / 2, red_row, kRed, 10));
  EXPECT_TRUE(is_colour(out.image, blue_column, g.y + g.height / 2, kBlue, 10));
}

TEST(PlotRender, EqualAspectGivesEqualPixelsPerUnit) {
  Figure figure;
  figure.width_px = 900;
  Panel panel;
  panel.equal_aspect = true;
  panel.height_px = 420;
  panel.circles.push_back({0, 0, 1, kBlue, true, ""});
  panel.legend = false;
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "equal_aspect");
  const PanelGeometry& g = out.panels.at(0);
  const double x_per_unit = g.width / (g.xlim.second - g.xlim.first);
  const double y_per_unit = g.height / (g.ylim.second - g.ylim.first);
  EXPECT_NEAR(x_per_unit, y_per_unit, 1e-9 * x_per_unit);

  int min_x = g.x + g.width, max_x = -1, min_y = g.y + g.height, max_y = -1;
  for (int y = g.y; y < g.y + g.height; ++y) {
    for (int x = g.x; x < g.x + g.width; ++x) {
      if (!is_colour(out.image, x, y, kBlue, 40)) continue;
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    }
  }
  ASSERT_GE(max_x, 0) << "circle not drawn";
  EXPECT_NEAR(max_x - min_x, max_y - min_y, 1);
  EXPECT_NEAR(max_x - min_x + 1, 2 * x_per_unit, 2);
}

TEST(PlotRender, NonFinitePointsLeaveAGapBetweenThePieces) {
  Figure figure;
  figure.width_px = 600;
  figure.panels.push_back(line_panel({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10},
                                     {0.5, 0.5, 0.5, 0.5, NAN, INFINITY, NAN, 0.5, 0.5, 0.5, 0.5}, kRed, {0, 10},
                                     {0, 1}));
  const Written out = write_and_read(figure, "nan_gap");
  const PanelGeometry& g = out.panels.at(0);
  const int row = row_of(g, 0.5);
  for (int x = column_of(g, 0.5); x <= column_of(g, 2.5); ++x) EXPECT_TRUE(is_colour(out.image, x, row, kRed, 10));
  for (int x = column_of(g, 7.5); x <= column_of(g, 9.5); ++x) EXPECT_TRUE(is_colour(out.image, x, row, kRed, 10));
  for (int x = column_of(g, 3) + 3; x <= column_of(g, 7) - 3; ++x) {
    for (int y = row - 3; y <= row + 3; ++y) EXPECT_FALSE(is_colour(out.image, x, y, kRed)) << x << "," << y;
  }
}

TEST(PlotRender, EmptyThingsRender) {
  Figure figure;
  figure.title = "nothing to see";
  figure.panels.emplace_back();  // no data at all
  Panel empty_series;
  empty_series.series.push_back({{}, {}, "empty"});
  empty_series.series.push_back({{NAN, NAN}, {1, 2}, "all NaN"});
  figure.panels.push_back(empty_series);
  Written out;
  EXPECT_NO_THROW(out = write_and_read(figure, "empty"));
  EXPECT_EQ(out.image.width, 1000);
  EXPECT_GT(out.image.height, 600);
  EXPECT_EQ(out.panels.size(), 2u);

  Figure no_panels;
  EXPECT_NO_THROW(out = write_and_read(no_panels, "no_panels"));
  EXPECT_GT(out.image.height, 0);
}

// The file's bytes; in SVG with Cairo's surface counter (<g id="surface12">, which counts the surfaces a process
// has made) blanked, since two figures drawn in one process get different ones.
std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return std::regex_replace(bytes, std::regex("id=\"surface[0-9]+\""), "id=\"surface\"");
}

TEST(PlotRender, SameFigureSameBytesInEveryFormat) {
  Figure figure;
  figure.title = "determinism";
  Panel panel;
  panel.title = "λ(t)";
  panel.xlabel = "t [s]";
  panel.ylabel = "λ";
  std::vector<double> t, y;
  for (int i = 0; i < 5000; ++i) {
    t.push_back(i * 0.01);
    y.push_back(std::sin(i * 0.013) + 0.1 * std::sin(i * 0.31));
  }
  panel.series.push_back({t, y, "λ"});
  panel.series.push_back({t, std::vector<double>(t.size(), 0.5), "limit", std::nullopt, 1.0, LineStyle::Dashed});
  panel.bands.push_back({10, 20, with_alpha(kTab10[1], 50), "scaling active"});
  figure.panels.push_back(panel);

  for (Format format : {Format::Png, Format::Svg, Format::Pdf}) {
    const std::string first = temp_path(std::string("first.") + format_name(format));
    const std::string second = temp_path(std::string("second.") + format_name(format));
    write_figure(figure, first, format);
    write_figure(figure, second, format);
    const std::string bytes = file_bytes(first);
    EXPECT_GT(bytes.size(), 1000u) << format_name(format);
    EXPECT_TRUE(bytes == file_bytes(second)) << format_name(format) << " files differ";
    EXPECT_FALSE(std::filesystem::exists(first + ".partial")) << format_name(format);
    std::filesystem::remove(first);
    std::filesystem::remove(second);
  }
}

TEST(PlotRender, InconsistentSeriesNameThePanelAndTheSeries) {
  Figure figure;
  Panel panel;
  panel.title = "speed";
  panel.series.push_back({{0, 1, 2}, {0, 1}, "u"});
  figure.panels.push_back(panel);
  try {
    figure_geometry(figure);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("panel 1 ('speed')"), std::string::npos) << message;
    EXPECT_NE(message.find("'u'"), std::string::npos) << message;
  }
  figure.panels[0].series[0] = {{0, 1}, {0, 1}, "u", std::nullopt, -1.0};
  EXPECT_THROW(figure_geometry(figure), std::invalid_argument);
}

TEST(PlotRender, UnwriteablePathIsNamed) {
  Figure figure;
  try {
    write_figure(figure, "/nonexistent-trellis-dir/out.png", Format::Png);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent-trellis-dir/out.png"), std::string::npos);
  }
}

TEST(PlotRender, HugeValuesRenderAndStillClipCorrectly) {
  Figure figure;
  figure.width_px = 500;
  Panel wild;  // auto-ranged over values near the largest double
  wild.series.push_back({{0, 1, 2, 3, 4}, {1e308, -1e308, 1e-308, INFINITY, -1.7e308}, "wild"});
  wild.circles.push_back({0, 0, 1e308, kBlue, false, ""});
  wild.segments.push_back({-1e308, 0, 1e308, 1e308});
  wild.bands.push_back({-INFINITY, INFINITY});
  figure.panels.push_back(wild);
  // Zoomed in on 0..1 while the line runs to 1e308 and back: clipping must happen before pixel arithmetic.
  figure.panels.push_back(line_panel({0, 1e308, 0}, {0.5, 0.5, 0.25}, kRed, {0, 1}, {0, 1}));
  Written out;
  ASSERT_NO_THROW(out = write_and_read(figure, "huge"));
  const PanelGeometry& g = out.panels.at(1);
  for (int x = g.x + 2; x < g.x + g.width - 2; ++x) EXPECT_TRUE(is_colour(out.image, x, row_of(g, 0.5), kRed, 10));
}

TEST(PlotRender, LongSeriesKeepPeaksWhenDecimated) {
  Figure figure;
  figure.width_px = 1200;
  for (int p = 0; p < 6; ++p) {
    std::vector<double> t(30000), y(30000);
    for (int i = 0; i < 30000; ++i) {
      t[i] = i;
      y[i] = 0.1 * std::sin(i * 0.01 * (p + 1));
    }
    y[12345] = 1;  // a single-sample spike: a stride-based decimation would usually miss it
    Panel panel = line_panel(t, y, kRed, {0, 29999}, {-0.2, 1.1});
    panel.title = "panel " + std::to_string(p);
    figure.panels.push_back(panel);
  }
  const Written out = write_and_read(figure, "long");
  ASSERT_EQ(out.image.height, 1800);
  for (const PanelGeometry& g : out.panels) {
    const int column = column_of(g, 12345);
    bool peak_lit = false;
    for (int x = column - 1; x <= column + 1; ++x) {
      for (int y = row_of(g, 1) - 2; y <= row_of(g, 1) + 2; ++y)
        peak_lit = peak_lit || is_colour(out.image, x, y, kRed);
    }
    EXPECT_TRUE(peak_lit);
  }
}

TEST(PlotRender, BandsShadeTheirIntervalOnly) {
  Figure figure;
  figure.width_px = 600;
  Panel panel;
  panel.xlim = Limits{0, 10};
  panel.ylim = Limits{0, 1};
  panel.bands.push_back({2, 4, {0, 160, 0, 120}, "active"});
  panel.bands.push_back({-INFINITY, 1, {0, 0, 200, 120}, "from the start"});
  panel.legend = false;
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "bands");
  const PanelGeometry& g = out.panels.at(0);
  const int row = row_of(g, 0.55);
  const Rgb& inside = out.image.pixel(column_of(g, 3.1), row);
  EXPECT_GT(inside.g, inside.r + 40);
  const Rgb& outside = out.image.pixel(column_of(g, 7.1), row);
  EXPECT_GE(outside.r, 250);
  EXPECT_GE(outside.g, 250);
  const Rgb& open_band = out.image.pixel(g.x, row);
  EXPECT_GT(open_band.b, open_band.r + 40);
}

TEST(PlotRender, DashedLinesHaveGapsAndSolidLinesDoNot) {
  Figure figure;
  figure.width_px = 600;
  Panel panel = line_panel({0, 10}, {0.3, 0.3}, kRed, {0, 10}, {0, 1});
  panel.series.push_back({{0, 10}, {0.7, 0.7}, "", kBlue, 2.0, LineStyle::Dashed});
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "dashes");
  const PanelGeometry& g = out.panels.at(0);
  int solid_gaps = 0, dashed_gaps = 0, dashed_lit = 0;
  for (int x = g.x + 5; x < g.x + g.width - 5; ++x) {
    solid_gaps += !is_colour(out.image, x, row_of(g, 0.3), kRed, 10);
    const bool lit = is_colour(out.image, x, row_of(g, 0.7), kBlue, 10);
    dashed_gaps += !lit;
    dashed_lit += lit;
  }
  EXPECT_EQ(solid_gaps, 0);
  EXPECT_GT(dashed_gaps, g.width / 6);
  EXPECT_GT(dashed_lit, g.width / 3);
}

TEST(PlotRender, MarkersLightTheirPointsOnly) {
  Figure figure;
  figure.width_px = 600;
  Panel panel = line_panel({}, {}, kRed, {0, 10}, {0, 1});
  panel.series[0] = {{2, 8}, {0.5, 0.5}, "", kRed, 2.0, LineStyle::Markers};
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "markers");
  const PanelGeometry& g = out.panels.at(0);
  EXPECT_TRUE(is_colour(out.image, column_of(g, 2), row_of(g, 0.5), kRed, 10));
  EXPECT_TRUE(is_colour(out.image, column_of(g, 8), row_of(g, 0.5), kRed, 10));
  EXPECT_FALSE(is_colour(out.image, column_of(g, 5), row_of(g, 0.5), kRed));
}

TEST(PlotRender, LegendMovesAwayFromTheData) {
  Figure figure;
  figure.width_px = 600;
  Panel panel;
  panel.xlim = Limits{0, 10};
  panel.ylim = Limits{0, 1};
  for (int i = 0; i < 9; ++i) {
    const double level = 0.55 + 0.05 * i;
    panel.series.push_back({{0, 10}, {level, level}, i < 3 ? "line " + std::to_string(i) : ""});
  }
  figure.panels.push_back(panel);
  const Written out = write_and_read(figure, "legend");
  const PanelGeometry& g = out.panels.at(0);
  int border_pixels = 0;
  for (int y = g.y; y < g.y + g.height; ++y) {
    for (int x = g.x; x < g.x + g.width; ++x) {
      const Rgb& p = out.image.pixel(x, y);
      if (p.r != 200 || p.g != 200 || p.b != 200) continue;  // the legend box border colour
      ++border_pixels;
      EXPECT_GT(y, g.y + g.height / 2) << "legend over the data at " << x << "," << y;
      EXPECT_LT(x, g.x + g.width / 2) << "legend not in the lower left at " << x << "," << y;
    }
  }
  EXPECT_GT(border_pixels, 100);
}

TEST(PlotRender, PanelHeightOverrideAndTextInk) {
  Figure figure;
  figure.width_px = 600;
  figure.title = "Trajectory";
  Panel time_panel;
  time_panel.ylabel = "r [m]";
  time_panel.xlabel = "t [s]";
  figure.panels.push_back(time_panel);
  Panel map;
  map.height_px = 520;
  figure.panels.push_back(map);
  const Written out = write_and_read(figure, "heights");
  const PanelGeometry& first = out.panels.at(0);
  EXPECT_GT(out.image.height, 300 + 520);
  EXPECT_GT(out.panels.at(1).height, first.height + 150);

  auto dark_pixels_in = [&](int x0, int y0, int x1, int y1) {
    int count = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) count += out.image.pixel(x, y).r < 120;
    }
    return count;
  };
  EXPECT_GT(dark_pixels_in(0, 0, out.image.width, first.y - 2), 30) << "figure title";
  EXPECT_GT(dark_pixels_in(0, first.y, 20, first.y + first.height), 20) << "y label";
  EXPECT_GT(
      dark_pixels_in(first.x, first.y + first.height + 12, first.x + first.width, first.y + first.height + 60), 30)
      << "x tick labels and x label";
}

}  // namespace
}  // namespace trellis::plot
