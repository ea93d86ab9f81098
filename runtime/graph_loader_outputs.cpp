// The top-level graph's metrics: and plots: sections. A variant's metric or plot of the same name replaces the
// base's.

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "runtime/graph_loader.h"
#include "runtime/input_file.h"
#include "runtime/output_formats.h"
#include "runtime/text_util.h"

namespace trellis::loading {
namespace fs = std::filesystem;

namespace {

// A panel's height is a multiple of the default panel height (300 px); the plot renderer draws panels of 60 px to
// 16384 px and figures up to 16384 px tall (io/plot/figure_checks.h), so these are checked here, before any run.
constexpr double kMinPanelHeight = 0.2;
constexpr double kMaxPanelHeight = 20;
constexpr double kMaxFigureHeight = 50;  // the sum of a figure's panel heights

// Files the run writes itself; a plot must not replace them.
const std::set<std::string> kRunFiles = {"signals.csv", "metrics.json", "graph.yaml"};

// Why a plot's file name is not a figure inside the run folder, or "" when it is.
bool is_plot_format(const std::string& name) {
  return std::find(kPlotFormats.begin(), kPlotFormats.end(), name) != kPlotFormats.end();
}

std::string plot_file_problem(const std::string& name) {
  if (name.empty()) return "names no file";
  const fs::path path(name);
  if (path.is_absolute()) return "is an absolute path; plots are written inside the run folder";
  if (path.has_parent_path()) return "is not a plain file name; plots are written inside the run folder, without folders";
  if (name == "." || name == "..") return "is not a file name";
  if (kRunFiles.count(name)) return "is a file the run writes itself (signals.csv, metrics.json, graph.yaml)";
  const std::string extension = path.extension().string();
  if (extension.empty() || !is_plot_format(extension.substr(1))) return "must end in .png, .svg or .pdf";
  return "";
}

}  // namespace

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
    check_keys(m, file, {"signal", "reduce", "from", "until", "while"}, "metric '" + spec.name + "'");
    auto ref = ref_of(m["signal"], file, "");
    if (!ref) continue;
    spec.signal = *ref;
    spec.reduce = text_of(m["reduce"], file, "a reduction");
    auto time_of = [&](const char* key) -> std::optional<double> {
      const YAML::Node t = m[key];
      double value = NAN;
      try {
        value = t.as<double>();
      } catch (const YAML::Exception&) {
      }
      if (std::isfinite(value)) return value;
      sink_.error(loc_of(t, file), "metric '" + spec.name + "': '" + key + "' is a finite time in seconds");
      return std::nullopt;
    };
    if (m["from"] && !(spec.from_time = time_of("from"))) continue;
    if (m["until"] && !(spec.until_time = time_of("until"))) continue;
    spec.from_loc = m["from"] ? loc_of(m["from"], file) : spec.loc;
    spec.until_loc = m["until"] ? loc_of(m["until"], file) : spec.loc;
    if (spec.from_time && spec.until_time && *spec.from_time > *spec.until_time) {
      sink_.error(loc_of(m["until"], file), "metric '" + spec.name + "': 'until' is before 'from'");
      continue;
    }
    if (m["while"] && !(spec.gate = parse_metric_gate(m["while"], file, spec.name))) continue;
    // A variant (base:) redefines a metric by giving it the same name.
    std::erase_if(g_.metrics, [&](const MetricSpec& old) { return old.name == spec.name; });
    g_.metrics.push_back(std::move(spec));
  }
}

// `while: SIGNAL` or `while: {signal: SIGNAL, equals: V or [V, ...], after: SECONDS}` (MetricGateSpec).
std::optional<MetricGateSpec> Loader::parse_metric_gate(const YAML::Node& gate, const std::string& file,
                                                        const std::string& metric) {
  const std::string where = "metric '" + metric + "': 'while'";
  MetricGateSpec spec;
  spec.loc = loc_of(gate, file);
  if (gate.IsScalar()) {
    auto ref = ref_of(gate, file, "");
    if (!ref) return std::nullopt;
    spec.signal = *ref;
    return spec;
  }
  if (!gate.IsMap() || !gate["signal"]) {
    sink_.error(spec.loc, where + " is a signal 'block.port[i]' or a map {signal, equals, after}");
    return std::nullopt;
  }
  check_keys(gate, file, {"signal", "equals", "after"}, where);
  auto ref = ref_of(gate["signal"], file, "");
  if (!ref) return std::nullopt;
  spec.signal = *ref;
  auto finite = [](const YAML::Node& n, double& value) {
    if (!n.IsScalar()) return false;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      return false;
    }
    return std::isfinite(value);
  };
  if (const YAML::Node equals = gate["equals"]) {
    spec.equals_loc = loc_of(equals, file);
    const bool list = equals.IsSequence();
    for (std::size_t i = 0; i < (list ? equals.size() : 1); ++i) {
      double value = NAN;
      if (!finite(list ? equals[i] : equals, value)) {
        sink_.error(loc_of(list ? equals[i] : equals, file), where + ": 'equals' is a finite number or a list of them, one per element of the signal");
        return std::nullopt;
      }
      spec.equals.push_back(value);
    }
    if (spec.equals.empty()) {
      sink_.error(loc_of(equals, file), where + ": 'equals' is an empty list; give one value per element of the signal");
      return std::nullopt;
    }
  }
  if (const YAML::Node after = gate["after"]) {
    if (!finite(after, spec.after) || spec.after < 0) {
      sink_.error(loc_of(after, file), where + ": 'after' is a finite time in seconds, 0 or more");
      return std::nullopt;
    }
  }
  return spec;
}

void Loader::parse_plots(const YAML::Node& plots, const std::string& file, const std::string& base_dir) {
  if (!plots.IsSequence()) {
    sink_.error(loc_of(plots, file), "'plots' must be a list of figures {file, panels}");
    return;
  }
  for (const YAML::Node& p : plots) {
    if (!p.IsMap() || !p["file"] || !p["panels"] || !p["panels"].IsSequence()) {
      sink_.error(loc_of(p, file), "a plot needs 'file' (a .png, .svg or .pdf name) and a list of 'panels'");
      continue;
    }
    check_keys(p, file, {"file", "formats", "title", "panels"}, "a plot");
    PlotSpec plot;
    plot.loc = loc_of(p, file);
    plot.file = text_of(p["file"], file, "a figure file name");
    if (p["file"].IsScalar()) {
      if (const std::string problem = plot_file_problem(plot.file); !problem.empty()) {
        sink_.error(loc_of(p["file"], file), "plot file '" + excerpt(plot.file) + "' " + problem);
      } else {
        plot.formats = {fs::path(plot.file).extension().string().substr(1)};
      }
    }
    if (const YAML::Node formats = p["formats"]) {
      if (auto list = formats_of(formats, file, kPlotFormats, "plot '" + excerpt(plot.file) + "': 'formats'"))
        plot.formats = *list;
    }
    if (p["title"]) plot.title = text_of(p["title"], file, "a title");
    double figure_height = 0;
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
      } catch (const YAML::Exception&) {
        sink_.error(loc_of(q["xy"], file), "panel 'xy' is true or false");
      }
      if (const YAML::Node h = q["height"]) {
        double height = NAN;
        try {
          height = h.as<double>();
        } catch (const YAML::Exception&) {
        }
        if (height >= kMinPanelHeight && height <= kMaxPanelHeight) {
          panel.height_scale = height;
        } else {
          sink_.error(loc_of(h, file), "panel 'height' is a multiple of the default panel height, in [0.2, 20]");
        }
      }
      figure_height += panel.height_scale;
      if (const YAML::Node bg = q["background"]) {
        const std::string rel = text_of(bg, file, "a scene file path");
        // Absolute, as file parameters are (param_convert.cpp): the run folder's graph.yaml must name the same file.
        const fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
        panel.background = fs::absolute(path).lexically_normal().string();
        std::string why;
        if (bg.IsScalar() && !read_input_file(panel.background, why))
          sink_.error(loc_of(bg, file), "cannot read the panel's background scene file: " + why);
      }
      if (q["obstacles"]) panel.obstacles = ref_of(q["obstacles"], file, "");
      if ((q["background"] || q["obstacles"]) && !panel.xy)
        sink_.error(panel.loc, "a panel's 'background' and 'obstacles' are drawn in XY panels; add 'xy: true'");
      for (const char* list : {"series", "bands"}) {
        if (q[list] && !q[list].IsSequence())
          sink_.error(loc_of(q[list], file), std::string("a panel's '") + list + "' is a list, found " + yaml_type_name(q[list]));
      }
      if (const YAML::Node series = q["series"]; series && series.IsSequence()) {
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
      if (const YAML::Node bands = q["bands"]; bands && bands.IsSequence()) {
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
    if (figure_height > kMaxFigureHeight)
      sink_.error(plot.loc, "the panels of plot '" + excerpt(plot.file) +
                                "' are more than 50 default panel heights tall together, more than one image holds");
    // A variant (base:) redefines a figure by giving it the same file name.
    std::erase_if(g_.plots, [&](const PlotSpec& x) { return x.file == plot.file; });
    g_.plots.push_back(std::move(plot));
  }
}

std::optional<std::vector<std::string>> Loader::formats_of(const YAML::Node& list, const std::string& file,
                                                           const std::vector<std::string>& allowed,
                                                           const std::string& what) {
  std::string all;
  for (const std::string& a : allowed) all += (all.empty() ? "" : ", ") + a;
  if (!list.IsSequence() || list.size() == 0) {
    sink_.error(loc_of(list, file), what + " is a list of one or more of: " + all + " (e.g. [" + allowed.front() + ", " +
                                        allowed.back() + "])");
    return std::nullopt;
  }
  std::vector<std::string> formats;
  for (const YAML::Node& f : list) {
    const std::string name = f.IsScalar() ? f.Scalar() : "";
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      sink_.error(loc_of(f, file), what + ": '" + excerpt(name) + "' is not one of " + all);
      return std::nullopt;
    }
    if (std::find(formats.begin(), formats.end(), name) != formats.end()) {
      sink_.error(loc_of(f, file), what + ": '" + name + "' is listed twice");
      return std::nullopt;
    }
    formats.push_back(name);
  }
  return formats;
}

}  // namespace trellis::loading
