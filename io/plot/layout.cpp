#include "io/plot/layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/plot/axis_range.h"
#include "io/plot/figure_checks.h"

namespace trellis::plot {
namespace {

constexpr int kMinPlotSide = 20;
constexpr int kMinRightMargin = 16;
constexpr int kXTickSpacingPx = 80;  // aim for about one x tick per this many pixels
constexpr int kYTickSpacingPx = 40;
constexpr int kLabelClearancePx = 12;  // between neighbouring x tick labels
constexpr int kMarginPasses = 5;

TextSizes text_sizes(double base) {
  auto scaled = [base](double factor) { return std::max(4, static_cast<int>(std::lround(base * factor))); };
  return {scaled(12.0 / 13), scaled(1.0), scaled(12.0 / 13), scaled(14.0 / 13), scaled(17.0 / 13)};
}

// The densest nice ticks with at least two and at most `most` (and about one per spacing_px) inside the limits,
// whose labels keep `clearance` apart (label extent measured by `extent`). nice_ticks() bounds the ticks that
// cover the limits, up to two more than those inside, hence the search from upper + 2 down.
template <typename Extent>
AxisTicks choose_ticks(const Limits& limits, int length_px, int spacing_px, int most, Extent extent,
                       int clearance) {
  const double span = limits.second - limits.first;
  const std::size_t upper = static_cast<std::size_t>(std::clamp(length_px / spacing_px, 3, most));
  for (std::size_t covering = upper + 2; covering >= 3; --covering) {
    AxisTicks candidate;
    candidate.ticks = ticks_within(nice_ticks(limits.first, limits.second, static_cast<int>(covering)),
                                   limits.first, limits.second);
    const std::size_t inside = candidate.ticks.values.size();
    if (inside > upper) continue;
    candidate.labels = tick_labels(candidate.ticks);
    int widest = 0;
    for (const std::string& label : candidate.labels) widest = std::max(widest, extent(label));
    const bool fits = widest + clearance <= candidate.ticks.step / span * length_px;
    if (inside >= 2 && fits) return candidate;
  }
  // Nothing fits (labels too long for the axis): the sparsest ticks, overlapping or not.
  AxisTicks sparsest;
  sparsest.ticks = ticks_within(nice_ticks(limits.first, limits.second, 3), limits.first, limits.second);
  sparsest.labels = tick_labels(sparsest.ticks);
  return sparsest;
}

struct Margins {
  int y_tick_labels = 0;  // width reserved for the widest y tick label
  int right = kMinRightMargin;
};

struct Pass {
  std::vector<PanelLayout> panels;
  Margins needed;
};

Pass lay_out_panels(const Figure& figure, Text& text, const TextSizes& sizes, int first_top,
                    int left_fixed, const Margins& margins) {
  Pass pass;
  const int tick_line = text.line_height(sizes.tick);
  const int label_line = text.line_height(sizes.label);
  const int title_line = text.line_height(sizes.title);
  int top = first_top;
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    const std::string context = panel_context(p, panel);
    PanelLayout layout;
    layout.top = top;
    layout.height = panel.height_px.value_or(figure.panel_height_px);
    top += layout.height;

    PanelGeometry& g = layout.geometry;
    g.x = left_fixed + margins.y_tick_labels + kTickLabelGap + kTickLength + 1;  // + 1: the frame
    g.y = layout.top + kOuterPad + (panel.title.empty() ? 0 : title_line + kTitleGap) + 1;
    const int bottom_block = 1 + kTickLength + kTickLabelGap + tick_line +
                             (panel.xlabel.empty() ? 0 : kAxisLabelGap + label_line) + kOuterPad;
    g.width = figure.width_px - margins.right - 1 - g.x;
    g.height = layout.top + layout.height - bottom_block - g.y;
    if (g.width < kMinPlotSide || g.height < kMinPlotSide) {
      throw std::invalid_argument(context + ": " + std::to_string(figure.width_px) + "x" +
                                  std::to_string(layout.height) + " px leaves a plot area of only " +
                                  std::to_string(g.width) + "x" + std::to_string(g.height) +
                                  " px; make the figure wider or the panel taller");
    }
    const AxisLimits limits = panel_limits(panel, g.width, g.height, context);
    g.xlim = limits.x;
    g.ylim = limits.y;

    layout.x_ticks = choose_ticks(
        g.xlim, g.width, kXTickSpacingPx, 12,
        [&](const std::string& label) { return text.advance(label, sizes.tick); }, kLabelClearancePx);
    layout.y_ticks = choose_ticks(
        g.ylim, g.height, kYTickSpacingPx, 10, [&](const std::string&) { return tick_line; }, 4);

    for (const std::string& label : layout.y_ticks.labels) {
      pass.needed.y_tick_labels = std::max(pass.needed.y_tick_labels, text.advance(label, sizes.tick));
    }
    if (!layout.x_ticks.labels.empty()) {
      // The last x label is centred on its tick and may stick out past the plot area's right edge.
      const double last_tick_px = g.x_to_pixel(layout.x_ticks.ticks.values.back());
      const double overhang =
          last_tick_px + text.advance(layout.x_ticks.labels.back(), sizes.tick) / 2.0 - (g.x + g.width);
      pass.needed.right = std::max(pass.needed.right, static_cast<int>(std::ceil(overhang)) + 4);
    }
    pass.panels.push_back(std::move(layout));
  }
  return pass;
}

}  // namespace

FigureLayout layout_figure(const Figure& figure, Text& text) {
  FigureLayout layout;
  layout.width = figure.width_px;
  layout.sizes = text_sizes(figure.font_size_px);
  if (!figure.title.empty()) {
    layout.title_height = kOuterPad + text.line_height(layout.sizes.figure_title);
  }
  layout.ylabel_column = kOuterPad;
  const bool any_ylabel = std::any_of(figure.panels.begin(), figure.panels.end(),
                                      [](const Panel& panel) { return !panel.ylabel.empty(); });
  const int left_fixed = kOuterPad + (any_ylabel ? text.line_height(layout.sizes.label) + kAxisLabelGap : 0);

  // Tick labels depend on the limits, which (for equal-aspect panels) depend on the plot width, which depends
  // on the labels: widen the margins until every label fits, which settles after one or two passes.
  Margins margins;
  Pass pass;
  for (int attempt = 0; attempt < kMarginPasses; ++attempt) {
    pass = lay_out_panels(figure, text, layout.sizes, layout.title_height, left_fixed, margins);
    if (pass.needed.y_tick_labels <= margins.y_tick_labels && pass.needed.right <= margins.right) break;
    margins.y_tick_labels = std::max(margins.y_tick_labels, pass.needed.y_tick_labels);
    margins.right = std::max(margins.right, pass.needed.right);
  }
  layout.panels = std::move(pass.panels);

  int height = layout.title_height;
  for (const PanelLayout& panel : layout.panels) height += panel.height;
  // A figure without panels is just its title band, or an empty panel-sized canvas.
  layout.height = height > 0 ? height : std::clamp(figure.panel_height_px, 1, kMaxImageSide);
  return layout;
}

}  // namespace trellis::plot
