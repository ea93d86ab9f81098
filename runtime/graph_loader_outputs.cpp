// The top-level graph's metrics: and plots: sections. A variant's metric or plot of the same name replaces the
// base's.

#include <algorithm>
#include <filesystem>

#include "runtime/graph_loader.h"

namespace trellis::loading {
namespace fs = std::filesystem;

void Loader::parse_metrics(const YAML::Node& metrics, const std::string& file) {
  if (!metrics.IsMap()) {
    sink_.error(loc_of(metrics, file), "'metrics' must be a map of name to {signal, reduce}");
    return;
  }
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    const YAML::Node m = it->second;
    MetricSpec spec;
    spec.name = it->first.Scalar();
    spec.loc = loc_of(it->first, file);
    if (!m.IsMap() || !m["signal"] || !m["reduce"]) {
      sink_.error(loc_of(m, file), "metric '" + spec.name + "' needs 'signal' and 'reduce'");
      continue;
    }
    check_keys(m, file, {"signal", "reduce", "from", "until"}, "metric '" + spec.name + "'");
    auto ref = ref_of(m["signal"], file, "");
    if (!ref) continue;
    spec.signal = *ref;
    spec.reduce = text_of(m["reduce"], file, "a reduction");
    try {
      if (m["from"]) spec.from_time = m["from"].as<double>();
      if (m["until"]) spec.until_time = m["until"].as<double>();
    } catch (const YAML::Exception&) {
      sink_.error(loc_of(m, file), "metric '" + spec.name + "': 'from' and 'until' are times in seconds");
      continue;
    }
    // A variant (base:) redefines a metric by giving it the same name.
    std::erase_if(g_.metrics, [&](const MetricSpec& old) { return old.name == spec.name; });
    g_.metrics.push_back(std::move(spec));
  }
}

void Loader::parse_plots(const YAML::Node& plots, const std::string& file, const std::string& base_dir) {
  if (!plots.IsSequence()) {
    sink_.error(loc_of(plots, file), "'plots' must be a list of figures {file, panels}");
    return;
  }
  for (const YAML::Node& p : plots) {
    if (!p.IsMap() || !p["file"] || !p["panels"] || !p["panels"].IsSequence()) {
      sink_.error(loc_of(p, file), "a plot needs 'file' (a PNG name) and a list of 'panels'");
      continue;
    }
    check_keys(p, file, {"file", "title", "panels"}, "a plot");
    PlotSpec plot;
    plot.loc = loc_of(p, file);
    plot.file = text_of(p["file"], file, "a PNG file name");
    if (p["title"]) plot.title = text_of(p["title"], file, "a title");
    for (const YAML::Node& q : p["panels"]) {
      if (!q.IsMap()) {
        sink_.error(loc_of(q, file), "a panel is a map {title, series, ...}");
        continue;
      }
      check_keys(q, file, {"title", "xlabel", "ylabel", "xy", "background", "obstacles", "height", "series", "bands"},
                 "a panel");
      PanelSpec panel;
      panel.loc = loc_of(q, file);
      if (q["title"]) panel.title = text_of(q["title"], file, "a title");
      if (q["xlabel"]) panel.xlabel = text_of(q["xlabel"], file, "a label");
      if (q["ylabel"]) panel.ylabel = text_of(q["ylabel"], file, "a label");
      try {
        if (q["xy"]) panel.xy = q["xy"].as<bool>();
        if (q["height"]) panel.height_scale = q["height"].as<double>();
      } catch (const YAML::Exception&) {
        sink_.error(loc_of(q, file), "panel 'xy' is true/false and 'height' a number (a multiple of the default)");
      }
      if (q["background"]) {
        panel.background =
            (fs::path(base_dir) / text_of(q["background"], file, "a scene file path")).lexically_normal().string();
      }
      if (q["obstacles"]) panel.obstacles = ref_of(q["obstacles"], file, "");
      if ((q["background"] || q["obstacles"]) && !panel.xy)
        sink_.error(panel.loc, "a panel's 'background' and 'obstacles' are drawn in XY panels; add 'xy: true'");
      if (const YAML::Node series = q["series"]) {
        for (const YAML::Node& s : series) {
          SeriesSpec spec;
          if (s.IsScalar()) {
            auto r = ref_of(s, file, "");
            if (!r) continue;
            spec.y = *r;
            spec.label = s.Scalar();
          } else if (s.IsMap() && s["y"]) {
            check_keys(s, file, {"x", "y", "label", "style"}, "a series");
            auto y = ref_of(s["y"], file, "");
            if (!y) continue;
            spec.y = *y;
            if (s["x"]) spec.x = ref_of(s["x"], file, "");
            spec.label = s["label"] ? text_of(s["label"], file, "a label") : s["y"].Scalar();
            if (s["style"]) {
              spec.style = text_of(s["style"], file, "a line style");
              if (spec.style != "solid" && spec.style != "dashed" && spec.style != "dotted" && spec.style != "markers")
                sink_.error(loc_of(s["style"], file), "line style is one of: solid, dashed, dotted, markers");
            }
          } else {
            sink_.error(loc_of(s, file), "a series is 'block.port[i]' or a map {y, x, label, style}");
            continue;
          }
          panel.series.push_back(std::move(spec));
        }
      }
      if (const YAML::Node bands = q["bands"]) {
        for (const YAML::Node& b : bands) {
          if (!b.IsMap() || !b["signal"]) {
            sink_.error(loc_of(b, file), "a band is a map {signal, label}: shaded where the signal is non-zero");
            continue;
          }
          auto r = ref_of(b["signal"], file, "");
          if (!r) continue;
          panel.bands.push_back({*r, b["label"] ? text_of(b["label"], file, "a label") : b["signal"].Scalar()});
        }
      }
      plot.panels.push_back(std::move(panel));
    }
    // A variant (base:) redefines a figure by giving it the same file name.
    std::erase_if(g_.plots, [&](const PlotSpec& x) { return x.file == plot.file; });
    g_.plots.push_back(std::move(plot));
  }
}

}  // namespace trellis::loading
