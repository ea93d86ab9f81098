#include "apps/trellis/sweep/campaign_plots.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "apps/trellis/sweep/run_table.h"
#include "io/plot/figure.h"

namespace trellis::sweep {
namespace {

namespace fs = std::filesystem;

std::vector<double> values_of(const std::vector<std::pair<std::int64_t, double>>& column) {
  std::vector<double> v;
  for (const auto& [k, x] : column) v.push_back(x);
  return v;
}

// Bins by the Freedman-Diaconis rule (at least 5, at most 60), drawn as the outline of the bars.
plot::Panel histogram(const std::string& metric, std::vector<double> v) {
  plot::Panel p{.title = "Histogram of " + metric + " (" + std::to_string(v.size()) + " runs)", .xlabel = metric, .ylabel = "runs"};
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const double low = v.front(), high = v.back();
  const double iqr = v[v.size() * 3 / 4] - v[v.size() / 4];
  int bins = 10;
  if (high > low && iqr > 0) bins = static_cast<int>(std::ceil((high - low) / (2 * iqr / std::cbrt(static_cast<double>(v.size())))));
  bins = std::clamp(bins, 5, 60);
  const double width = high > low ? (high - low) / bins : 1.0;
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (double x : v) ++count[static_cast<std::size_t>(std::clamp(static_cast<int>((x - low) / width), 0, bins - 1))];
  plot::Series s{.label = "runs per bin", .width_px = 2.0};
  const double start = high > low ? low : low - 0.5;
  s.x.push_back(start);
  s.y.push_back(0);
  for (int b = 0; b < bins; ++b) {
    const double x0 = start + b * width, x1 = x0 + width;
    s.x.insert(s.x.end(), {x0, x1});
    s.y.insert(s.y.end(), {static_cast<double>(count[static_cast<std::size_t>(b)]), static_cast<double>(count[static_cast<std::size_t>(b)])});
  }
  s.x.push_back(start + bins * width);
  s.y.push_back(0);
  p.series.push_back(std::move(s));
  // The edges between neighbouring bars, up to the lower of the two.
  for (int b = 1; b < bins; ++b) {
    const double x = start + b * width;
    const int h = std::min(count[static_cast<std::size_t>(b - 1)], count[static_cast<std::size_t>(b)]);
    if (h > 0) p.segments.push_back({.x0 = x, .y0 = 0, .x1 = x, .y1 = static_cast<double>(h), .color = plot::kTab10[0], .width_px = 1.0});
  }
  p.ylim = plot::Limits{0.0, 1.08 * std::max(1, *std::max_element(count.begin(), count.end()))};
  p.legend = false;
  return p;
}

plot::Panel cdf(const std::string& metric, std::vector<double> v) {
  plot::Panel p{.title = "Empirical CDF of " + metric + " (" + std::to_string(v.size()) + " runs)", .xlabel = metric,
                .ylabel = "fraction of runs <= x"};
  std::sort(v.begin(), v.end());
  plot::Series s{.label = "CDF", .width_px = 2.0};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double before = static_cast<double>(i) / static_cast<double>(v.size());
    const double after = static_cast<double>(i + 1) / static_cast<double>(v.size());
    s.x.insert(s.x.end(), {v[i], v[i]});
    s.y.insert(s.y.end(), {before, after});
  }
  p.series.push_back(std::move(s));
  p.ylim = plot::Limits{0.0, 1.0};
  p.legend = false;
  return p;
}

plot::Panel scatter(const std::string& x, const std::string& y, const std::vector<std::pair<std::int64_t, double>>& xs,
                    const std::vector<std::pair<std::int64_t, double>>& ys) {
  std::map<std::int64_t, double> by_run(ys.begin(), ys.end());
  plot::Series s{.label = "one run", .width_px = 1.5, .style = plot::LineStyle::Markers};
  for (const auto& [k, value] : xs) {
    const auto it = by_run.find(k);
    if (it == by_run.end()) continue;
    s.x.push_back(value);
    s.y.push_back(it->second);
  }
  plot::Panel p{.title = y + " against " + x + " (" + std::to_string(s.x.size()) + " runs)", .xlabel = x, .ylabel = y};
  p.series.push_back(std::move(s));
  p.legend = false;
  return p;
}

}  // namespace

void write_campaign_plots(const Campaign& c, const std::string& table, const std::string& dir) {
  for (const CampaignPlot& cp : c.plots) {
    plot::Figure f{.title = c.name};
    const auto xs = numeric_column(table, c, cp.x);
    switch (cp.kind) {
      case CampaignPlot::Kind::Histogram: f.panels.push_back(histogram(cp.x, values_of(xs))); break;
      case CampaignPlot::Kind::Cdf: f.panels.push_back(cdf(cp.x, values_of(xs))); break;
      case CampaignPlot::Kind::Scatter: f.panels.push_back(scatter(cp.x, cp.y, xs, numeric_column(table, c, cp.y))); break;
    }
    const std::string path = (fs::path(dir) / cp.file).string();
    fs::create_directories(fs::path(path).parent_path());
    // The campaign loader accepts .png names only; write_figure() itself goes through PATH.partial.
    plot::write_figure(f, path, plot::Format::Png);
  }
}

}  // namespace trellis::sweep
