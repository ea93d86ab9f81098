// render() and write_png(): lays out the figure, then paints each panel back to front.

#include <cstdint>
#include <vector>

#include "io/plot/axes_painter.h"
#include "io/plot/canvas.h"
#include "io/plot/coverage_mask.h"
#include "io/plot/data_painter.h"
#include "io/plot/figure.h"
#include "io/plot/figure_checks.h"
#include "io/plot/layout.h"
#include "io/plot/legend.h"
#include "io/plot/png_encoder.h"
#include "io/plot/text.h"

namespace trellis::plot {
namespace {

constexpr Color kBackground{255, 255, 255};

void draw_panel(Image& image, TextRenderer& text, const FigureLayout& figure, const PanelLayout& layout,
                const Panel& panel) {
  const PanelGeometry& g = layout.geometry;
  CoverageMask mask(g.x, g.y, g.width, g.height);
  std::vector<std::uint8_t> occupancy(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), 0);
  const std::vector<Color> colors = series_colors(panel);

  draw_bands(image, mask, panel, g);
  draw_grid(image, layout);
  draw_data(image, mask, panel, g, colors, occupancy);
  draw_axes(image, text, figure, layout, panel);
  if (panel.legend) draw_legend(image, text, legend_entries(panel, colors), g, occupancy, figure.sizes.legend);
}

}  // namespace

Rendering render(const Figure& figure) {
  check_figure(figure);
  TextRenderer text(figure.font_path);
  const FigureLayout layout = layout_figure(figure, text);

  Rendering result;
  result.image = Image(layout.width, layout.height);
  fill_image(result.image, kBackground);
  draw_figure_title(result.image, text, layout, figure.title);
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    draw_panel(result.image, text, layout, layout.panels[i], figure.panels[i]);
    result.panels.push_back(layout.panels[i].geometry);
  }
  return result;
}

void write_png(const Figure& figure, const std::string& path) { write_png_file(render(figure).image, path); }

}  // namespace trellis::plot
