#include "runtime/graph_writer.h"

#include "runtime/param_convert.h"
#include "runtime/solver_names.h"

namespace trellis {
namespace {

std::string seconds(Rational r) {
  // Exact decimal when the denominator allows it (2^a 5^b), otherwise the fraction, which the loader reads.
  std::int64_t den = r.den;
  int twos = 0, fives = 0;
  while (den % 2 == 0) den /= 2, ++twos;
  while (den % 5 == 0) den /= 5, ++fives;
  if (den != 1) return r.to_string();
  const int digits = std::max(twos, fives);
  std::int64_t scale = 1;
  for (int i = 0; i < digits; ++i) scale *= 10;
  __extension__ typedef __int128 wide;  // num * scale can exceed 64 bits
  const wide scaled = static_cast<wide>(r.num) * (scale / r.den);
  const bool negative = scaled < 0;
  const wide magnitude = negative ? -scaled : scaled;
  std::string whole = std::to_string(static_cast<std::int64_t>(magnitude / scale));
  std::string fraction = std::to_string(static_cast<std::int64_t>(magnitude % scale));
  if (digits == 0) return (negative ? "-" : "") + whole;
  fraction.insert(0, digits - fraction.size(), '0');
  return (negative ? "-" : "") + whole + "." + fraction;
}

YAML::Node flow_list(const std::vector<std::string>& items) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& i : items) list.push_back(i);
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

}  // namespace

std::string resolved_graph_yaml(const CompiledGraph& g) {
  const GraphSpec& spec = g.spec;
  YAML::Node root(YAML::NodeType::Map);
  root["name"] = g.name;
  if (!spec.description.empty()) root["description"] = spec.description;
  YAML::Node clock(YAML::NodeType::Map);
  clock["base_period"] = seconds(g.base_period);
  clock["duration"] = seconds(g.duration);
  root["clock"] = clock;
  YAML::Node solver(YAML::NodeType::Map);
  solver["type"] = name_of(kSolverTypes, g.solver.type);
  solver["method"] = name_of(kCvodeMethods, g.solver.method);
  solver["table"] = name_of(kErkTables, g.solver.table);
  solver["rtol"] = param_to_yaml(g.solver.rtol);
  solver["atol"] = param_to_yaml(g.solver.atol);
  solver["max_step"] = param_to_yaml(g.solver.max_step);
  solver["substeps"] = g.solver.substeps;
  root["solver"] = solver;
  root["seed"] = g.seed;
  if (!spec.plugins.empty()) root["plugins"] = flow_list(spec.plugins);

  YAML::Node blocks(YAML::NodeType::Map);
  for (const CompiledBlock& b : g.blocks) {
    YAML::Node block(YAML::NodeType::Map);
    block["type"] = b.type->name;
    if (!b.type->params.empty()) {
      YAML::Node params(YAML::NodeType::Map);
      for (std::size_t i = 0; i < b.type->params.size(); ++i)
        params[b.type->params[i].name] = param_to_yaml(b.params.values()[i]);
      block["params"] = params;
    }
    if (const BlockSpec* s = spec.find_block(b.name); s != nullptr && s->sample_time) block["sample_time"] = s->sample_time->node;
    blocks[b.name] = block;
  }
  root["blocks"] = blocks;

  YAML::Node wires(YAML::NodeType::Sequence);
  for (const WireSpec& w : spec.wires) wires.push_back(w.from.str() + " -> " + w.to.str());
  root["wires"] = wires;

  YAML::Node log(YAML::NodeType::Map);
  log["period"] = seconds(g.base_period * Rational{g.log_every_ticks, 1});
  std::vector<std::string> logged;
  for (const PortRef& r : spec.logged) logged.push_back(r.str());
  log["signals"] = flow_list(logged);
  if (spec.log_formats != std::vector<std::string>{"csv"}) log["formats"] = flow_list(spec.log_formats);
  root["log"] = log;

  if (!spec.metrics.empty()) {
    YAML::Node metrics(YAML::NodeType::Map);
    for (const MetricSpec& m : spec.metrics) {
      YAML::Node metric(YAML::NodeType::Map);
      metric["signal"] = m.signal.str();
      metric["reduce"] = m.reduce;
      if (m.from_time) metric["from"] = param_to_yaml(*m.from_time);
      if (m.until_time) metric["until"] = param_to_yaml(*m.until_time);
      if (m.gate) {
        YAML::Node gate(YAML::NodeType::Map);
        gate["signal"] = m.gate->signal.str();
        if (!m.gate->equals.empty()) gate["equals"] = param_to_yaml(m.gate->equals);
        if (m.gate->after != 0) gate["after"] = param_to_yaml(m.gate->after);
        metric["while"] = gate;
      }
      metric.SetStyle(YAML::EmitterStyle::Flow);
      metrics[m.name] = metric;
    }
    root["metrics"] = metrics;
  }
  if (!spec.plots.empty()) {
    YAML::Node plots(YAML::NodeType::Sequence);
    for (const PlotSpec& p : spec.plots) {
      YAML::Node plot(YAML::NodeType::Map);
      plot["file"] = p.file;
      plot["formats"] = flow_list(p.formats);
      if (!p.title.empty()) plot["title"] = p.title;
      YAML::Node panels(YAML::NodeType::Sequence);
      for (const PanelSpec& q : p.panels) {
        YAML::Node panel(YAML::NodeType::Map);
        if (!q.title.empty()) panel["title"] = q.title;
        if (!q.xlabel.empty()) panel["xlabel"] = q.xlabel;
        if (!q.ylabel.empty()) panel["ylabel"] = q.ylabel;
        if (q.xy) panel["xy"] = true;
        if (!q.background.empty()) panel["background"] = q.background;
        if (q.obstacles) panel["obstacles"] = q.obstacles->str();
        if (q.height_scale != 1.0) panel["height"] = param_to_yaml(q.height_scale);
        YAML::Node series(YAML::NodeType::Sequence);
        for (const SeriesSpec& s : q.series) {
          YAML::Node one(YAML::NodeType::Map);
          if (s.x) one["x"] = s.x->str();
          one["y"] = s.y.str();
          one["label"] = s.label;
          if (s.style != "solid") one["style"] = s.style;
          one.SetStyle(YAML::EmitterStyle::Flow);
          series.push_back(one);
        }
        panel["series"] = series;
        if (!q.bands.empty()) {
          YAML::Node bands(YAML::NodeType::Sequence);
          for (const BandSpec& b : q.bands) {
            YAML::Node band(YAML::NodeType::Map);
            band["signal"] = b.signal.str();
            band["label"] = b.label;
            band.SetStyle(YAML::EmitterStyle::Flow);
            bands.push_back(band);
          }
          panel["bands"] = bands;
        }
        panels.push_back(panel);
      }
      plot["panels"] = panels;
      plots.push_back(plot);
    }
    root["plots"] = plots;
  }

  YAML::Emitter out;
  out << root;
  std::string sources;
  for (const auto& f : spec.files_read) sources += "#   " + f + "\n";
  return "# Resolved by trellis: includes flattened, overrides applied, defaults filled in.\n"
         "# `trellis run` on this file reproduces the run. Sources:\n" +
         sources + out.c_str() + "\n";
}

}  // namespace trellis
