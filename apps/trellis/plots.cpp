#include "apps/trellis/plots.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>

#include "io/plot/figure.h"
#include "runtime/signal_log.h"

namespace trellis::cli {
namespace {

// The logged columns of an output reference (one per selected element).
std::vector<int> columns_of(const CompiledGraph& g, const SignalTable& table, const PortRef& ref) {
  const auto [offset, width] = g.resolve_output(ref);
  (void)offset;
  const int begin = ref.sliced ? ref.begin : 0;
  std::vector<int> columns;
  for (int i = 0; i < width; ++i) {
    const int c = table.column(ref.block + "." + ref.port + "[" + std::to_string(begin + i) + "]");
    if (c < 0) throw std::runtime_error("plot signal '" + ref.str() + "' is not in signals.csv");
    columns.push_back(c);
  }
  return columns;
}

plot::LineStyle style_of(const std::string& s) {
  if (s == "dashed") return plot::LineStyle::Dashed;
  if (s == "dotted") return plot::LineStyle::Dotted;
  if (s == "markers") return plot::LineStyle::Markers;
  return plot::LineStyle::Solid;
}

// Tree rows and static obstacles from a scene file (the orchard description graphs share).
void draw_scene(const std::string& path, plot::Panel& panel) {
  YAML::Node scene;
  try {
    scene = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read scene '" + path + "': " + e.what());
  }
  bool first_row = true;
  for (const YAML::Node& row : scene["tree_rows"]) {
    const auto v = row.as<std::vector<double>>();
    if (v.size() != 4) throw std::runtime_error(path + ": a tree row is [x0, y0, x1, y1]");
    panel.segments.push_back({v[0], v[1], v[2], v[3], plot::Color{46, 125, 50}, 3.0, first_row ? "tree row" : ""});
    first_row = false;
  }
  bool first_obstacle = true;
  for (const YAML::Node& o : scene["obstacles"]) {
    const double x = o["x"].as<double>(), y = o["y"].as<double>();
    const double radius = o["radius"] ? o["radius"].as<double>() : 0.1;
    const double safe = o["safe_radius"] ? o["safe_radius"].as<double>() : 0.6;
    panel.circles.push_back({x, y, radius, plot::Color{31, 119, 180}, true, first_obstacle ? "obstacle" : "", 1.0});
    panel.circles.push_back({x, y, safe, plot::Color{31, 119, 180, 160}, false, first_obstacle ? "safe radius" : "", 1.2});
    first_obstacle = false;
  }
}

}  // namespace

void render_plots(const CompiledGraph& g, const std::string& run_dir) {
  if (g.spec.plots.empty()) return;
  namespace fs = std::filesystem;
  const SignalTable table = read_signal_csv((fs::path(run_dir) / "signals.csv").string());
  const std::vector<double>& time = table.data[0];
  for (const PlotSpec& p : g.spec.plots) {
    plot::Figure figure;
    figure.width_px = 1100;
    figure.title = p.title;
    for (const PanelSpec& q : p.panels) {
      plot::Panel panel;
      panel.title = q.title;
      panel.xlabel = q.xlabel.empty() && !q.xy ? "time [s]" : q.xlabel;
      panel.ylabel = q.ylabel;
      panel.equal_aspect = q.xy;
      panel.height_px = static_cast<int>(figure.panel_height_px * q.height_scale);
      if (!q.scene.empty()) draw_scene(q.scene, panel);
      for (const SeriesSpec& s : q.series) {
        const std::vector<int> ys = columns_of(g, table, s.y);
        std::vector<int> xs;
        if (s.x) xs = columns_of(g, table, *s.x);
        if (!xs.empty() && xs.size() != ys.size())
          throw std::runtime_error("plot '" + p.file + "': x and y of series '" + s.label + "' differ in width");
        for (std::size_t i = 0; i < ys.size(); ++i) {
          plot::Series series;
          series.x = xs.empty() ? time : table.data[xs[i]];
          series.y = table.data[ys[i]];
          series.label = ys.size() == 1 ? s.label : s.label + "[" + std::to_string(i) + "]";
          series.style = style_of(s.style);
          panel.series.push_back(std::move(series));
        }
      }
      for (const BandSpec& b : q.bands) {
        const int c = columns_of(g, table, b.signal).front();
        const std::vector<double>& v = table.data[c];
        bool labelled = false;
        for (std::size_t i = 0; i < v.size();) {
          if (v[i] == 0.0) {
            ++i;
            continue;
          }
          const std::size_t start = i;
          while (i < v.size() && v[i] != 0.0) ++i;
          plot::Band band;
          band.x0 = time[start];
          band.x1 = time[std::min(i, v.size() - 1)];
          band.label = labelled ? "" : b.label;
          labelled = true;
          panel.bands.push_back(band);
        }
      }
      figure.panels.push_back(std::move(panel));
    }
    plot::write_png(figure, (fs::path(run_dir) / p.file).string());
  }
}

}  // namespace trellis::cli
