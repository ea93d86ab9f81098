#include "apps/trellis/sweep/campaign_probe.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "apps/trellis/sweep/sampling.h"
#include "runtime/compiled_graph.h"
#include "runtime/input_file.h"
#include "runtime/metrics.h"
#include "runtime/simulator.h"

namespace trellis::sweep {
namespace {

using Kind = Distribution::Kind;

// Which value of each varied parameter one probe compile uses.
enum class Probe { Representative, Low, High };

// The probe value of a numeric distribution (the middle, or an end; an unbounded normal's mean at every probe).
double probe_number(const Distribution& d, Probe probe) {
  switch (d.kind) {
    case Kind::Uniform:
    case Kind::Integer: {
      const double v = probe == Probe::Low ? d.low : probe == Probe::High ? d.high : 0.5 * (d.low + d.high);
      return d.kind == Kind::Integer ? std::floor(v) : v;
    }
    case Kind::Normal:
      if (!d.bounded || probe == Probe::Representative) return std::clamp(d.mean, d.low, d.high);
      return probe == Probe::Low ? (std::isfinite(d.low) ? d.low : d.mean) : (std::isfinite(d.high) ? d.high : d.mean);
    default: return 0;
  }
}

// Each varied parameter's probe value: `probe` for numbers, value `grid_index` (or the last) of grids and choices.
std::vector<std::string> probe_values(const Campaign& c, Probe probe, std::size_t grid_index) {
  std::vector<std::string> text(c.vary.size());
  std::vector<double> number(c.vary.size(), 0.0);
  for (std::size_t i = 0; i < c.vary.size(); ++i) {
    const Distribution& d = c.vary[i].distribution;
    if (!d.numeric()) {
      text[i] = d.values[std::min(grid_index, d.values.size() - 1)];
      number[i] = std::strtod(text[i].c_str(), nullptr);
      continue;
    }
    number[i] = d.kind == Kind::Relative ? number[static_cast<std::size_t>(d.relative_to)] + probe_number(*d.offset, probe)
                                         : probe_number(d, probe);
    const bool whole = d.kind == Kind::Integer || (d.kind == Kind::Relative && d.offset->kind == Kind::Integer &&
                                                   c.vary[static_cast<std::size_t>(d.relative_to)].distribution.kind == Kind::Integer);
    text[i] = whole ? std::to_string(static_cast<std::int64_t>(number[i])) : number_text(number[i]);
  }
  return text;
}

const char* probe_name(Probe p) {
  return p == Probe::Low ? "at the low end of its values" : p == Probe::High ? "at the high end of its values" : "";
}

// Loads and compiles the base graph with `sets`; the diagnostics on failure.
std::vector<Diagnostic> try_compile(const Campaign& c, const std::vector<std::string>& sets,
                                    std::unique_ptr<CompiledGraph>* graph) {
  try {
    LoadOptions o{c.param_files, sets};
    auto g = compile_graph(load_graph(c.graph, o));
    if (graph != nullptr) *graph = std::move(g);
    return {};
  } catch (const GraphError& e) {
    return e.diagnostics();
  } catch (const std::exception& e) {
    Diagnostic d;
    d.where = SourceLoc{c.graph, 0, 0};
    d.message = e.what();
    return {d};
  }
}

// Every name a run's metrics hold: the run's own figures, the declared reductions, and what the blocks report
// (learnt from an initialized, not yet stepped, copy of the graph).
std::vector<std::string> reported_metrics(CompiledGraph& g, std::vector<std::string>& numeric_declared) {
  std::vector<std::string> names = {"ticks", "sim_time_s", "wall_time_s", "realtime_factor", "solver_steps",
                                    "solver_derivative_evaluations", "solver_resets", "tick_time_ns_median",
                                    "tick_time_ns_p99", "tick_time_ns_max"};
  for (const CompiledMetric& m : g.metrics) {
    names.push_back(m.name);
    numeric_declared.push_back(m.name);
  }
  try {
    Simulator sim(g);
    sim.initialize();
    MetricsReport report;
    for (const CompiledBlock& b : g.blocks) b.block->report(report);
    sim.terminate();
    for (const auto& [name, value] : report.entries())
      if (!std::holds_alternative<std::string>(value)) names.push_back(name);
  } catch (const std::exception&) {
    // A graph that cannot initialize fails every run; each run reports why.
  }
  return names;
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& bytes) {
  for (unsigned char ch : bytes) h = (h ^ ch) * 0x100000001b3ULL;
  return h;
}

// Every file a run reads: the campaign, the graph's YAML files, its parameter files, and every Path parameter
// (scenes, waypoint tables). A file that changes between a campaign and its resumption changes this.
std::uint64_t fingerprint(const Campaign& c, const CompiledGraph& g) {
  std::set<std::string> files = {c.file};
  for (const std::string& f : g.spec.files_read) files.insert(f);
  for (const CompiledBlock& b : g.blocks) {
    for (std::size_t i = 0; i < b.params.specs().size(); ++i) {
      if (b.params.specs()[i].kind != ParamKind::Path) continue;
      const std::string& f = std::get<std::string>(b.params.values()[i]);
      if (!f.empty()) files.insert(f);
    }
  }
  std::uint64_t h = 0xcbf29ce484222325ULL;
  // What the command line added (campaign.h, CampaignOptions) changes the runs as much as a file does.
  h = fnv1a(h, "samples " + std::to_string(c.samples) + '\0');
  for (const std::string& s : c.sets) h = fnv1a(h, "set " + s + '\0');
  for (const std::string& p : c.param_files) h = fnv1a(h, "params " + p + '\0');
  for (const std::string& f : files) {
    std::string why;
    h = fnv1a(h, f + '\0' + read_input_file(f, why).value_or("(unreadable: " + why + ")") + '\0');
  }
  return h;
}

class Prober {
 public:
  Prober(Campaign& c, const std::vector<SourceLoc>& set_locs, DiagnosticSink& sink) : c_(c), sink_(sink) {
    for (std::size_t i = 0; i < c.sets.size() && i < set_locs.size(); ++i) owner_["--set " + c.sets[i]] = set_locs[i];
  }

  // Compiles with the probe values of every varied parameter. Problems of a varied value are reported at its
  // key; with `all`, every other problem too (at its own place, or at the campaign's `set:` entry).
  std::unique_ptr<CompiledGraph> probe(Probe probe, std::size_t grid_index, bool all) {
    const std::vector<std::string> values = probe_values(c_, probe, grid_index);
    std::vector<std::string> sets = c_.sets;
    std::vector<std::string> assignments;
    for (std::size_t i = 0; i < c_.vary.size(); ++i) {
      assignments.push_back(c_.vary[i].path + "=" + values[i]);
      sets.push_back(assignments.back());
    }
    std::unique_ptr<CompiledGraph> graph;
    const std::vector<Diagnostic> diagnostics = try_compile(c_, sets, &graph);
    // A fault is a varied value's when it is reported at that value's --set, or names it as what changed the
    // parameter (an element override); the other faults that come with it follow from it (a block that could not
    // be built leaves its wires unconnected), so they are said only when no varied value is at fault.
    bool varied_fault = false;
    for (const Diagnostic& d : diagnostics) {
      const std::size_t i = varied_at_fault(d, assignments);
      if (i == assignments.size()) continue;
      varied_fault = true;
      if (!faulty_.insert(i).second) continue;  // one message per varied parameter, at its first faulty value
      const VariedParam& p = c_.vary[i];
      const std::string where = probe_name(probe);
      report(p.loc, "'" + p.path + "' = " + values[i] + (where.empty() ? "" : " (" + where + ")") + ": " + d.message);
    }
    if (all && !varied_fault) {
      for (const Diagnostic& d : diagnostics) {
        const auto o = owner_.find(d.where.file);
        report(o != owner_.end() ? o->second : d.where, d.message);
      }
    }
    return graph;
  }

 private:
  static std::size_t varied_at_fault(const Diagnostic& d, const std::vector<std::string>& assignments) {
    for (std::size_t i = 0; i < assignments.size(); ++i) {
      const std::string set = "--set " + assignments[i];
      if (d.where.file == set || d.message.find("at " + set + ")") != std::string::npos ||
          d.message.find("at " + set + ",") != std::string::npos) {
        return i;
      }
    }
    return assignments.size();
  }

  // One message per place and text: the same fault found by several probes is said once.
  void report(const SourceLoc& where, const std::string& message) {
    if (said_.insert(where.str() + message).second) sink_.error(where, message);
  }

  Campaign& c_;
  DiagnosticSink& sink_;
  std::map<std::string, SourceLoc> owner_;
  std::set<std::string> said_;
  std::set<std::size_t> faulty_;
};

}  // namespace

void probe_base_graph(Campaign& c, const std::map<std::string, SourceLoc>& metric_refs,
                      const std::vector<std::pair<std::string, SourceLoc>>& scatter_axes,
                      const std::vector<SourceLoc>& set_locs, DiagnosticSink& sink) {
  Prober prober(c, set_locs, sink);
  std::unique_ptr<CompiledGraph> graph = prober.probe(Probe::Representative, 0, true);
  std::size_t longest = 1;
  for (const VariedParam& v : c.vary) longest = std::max(longest, v.distribution.values.size());
  // Every grid and choice value (at most the first 100 of each), and the ends of every distribution.
  for (std::size_t i = 1; i < std::min<std::size_t>(longest, 100); ++i) prober.probe(Probe::Representative, i, false);
  prober.probe(Probe::Low, 0, false);
  prober.probe(Probe::High, 0, false);
  if (!graph) return;
  c.warnings = graph->warnings;
  c.fingerprint = fingerprint(c, *graph);

  std::vector<std::string> declared;
  const std::vector<std::string> known = reported_metrics(*graph, declared);
  const std::set<std::string> known_set(known.begin(), known.end());
  const bool named = !c.metrics.empty();
  if (!named) c.metrics = declared;
  for (const auto& [name, loc] : metric_refs) {
    if (!known_set.count(name)) {
      sink.error(loc, "'" + name + "' is not a metric of graph '" + graph->name + "'" + did_you_mean(nearest_names(name, known)));
    } else if (std::find(c.metrics.begin(), c.metrics.end(), name) == c.metrics.end()) {
      c.metrics.push_back(name);
    }
  }
  for (const auto& [name, loc] : scatter_axes) {
    const bool varied = std::any_of(c.vary.begin(), c.vary.end(), [&](const VariedParam& v) { return v.path == name; });
    if (varied) continue;
    if (!known_set.count(name)) {
      std::vector<std::string> candidates = known;
      for (const VariedParam& v : c.vary) candidates.push_back(v.path);
      sink.error(loc, "'" + name + "' is neither a metric of graph '" + graph->name + "' nor a varied parameter" +
                          did_you_mean(nearest_names(name, candidates)));
    } else if (std::find(c.metrics.begin(), c.metrics.end(), name) == c.metrics.end()) {
      c.metrics.push_back(name);
    }
  }
}

}  // namespace trellis::sweep
