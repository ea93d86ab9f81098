// One figure as PNG, SVG and PDF: each file is whole and well formed, of the size figure_geometry() reports,
// and holds what was drawn (the series' colour and dashes, the text's glyphs, the embedded font).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "io/plot/figure.h"
#include "tests/plot/rendered_png.h"

namespace trellis::plot {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Every element closed in order: the XML is well formed as far as tags go (Cairo writes no CDATA or comments
// containing '<').
bool tags_balance(const std::string& xml) {
  std::vector<std::string> open;
  const std::regex tag(R"(<(/?)([A-Za-z_][\w:.-]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (m[3].length() > 0) continue;  // <x/>
    if (m[1].length() == 0) {
      open.push_back(m[2]);
    } else if (open.empty() || open.back() != m[2]) {
      return false;
    } else {
      open.pop_back();
    }
  }
  return open.empty();
}

Figure test_figure() {
  Figure figure;
  figure.width_px = 640;
  figure.title = "formats";
  Panel panel;
  panel.xlabel = "t [s]";
  panel.ylabel = "λ";
  panel.series.push_back({.x = {0, 1, 2, 3}, .y = {0, 1, 0, 1}, .label = "red", .color = Color{255, 0, 0}});
  panel.series.push_back({.x = {0, 3}, .y = {0.5, 0.5}, .label = "dashed", .color = Color{0, 0, 255},
                          .style = LineStyle::Dashed});
  figure.panels.push_back(panel);
  return figure;
}

class PlotFormats : public ::testing::Test {
 protected:
  std::string dir = ::testing::TempDir();
  std::string path(const std::string& name) { return (std::filesystem::path(dir) / ("trellis_formats_" + name)).string(); }
};

TEST_F(PlotFormats, NamesAndExtensions) {
  for (Format f : {Format::Png, Format::Svg, Format::Pdf}) EXPECT_EQ(format_named(format_name(f)), f);
  EXPECT_FALSE(format_named("PNG"));
  EXPECT_FALSE(format_named("gif"));
}

TEST_F(PlotFormats, PngHasTheReportedSizeAndTheSeriesColours) {
  const Figure figure = test_figure();
  const FigureGeometry geometry = figure_geometry(figure);
  write_figure(figure, path("a.png"), Format::Png);
  const test_support::RenderedPng png = test_support::read_png(path("a.png"));
  EXPECT_EQ(png.width, geometry.width);
  EXPECT_EQ(png.height, geometry.height);
  int red = 0, blue = 0;
  for (const auto& p : png.pixels) {
    red += p.r > 230 && p.g < 40 && p.b < 40;
    blue += p.b > 230 && p.r < 40 && p.g < 40;
  }
  EXPECT_GT(red, 300);
  EXPECT_GT(blue, 100);
  std::filesystem::remove(path("a.png"));
}

TEST_F(PlotFormats, SvgIsWellFormedWithTheSeriesAndTheText) {
  const Figure figure = test_figure();
  const FigureGeometry geometry = figure_geometry(figure);
  write_figure(figure, path("a.svg"), Format::Svg);
  const std::string svg = read_text(path("a.svg"));
  EXPECT_TRUE(tags_balance(svg));
  EXPECT_NE(svg.find("width=\"" + std::to_string(geometry.width) + "px\""), std::string::npos) << svg.substr(0, 300);
  EXPECT_NE(svg.find("height=\"" + std::to_string(geometry.height) + "px\""), std::string::npos);
  EXPECT_NE(svg.find("rgb(100%,0%,0%)"), std::string::npos);  // the red series
  EXPECT_NE(svg.find("rgb(0%,0%,100%)"), std::string::npos);  // the blue one
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  std::filesystem::remove(path("a.svg"));
}

TEST_F(PlotFormats, SvgTextIsOneGlyphPerCharacter) {
  // A figure of a title only: Cairo writes each glyph once as a symbol (and the font's glyph 0, .notdef, which
  // every subset starts with) and uses it once per character.
  Figure figure;
  figure.title = "ABBA";
  write_figure(figure, path("title.svg"), Format::Svg);
  const std::string svg = read_text(path("title.svg"));
  EXPECT_EQ(count_of(svg, "<symbol "), 2 + 1);
  EXPECT_EQ(count_of(svg, "xlink:href=\"#glyph"), 4);
  std::filesystem::remove(path("title.svg"));
}

TEST_F(PlotFormats, PdfIsWholeWithItsPageSizeAndTheFont) {
  const Figure figure = test_figure();
  const FigureGeometry geometry = figure_geometry(figure);
  write_figure(figure, path("a.pdf"), Format::Pdf);
  const std::string pdf = read_text(path("a.pdf"));
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find("%%EOF", pdf.size() - 8), std::string::npos);
  // startxref names the byte offset of the cross-reference table.
  const std::smatch start = [&] {
    std::smatch m;
    std::regex_search(pdf, m, std::regex(R"(startxref\s+(\d+)\s+%%EOF\s*$)"));
    return m;
  }();
  ASSERT_FALSE(start.empty());
  EXPECT_EQ(pdf.compare(std::stoul(start[1]), 4, "xref"), 0);
  EXPECT_EQ(count_of(pdf, "/Type /Page\n") + count_of(pdf, "/Type /Page "), 1);
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 " + std::to_string(geometry.width) + " " + std::to_string(geometry.height) + " ]"),
            std::string::npos);
  EXPECT_TRUE(std::regex_search(pdf, std::regex(R"(/BaseFont /[A-Z]{6}\+DejaVuSans)")));
  std::filesystem::remove(path("a.pdf"));
}

TEST_F(PlotFormats, AFailedWriteLeavesNoFileBehind) {
  const std::string blocked = path("not_a_dir");
  std::ofstream(blocked) << "x";
  for (Format f : {Format::Png, Format::Svg, Format::Pdf}) {
    const std::string target = blocked + "/figure." + format_name(f);
    EXPECT_THROW(write_figure(test_figure(), target, f), std::runtime_error);
  }
  std::filesystem::remove(blocked);
}

}  // namespace
}  // namespace trellis::plot
