#include "apps/trellis/plots.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "blocks/world/scene/orchard_scene.h"
#include "runtime/output_formats.h"

namespace trellis::cli {
namespace {

const plot::Color kObstacleBlue{31, 119, 180};
const plot::Color kSafeCircle{31, 119, 180, 160};

// The logged column of each selected element.
std::vector<int> columns_of(const SignalTable& table, const ResolvedSignal& signal, const PortRef& ref) {
  std::vector<int> columns;
  for (int i = 0; i < signal.width; ++i) {
    const int c = table.column(signal.column(i));
    if (c < 0) throw std::runtime_error("plot signal '" + ref.str() + "' is not in signals.csv");
    columns.push_back(c);
  }
  return columns;
}

std::vector<int> columns_of(const CompiledGraph& g, const SignalTable& table, const PortRef& ref) {
  return columns_of(table, g.resolve_signal(ref), ref);
}

plot::LineStyle style_of(const std::string& s) {
  if (s == "dashed") return plot::LineStyle::Dashed;
  if (s == "dotted") return plot::LineStyle::Dotted;
  if (s == "markers") return plot::LineStyle::Markers;
  return plot::LineStyle::Solid;
}

// A scene file under an XY panel: its tree rows and, unless the panel draws the simulated obstacles, the scene's
// static obstacles (cone and safe circle).
void draw_background(const std::string& path, bool with_obstacles, plot::Panel& panel) {
  laws::Scene scene;
  try {
    scene = laws::load_scene(path);
  } catch (const laws::SceneError& e) {
    throw std::runtime_error(std::string("plot background: ") + e.what());
  }
  bool first = true;
  for (const laws::Segment& row : scene.tree_rows) {
    panel.segments.push_back({row.a.x(), row.a.y(), row.b.x(), row.b.y(), plot::Color{46, 125, 50}, 3.0,
                              first ? "tree row" : ""});
    first = false;
  }
  if (!with_obstacles) return;
  first = true;
  for (const laws::SceneObstacle& o : scene.obstacles) {
    panel.circles.push_back({o.x, o.y, o.radius, kObstacleBlue, true, first ? "obstacle" : "", 1.0});
    panel.circles.push_back({o.x, o.y, o.safe_radius, kSafeCircle, false, first ? "safe radius" : "", 1.2});
    first = false;
  }
}

// Each record of an obstacle signal (fields x, y, r_safe) over the samples where it is present (r_safe > 0): a
// record that stays put is its safe circle, labelled with its name; one that moves is its path, labelled with its
// name, and its safe circle where it was last seen.
void draw_obstacles(const CompiledGraph& g, const SignalTable& table, const PortRef& ref, plot::Panel& panel) {
  const ResolvedSignal signal = g.resolve_signal(ref);
  const std::vector<int> columns = columns_of(table, signal, ref);
  const std::vector<std::string>& fields = signal.layout.fields;
  auto field = [&](const char* name) { return static_cast<int>(std::find(fields.begin(), fields.end(), name) - fields.begin()); };
  const int fx = field("x"), fy = field("y"), fr = field("r_safe");
  const int stride = static_cast<int>(fields.size());
  const int first_record = static_cast<int>(signal.layout.header.size());
  for (std::size_t r = 0; r < signal.layout.records.size(); ++r) {
    const int base = first_record + static_cast<int>(r) * stride;
    const std::vector<double>& xs = table.data[columns[base + fx]];
    const std::vector<double>& ys = table.data[columns[base + fy]];
    const std::vector<double>& rs = table.data[columns[base + fr]];
    plot::Series path;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      if (!(rs[i] > 0.0)) continue;
      path.x.push_back(xs[i]);
      path.y.push_back(ys[i]);
    }
    if (path.x.empty()) continue;  // never present: an empty slot
    const auto last = static_cast<std::ptrdiff_t>(path.x.size()) - 1;
    const double radius = *std::max_element(rs.begin(), rs.end());
    const bool moves = std::any_of(path.x.begin(), path.x.end(), [&](double x) { return x != path.x.front(); }) ||
                       std::any_of(path.y.begin(), path.y.end(), [&](double y) { return y != path.y.front(); });
    const std::string& name = signal.layout.records[r];
    if (!moves) {
      panel.circles.push_back({path.x.front(), path.y.front(), radius, kSafeCircle, false, name, 1.2});
      continue;
    }
    panel.circles.push_back({path.x[last], path.y[last], radius, plot::Color{120, 120, 120}, false, "", 1.0});
    path.label = name;
    path.style = plot::LineStyle::Dotted;
    panel.series.push_back(std::move(path));
  }
}

plot::Figure figure_of(const CompiledGraph& g, const SignalTable& table, const PlotSpec& p) {
  const std::vector<double>& time = table.data[0];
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
    if (!q.background.empty()) draw_background(q.background, !q.obstacles, panel);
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
    if (q.obstacles) draw_obstacles(g, table, *q.obstacles, panel);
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
  return figure;
}

}  // namespace

std::vector<std::pair<std::string, plot::Figure>> figures_of(const CompiledGraph& g, const SignalTable& table) {
  std::vector<std::pair<std::string, plot::Figure>> figures;
  for (const PlotSpec& p : g.spec.plots) figures.emplace_back(p.file, figure_of(g, table, p));
  return figures;
}

void render_plots(const CompiledGraph& g, const std::string& run_dir) {
  if (g.spec.plots.empty()) return;
  namespace fs = std::filesystem;
  const SignalTable table = read_signal_csv((fs::path(run_dir) / "signals.csv").string());
  const auto figures = figures_of(g, table);
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const PlotSpec& spec = g.spec.plots[i];
    const std::vector<std::string> files = figure_files(spec);
    for (std::size_t f = 0; f < files.size(); ++f) {
      // The loader accepts only the formats that format_named() knows.
      plot::write_figure(figures[i].second, (fs::path(run_dir) / files[f]).string(), *plot::format_named(spec.formats[f]));
    }
  }
}

}  // namespace trellis::cli
