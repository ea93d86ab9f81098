#include "io/plot/figure_checks.h"

#include <cmath>
#include <stdexcept>

namespace trellis::plot {
namespace {

constexpr int kMinWidth = 120;
constexpr int kMinPanelHeight = 60;
constexpr double kMaxLineWidth = 100;

void check_width(double width_px, const std::string& what) {
  if (!(width_px > 0 && width_px <= kMaxLineWidth)) {
    throw std::invalid_argument(what + ": width_px must be in (0, " + std::to_string(kMaxLineWidth) + "], got " +
                                std::to_string(width_px));
  }
}

std::string quoted_label(const std::string& label) { return label.empty() ? "" : " '" + label + "'"; }

}  // namespace

std::string panel_context(std::size_t index, const Panel& panel) {
  std::string text = "panel " + std::to_string(index + 1);
  if (!panel.title.empty()) text += " ('" + panel.title + "')";
  return text;
}

void check_figure(const Figure& figure) {
  if (figure.width_px < kMinWidth || figure.width_px > kMaxImageSide) {
    throw std::invalid_argument("figure width_px " + std::to_string(figure.width_px) + " is outside " +
                                std::to_string(kMinWidth) + ".." + std::to_string(kMaxImageSide));
  }
  if (!(figure.font_size_px >= 4 && figure.font_size_px <= 200)) {
    throw std::invalid_argument("figure font_size_px " + std::to_string(figure.font_size_px) +
                                " is outside 4..200");
  }
  long total_height = 0;
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    const std::string context = panel_context(p, panel);
    const int height = panel.height_px.value_or(figure.panel_height_px);
    if (height < kMinPanelHeight || height > kMaxImageSide) {
      throw std::invalid_argument(context + ": height " + std::to_string(height) + " px is outside " +
                                  std::to_string(kMinPanelHeight) + ".." + std::to_string(kMaxImageSide));
    }
    total_height += height;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      const std::string what = context + ", series " + std::to_string(s + 1) + quoted_label(series.label);
      if (series.x.size() != series.y.size()) {
        throw std::invalid_argument(what + " has " + std::to_string(series.x.size()) + " x values but " +
                                    std::to_string(series.y.size()) + " y values");
      }
      check_width(series.width_px, what);
    }
    for (std::size_t c = 0; c < panel.circles.size(); ++c) {
      check_width(panel.circles[c].width_px,
                  context + ", circle " + std::to_string(c + 1) + quoted_label(panel.circles[c].label));
    }
    for (std::size_t s = 0; s < panel.segments.size(); ++s) {
      check_width(panel.segments[s].width_px,
                  context + ", segment " + std::to_string(s + 1) + quoted_label(panel.segments[s].label));
    }
  }
  if (total_height > kMaxImageSide) {
    throw std::invalid_argument("figure is " + std::to_string(total_height) + " px tall; at most " +
                                std::to_string(kMaxImageSide) + " px are supported");
  }
}

}  // namespace trellis::plot
