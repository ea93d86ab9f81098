// Reading a campaign file (campaign.h): the settings are declared like block parameters (runtime/
// settings_reader.h); the distributions, predicates and plots are read here; then the base graph is loaded with
// the varied values to prove, before any run starts, that every path exists and every definite value is valid.

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "apps/trellis/sweep/campaign.h"
#include "apps/trellis/sweep/campaign_probe.h"
#include "apps/trellis/sweep/sampling.h"
#include "runtime/checked_int.h"
#include "runtime/graph_spec.h"
#include "runtime/settings_reader.h"
#include "runtime/text_util.h"
#include "runtime/yaml_document.h"
#include "runtime/yaml_util.h"

namespace trellis::sweep {
namespace {

namespace fs = std::filesystem;
using Kind = Distribution::Kind;

// A bounded normal is drawn by rejection; below this probability of a draw inside the bounds it is refused.
constexpr double kMinNormalMass = 1e-3;
// At most this many runs in one campaign (the row index and every count stay far inside int64).
constexpr std::int64_t kMaxRuns = 1'000'000'000;

const std::vector<ParamSpec>& campaign_settings() {
  static const std::vector<ParamSpec> specs = {
      param::text("name", "", "the campaign's name (default: the file's stem)"),
      param::path("graph", "", "the base graph, relative to the campaign file").required(),
      param::integer("seed", 1, "the campaign seed every run's values and seed derive from")
          .in(Interval::closed(0, 9007199254740991.0)),
      param::integer("samples", 1, "random draws per grid point").in(Interval::closed(1, 1e9)),
      param::text("seed_path", "seed", "the override that receives each run's derived seed (\"\": none)"),
      param::integer("worst_count", 5, "runs named per `worst` metric").in(Interval::closed(1, 1000)),
      param::integer("keep_logs", 0, "of those, how many are rerun with signals.csv and figures")
          .in(Interval::closed(0, 100)),
      param::real("run_timeout", 600.0, "s", "wall time after which a run is stopped and recorded as failed")
          .in(Interval{0.0, 1e7, true, false}),
  };
  return specs;
}

// A value as one line of YAML, the way --set takes it: "0.5", "[1, 2]", "{x: 1, y: 2}".
void set_flow(YAML::Node n) {
  if (n.IsSequence() || n.IsMap()) n.SetStyle(YAML::EmitterStyle::Flow);
  if (n.IsSequence()) for (YAML::Node e : n) set_flow(e);
  if (n.IsMap()) for (auto it = n.begin(); it != n.end(); ++it) set_flow(it->second);
}

std::string yaml_flow_text(const YAML::Node& node) {
  YAML::Node copy = YAML::Clone(node);
  set_flow(copy);
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << copy;
  return out.c_str();
}

const std::set<std::string> kCallerKeys = {"params", "set", "vary", "metrics", "pass", "worst", "plots"};

class CampaignReader {
 public:
  CampaignReader(std::string path, DiagnosticSink& sink) : path_(std::move(path)), sink_(sink) {}

  Campaign read(const YAML::Node& root) {
    c_.file = path_;
    if (!root.IsMap()) {
      sink_.error(loc_of(root, path_), "a campaign file is a map with at least 'graph' and 'vary'");
      return c_;
    }
    const Params p = read_settings(root, path_, campaign_settings(), kCallerKeys, "a campaign", sink_);
    if (!sink_.empty()) return c_;
    c_.name = p.text("name").empty() ? fs::path(path_).stem().string() : p.text("name");
    c_.graph = p.text("graph");
    c_.seed = static_cast<std::uint64_t>(p.integer("seed"));
    c_.samples = p.integer("samples");
    c_.seed_path = p.text("seed_path");
    c_.worst_count = static_cast<int>(p.integer("worst_count"));
    c_.keep_logs = static_cast<int>(p.integer("keep_logs"));
    c_.run_timeout_s = p.real("run_timeout");
    read_param_files(root["params"]);
    read_sets(root["set"]);
    read_vary(root["vary"]);
    read_metrics(root["metrics"]);
    read_predicates(root["pass"]);
    read_worst(root["worst"]);
    read_plots(root["plots"]);
    check_run_count(root);
    return c_;
  }

  // Where each varied path and predicate was written, for the probe's messages.
  const std::map<std::string, SourceLoc>& metric_refs() const { return metric_refs_; }
  const std::vector<SourceLoc>& set_locs() const { return set_locs_; }

 private:
  std::string dir() const { return fs::path(path_).parent_path().string(); }

  void read_param_files(const YAML::Node& node) {
    if (!node) return;
    const YAML::Node list = node.IsScalar() ? YAML::Node(std::vector<std::string>{node.Scalar()}) : node;
    if (!list.IsSequence()) {
      sink_.error(loc_of(node, path_), "params is a parameter file or a list of them");
      return;
    }
    for (const YAML::Node& f : list) {
      if (!f.IsScalar() || f.Scalar().empty()) {
        sink_.error(loc_of(f.IsDefined() ? f : node, path_), "params lists parameter files (paths)");
        continue;
      }
      const fs::path file = f.Scalar();
      c_.param_files.push_back(file.is_absolute() ? file.string() : (fs::path(dir()) / file).lexically_normal().string());
    }
  }

  void read_sets(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) {
      sink_.error(loc_of(node, path_), "set is a map of 'path: value' that every run gets");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      c_.sets.push_back(it->first.Scalar() + "=" + yaml_flow_text(it->second));
      set_locs_.push_back(loc_of(it->first, path_));
    }
  }

  std::optional<double> number(const YAML::Node& n, const char* what) {
    double v = 0;
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc() && end == s.data() + s.size() && std::isfinite(v)) return v;
    }
    sink_.error(loc_of(n, path_), std::string(what) + " must be a finite number, found " +
                                      (n.IsScalar() ? "'" + excerpt(n.Scalar()) + "'" : yaml_type_name(n)));
    return std::nullopt;
  }

  // [low, high] of `uniform: [a, b]` and `integer: [a, b]`.
  bool read_pair(const YAML::Node& n, const char* kind, double& low, double& high) {
    if (!n.IsSequence() || n.size() != 2) {
      sink_.error(loc_of(n, path_), std::string(kind) + " takes [low, high]");
      return false;
    }
    const auto a = number(n[0], "low"), b = number(n[1], "high");
    if (!a || !b) return false;
    if (!(*a <= *b)) {
      sink_.error(loc_of(n, path_), std::string(kind) + " [" + number_text(*a) + ", " + number_text(*b) +
                                         "] is empty: low must not exceed high");
      return false;
    }
    low = *a;
    high = *b;
    return true;
  }

  // One distribution, `{kind: ...}` with exactly one key; `index` is the varied parameter's position.
  std::optional<Distribution> read_distribution(const YAML::Node& n, std::size_t index, bool offset) {
    static const std::set<std::string> kinds = {"grid", "range", "uniform", "normal", "choice", "integer", "relative_to"};
    if (!n.IsMap() || n.size() == 0) {
      sink_.error(loc_of(n, path_), "a varied parameter is one of {grid: [...]}, {range: [from, to, step]}, "
                                    "{uniform: [low, high]}, {normal: {mean, std, min, max}}, {choice: [...]}, "
                                    "{integer: [low, high]} or {relative_to: PATH, offset: ...}");
      return std::nullopt;
    }
    const std::string kind = n.begin()->first.Scalar();
    if (!kinds.count(kind)) {
      sink_.error(loc_of(n.begin()->first, path_), "unknown distribution '" + excerpt(kind) + "'" +
                                                       did_you_mean(nearest_names(kind, {kinds.begin(), kinds.end()})));
      return std::nullopt;
    }
    if (kind != "relative_to" && n.size() != 1) {
      sink_.error(loc_of(n, path_), "a distribution has one key ('" + kind + "'); found " + std::to_string(n.size()));
      return std::nullopt;
    }
    const YAML::Node v = n.begin()->second;
    Distribution d;
    if (kind == "grid" || kind == "choice") {
      d.kind = kind == "grid" ? Kind::Grid : Kind::Choice;
      if (!v.IsSequence() || v.size() == 0) {
        sink_.error(loc_of(v, path_), kind + " takes a non-empty list of values");
        return std::nullopt;
      }
      for (const YAML::Node& e : v) d.values.push_back(yaml_flow_text(e));
    } else if (kind == "range") {
      if (!v.IsSequence() || v.size() != 3) {
        sink_.error(loc_of(v, path_), "range takes [from, to, step] (to included when a step lands on it)");
        return std::nullopt;
      }
      const auto from = number(v[0], "from"), to = number(v[1], "to"), step = number(v[2], "step");
      if (!from || !to || !step) return std::nullopt;
      const double count = std::floor((*to - *from) / *step * (1 + 1e-12)) + 1;
      if (!(*step > 0) || !(*to >= *from) || !(count <= 100000)) {
        sink_.error(loc_of(v, path_), "range [from, to, step] needs step > 0, to >= from and at most 100000 values");
        return std::nullopt;
      }
      d.kind = Kind::Grid;
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i)
        d.values.push_back(number_text(*from + static_cast<double>(i) * *step));
    } else if (kind == "uniform" || kind == "integer") {
      d.kind = kind == "uniform" ? Kind::Uniform : Kind::Integer;
      if (!read_pair(v, kind.c_str(), d.low, d.high)) return std::nullopt;
      if (d.kind == Kind::Integer && (d.low != std::floor(d.low) || d.high != std::floor(d.high) ||
                                      std::fabs(d.low) > 9e15 || std::fabs(d.high) > 9e15)) {
        sink_.error(loc_of(v, path_), "integer [low, high] takes whole numbers of at most 9e15");
        return std::nullopt;
      }
    } else if (kind == "normal") {
      if (!read_normal(v, d)) return std::nullopt;
    } else {
      if (offset) {
        sink_.error(loc_of(n, path_), "an offset cannot itself be relative");
        return std::nullopt;
      }
      return read_relative(n, index);
    }
    if (offset && !d.numeric()) {
      sink_.error(loc_of(n, path_), "an offset is a number's distribution (uniform, normal, integer)");
      return std::nullopt;
    }
    return d;
  }

  bool read_normal(const YAML::Node& v, Distribution& d) {
    d.kind = Kind::Normal;
    if (!v.IsMap()) {
      sink_.error(loc_of(v, path_), "normal takes {mean: M, std: S} and optionally min and max");
      return false;
    }
    check_keys(v, path_, {"mean", "std", "min", "max"}, "a normal distribution", sink_);
    if (!v["mean"] || !v["std"]) {
      sink_.error(loc_of(v, path_), "normal needs mean and std");
      return false;
    }
    const auto mean = number(v["mean"], "mean"), std_dev = number(v["std"], "std");
    if (!mean || !std_dev) return false;
    if (!(*std_dev > 0)) {
      sink_.error(loc_of(v["std"], path_), "std must be > 0, found " + number_text(*std_dev));
      return false;
    }
    d.mean = *mean;
    d.std_dev = *std_dev;
    if (!v["min"] && !v["max"]) return true;
    d.bounded = true;
    d.low = -std::numeric_limits<double>::infinity();
    d.high = std::numeric_limits<double>::infinity();
    if (v["min"]) {
      const auto low = number(v["min"], "min");
      if (!low) return false;
      d.low = *low;
    }
    if (v["max"]) {
      const auto high = number(v["max"], "max");
      if (!high) return false;
      d.high = *high;
    }
    const double mass = d.low <= d.high ? normal_mass(d.mean, d.std_dev, d.low, d.high) : 0.0;
    if (!(mass >= kMinNormalMass)) {
      sink_.error(loc_of(v, path_), "normal(mean " + number_text(d.mean) + ", std " + number_text(d.std_dev) +
                                        ") has probability " + number_text(mass) + " inside [" + number_text(d.low) +
                                        ", " + number_text(d.high) + "]; it must be at least 0.001");
      return false;
    }
    return true;
  }

  std::optional<Distribution> read_relative(const YAML::Node& n, std::size_t index) {
    check_keys(n, path_, {"relative_to", "offset"}, "a relative value", sink_);
    const YAML::Node target = n["relative_to"];
    if (!target.IsScalar() || !n["offset"]) {
      sink_.error(loc_of(n, path_), "a relative value is {relative_to: PATH, offset: DISTRIBUTION or number}");
      return std::nullopt;
    }
    Distribution d;
    d.kind = Kind::Relative;
    for (std::size_t i = 0; i < index; ++i) {
      if (c_.vary[i].path == target.Scalar()) d.relative_to = static_cast<int>(i);
    }
    if (d.relative_to < 0) {
      sink_.error(loc_of(target, path_), "relative_to names a varied parameter listed above this one, found '" +
                                             excerpt(target.Scalar()) + "'");
      return std::nullopt;
    }
    const Distribution& base = c_.vary[static_cast<std::size_t>(d.relative_to)].distribution;
    if (!base.numeric() && !grid_of_numbers(base)) {
      sink_.error(loc_of(target, path_), "'" + target.Scalar() + "' does not vary over numbers");
      return std::nullopt;
    }
    const YAML::Node off = n["offset"];
    Distribution o;
    if (off.IsScalar()) {
      const auto v = number(off, "offset");
      if (!v) return std::nullopt;
      o.kind = Kind::Uniform;
      o.low = o.high = *v;
    } else {
      const auto read = read_distribution(off, index, true);
      if (!read) return std::nullopt;
      o = *read;
    }
    d.offset = std::make_shared<Distribution>(o);
    return d;
  }

  static bool grid_of_numbers(const Distribution& d) {
    if (d.kind != Kind::Grid) return false;
    for (const std::string& v : d.values) {
      double x = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (ec != std::errc() || end != v.data() + v.size()) return false;
    }
    return true;
  }

  void read_vary(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) {
      sink_.error(loc_of(node, path_), "vary is a map of 'override path: distribution'");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      const auto d = read_distribution(it->second, c_.vary.size(), false);
      if (d) c_.vary.push_back({key, *d, loc_of(it->first, path_)});
    }
  }

  void read_name_list(const YAML::Node& node, const char* what, std::vector<std::string>& into) {
    if (!node) return;
    if (!node.IsSequence()) {
      sink_.error(loc_of(node, path_), std::string(what) + " is a list of metric names");
      return;
    }
    for (const YAML::Node& m : node) {
      if (!m.IsScalar()) {
        sink_.error(loc_of(m, path_), std::string(what) + " lists metric names");
        continue;
      }
      into.push_back(m.Scalar());
      metric_refs_.emplace(m.Scalar(), loc_of(m, path_));
    }
  }

  void read_metrics(const YAML::Node& node) { read_name_list(node, "metrics", c_.metrics); }

  void read_predicates(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsSequence()) {
      sink_.error(loc_of(node, path_), "pass is a list of predicates such as 'min_obstacle_clearance >= 0'");
      return;
    }
    for (const YAML::Node& n : node) {
      if (!n.IsScalar()) {
        sink_.error(loc_of(n, path_), "a predicate is 'METRIC OP NUMBER' with OP one of <, <=, >, >=, ==, !=");
        continue;
      }
      if (auto p = parse_predicate(n.Scalar(), loc_of(n, path_))) {
        metric_refs_.emplace(p->metric, p->loc);
        c_.pass.push_back(*p);
      }
    }
  }

  std::optional<Predicate> parse_predicate(const std::string& text, const SourceLoc& loc) {
    static const std::vector<std::pair<std::string, Predicate::Op>> ops = {
        {"<=", Predicate::Op::LessEqual}, {">=", Predicate::Op::GreaterEqual}, {"==", Predicate::Op::Equal},
        {"!=", Predicate::Op::NotEqual},  {"<", Predicate::Op::Less},          {">", Predicate::Op::Greater}};
    for (const auto& [symbol, op] : ops) {
      const auto at = text.find(symbol);
      if (at == std::string::npos) continue;
      Predicate p;
      p.text = text;
      p.loc = loc;
      p.op = op;
      p.metric = trim(text.substr(0, at));
      const std::string rhs = trim(text.substr(at + symbol.size()));
      const auto [end, ec] = std::from_chars(rhs.data(), rhs.data() + rhs.size(), p.threshold);
      if (p.metric.empty() || p.metric.find_first_of(" <>=!") != std::string::npos || ec != std::errc() ||
          end != rhs.data() + rhs.size() || !std::isfinite(p.threshold)) {
        break;
      }
      return p;
    }
    sink_.error(loc, "a predicate is 'METRIC OP NUMBER' with OP one of <, <=, >, >=, ==, != (a finite number), found '" +
                         excerpt(text) + "'");
    return std::nullopt;
  }

  static std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
  }

  void read_worst(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) {
      sink_.error(loc_of(node, path_), "worst is a map of 'metric: lowest' or 'metric: highest'");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string order = it->second.IsScalar() ? it->second.Scalar() : "";
      if (order != "lowest" && order != "highest") {
        sink_.error(loc_of(it->second, path_), "worst: '" + it->first.Scalar() + "' takes lowest or highest");
        continue;
      }
      c_.worst.push_back({it->first.Scalar(), order == "lowest"});
      metric_refs_.emplace(it->first.Scalar(), loc_of(it->first, path_));
    }
  }

  void read_plots(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsSequence()) {
      sink_.error(loc_of(node, path_), "plots is a list of {histogram: M}, {cdf: M} or {scatter: [X, Y]}");
      return;
    }
    std::set<std::string> files;
    for (const YAML::Node& n : node) {
      if (!n.IsMap()) {
        sink_.error(loc_of(n, path_), "a plot is {histogram: M}, {cdf: M} or {scatter: [X, Y]} (and optionally file)");
        continue;
      }
      check_keys(n, path_, {"histogram", "cdf", "scatter", "file"}, "a campaign plot", sink_);
      CampaignPlot p;
      int kinds = 0;
      for (const char* k : {"histogram", "cdf"}) {
        if (!n[k]) continue;
        ++kinds;
        p.kind = std::string(k) == "cdf" ? CampaignPlot::Kind::Cdf : CampaignPlot::Kind::Histogram;
        if (!n[k].IsScalar()) sink_.error(loc_of(n[k], path_), std::string(k) + " names one metric");
        else p.x = n[k].Scalar();
        metric_refs_.emplace(p.x, loc_of(n[k], path_));
        p.file = std::string(k == std::string("cdf") ? "cdf_" : "histogram_") + file_safe(p.x) + ".png";
      }
      if (n["scatter"]) {
        ++kinds;
        p.kind = CampaignPlot::Kind::Scatter;
        const YAML::Node s = n["scatter"];
        if (!s.IsSequence() || s.size() != 2 || !s[0].IsScalar() || !s[1].IsScalar()) {
          sink_.error(loc_of(s, path_), "scatter takes [X, Y]: metrics or varied parameters");
        } else {
          p.x = s[0].Scalar();
          p.y = s[1].Scalar();
          scatter_axes_.emplace_back(p.x, loc_of(s[0], path_));
          scatter_axes_.emplace_back(p.y, loc_of(s[1], path_));
          p.file = "scatter_" + file_safe(p.x) + "_" + file_safe(p.y) + ".png";
        }
      }
      if (kinds != 1) {
        sink_.error(loc_of(n, path_), "a plot has exactly one of histogram, cdf, scatter");
        continue;
      }
      if (n["file"]) p.file = n["file"].Scalar();
      const fs::path f = fs::path(p.file).lexically_normal();
      if (f.empty() || f.is_absolute() || *f.begin() == ".." || f.extension() != ".png") {
        sink_.error(loc_of(n["file"] ? n["file"] : n, path_), "a plot's file is a .png name inside the campaign folder");
      } else if (!files.insert(f.string()).second) {
        sink_.error(loc_of(n, path_), "two plots write '" + p.file + "'");
      }
      c_.plots.push_back(p);
    }
  }

  static std::string file_safe(const std::string& name) {
    std::string s;
    for (char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ? ch : '_';
    return s;
  }

  void check_run_count(const YAML::Node& root) {
    std::int64_t n = c_.samples;
    for (const VariedParam& v : c_.vary) {
      if (v.distribution.kind != Kind::Grid) continue;
      const auto product = checked_mul(n, static_cast<std::int64_t>(v.distribution.values.size()));
      if (!product || *product > kMaxRuns) {
        sink_.error(loc_of(root, path_), "the campaign has more than " + std::to_string(kMaxRuns) +
                                             " runs (samples times the grid sizes)");
        return;
      }
      n = *product;
    }
  }

 public:
  // Scatter axes may also name varied parameters; these are checked once the vary list is known.
  std::vector<std::pair<std::string, SourceLoc>> scatter_axes_;

 private:
  std::string path_;
  DiagnosticSink& sink_;
  Campaign c_;
  std::map<std::string, SourceLoc> metric_refs_;
  std::vector<SourceLoc> set_locs_;
};

}  // namespace

bool Predicate::holds(double v) const {
  switch (op) {
    case Op::Less: return v < threshold;
    case Op::LessEqual: return v <= threshold;
    case Op::Greater: return v > threshold;
    case Op::GreaterEqual: return v >= threshold;
    case Op::Equal: return v == threshold;
    case Op::NotEqual: return v != threshold;
  }
  return false;
}

std::int64_t Campaign::run_count() const {
  std::int64_t n = samples;
  for (const VariedParam& v : vary) {
    if (v.distribution.kind != Distribution::Kind::Grid) continue;
    const auto product = checked_mul(n, static_cast<std::int64_t>(v.distribution.values.size()));
    if (!product) return std::numeric_limits<std::int64_t>::max();  // refused by load_campaign
    n = *product;
  }
  return n;
}

bool Campaign::sets_derived_seed() const {
  if (seed_path.empty()) return false;
  for (const VariedParam& v : vary)
    if (v.path == seed_path) return false;
  return true;
}

Campaign load_campaign(const std::string& path, const CampaignOptions& options) {
  DiagnosticSink sink;
  const auto root = load_yaml_file(path, {path, 0, 0}, "campaign file", sink);
  sink.throw_if_any();
  CampaignReader reader(path, sink);
  Campaign c = reader.read(*root);
  sink.throw_if_any();
  c.param_files.insert(c.param_files.end(), options.param_files.begin(), options.param_files.end());
  c.sets.insert(c.sets.end(), options.sets.begin(), options.sets.end());
  if (options.samples > 0) c.samples = options.samples;
  if (!options.graph.empty()) c.graph = options.graph;
  if (c.run_count() > kMaxRuns || c.run_count() <= 0) {
    sink.error({path, 0, 0}, "the campaign has more than " + std::to_string(kMaxRuns) + " runs (samples times the grid sizes)");
    sink.throw_if_any();
  }
  probe_base_graph(c, reader.metric_refs(), reader.scatter_axes_, reader.set_locs(), sink);
  sink.throw_if_any();
  return c;
}

}  // namespace trellis::sweep
