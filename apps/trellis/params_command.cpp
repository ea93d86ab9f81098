// trellis params GRAPH.yaml [-p F] [--set ...]: every tunable of a graph under the name an override uses, with its
// value, default, unit, range and where the value was set: graph settings, subsystem parameters, and each
// block's declared parameters (defaults included). docs/yaml-reference.md, "Listing the tunables".

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/trellis/commands.h"
#include "runtime/compiled_graph.h"
#include "runtime/param_convert.h"
#include "runtime/solver_names.h"

namespace trellis::cli {
namespace {

constexpr std::size_t kLongestValue = 48;  // longer values (waypoint lists, timelines) are cut with "..."

std::string flow(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  std::string s = out.c_str();
  if (s.size() > kLongestValue) s = s.substr(0, kLongestValue - 3) + "...";
  return s.empty() ? "\"\"" : s;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string range_of(const ParamSpec& p) {
  switch (p.kind) {
    case ParamKind::Real:
    case ParamKind::Integer:
    case ParamKind::Vector:
    case ParamKind::Matrix: return p.range.str();
    case ParamKind::Boolean: return "true|false";
    case ParamKind::Choice: {
      std::string s;
      for (const auto& c : p.choices) s += (s.empty() ? "" : "|") + c;
      return s;
    }
    case ParamKind::Text:
    case ParamKind::Path: return "";
    case ParamKind::Table: return "per field (trellis blocks TYPE)";
  }
  return "";
}

// ", [0].speed at --set obstacles.path_motion[0].speed=0.5": an element an override set after the whole value.
std::string element_set(const ElementOverride& e) { return ", " + e.element.str() + " at " + e.value.loc.str(); }

struct Row {
  std::string path, value, fallback, unit, range, set_at;
};

void print_table(const char* title, const std::vector<Row>& rows) {
  if (rows.empty()) return;
  const Row header{"PATH", "VALUE", "DEFAULT", "UNIT", "RANGE", "SET AT"};
  std::size_t w[5] = {};
  auto widen = [&](const Row& r) {
    const std::string* cells[5] = {&r.path, &r.value, &r.fallback, &r.unit, &r.range};
    for (int i = 0; i < 5; ++i) w[i] = std::max(w[i], cells[i]->size());
  };
  widen(header);
  for (const Row& r : rows) widen(r);
  std::printf("%s\n", title);
  auto print = [&](const Row& r) {
    std::printf("  %-*s  %-*s  %-*s  %-*s  %-*s  %s\n", int(w[0]), r.path.c_str(), int(w[1]), r.value.c_str(), int(w[2]),
                r.fallback.c_str(), int(w[3]), r.unit.c_str(), int(w[4]), r.range.c_str(), r.set_at.c_str());
  };
  print(header);
  for (const Row& r : rows) print(r);
  std::printf("\n");
}

std::vector<Row> settings_rows(const CompiledGraph& g) {
  const GraphSpec& s = g.spec;
  auto setting = [](const std::map<std::string, ValueSpec>& m, const char* key) -> const ValueSpec* {
    const auto it = m.find(key);
    return it == m.end() ? nullptr : &it->second;
  };
  auto row = [](std::string path, const ValueSpec* given, std::string effective, std::string fallback,
                std::string unit, std::string range) {
    return Row{std::move(path), given ? flow(given->node) : std::move(effective), std::move(fallback),
               std::move(unit), std::move(range), given ? given->loc.str() : "default"};
  };
  const ValueSpec* log_period = s.log_period ? &*s.log_period : nullptr;
  const ValueSpec* seed = s.seed ? &*s.seed : nullptr;
  return {
      row("clock.base_period", setting(s.clock, "base_period"), g.base_period.to_string(), "gcd of the block rates",
          "s", "(0, inf)"),
      row("clock.duration", setting(s.clock, "duration"), g.duration.to_string(), "required", "s", "[0, inf) or forever"),
      row("solver.type", setting(s.solver, "type"), name_of(kSolverTypes, g.solver.type), "cvode", "",
          names_of(kSolverTypes, "|")),
      row("solver.method", setting(s.solver, "method"), name_of(kCvodeMethods, g.solver.method), "adams", "",
          names_of(kCvodeMethods, "|") + " (cvode)"),
      row("solver.table", setting(s.solver, "table"), name_of(kErkTables, g.solver.table),
          name_of(kErkTables, SolverSettings{}.table), "", names_of(kErkTables, "|") + " (erk)"),
      row("solver.rtol", setting(s.solver, "rtol"), number(g.solver.rtol), "1e-06", "", "(0, inf)"),
      row("solver.atol", setting(s.solver, "atol"), number(g.solver.atol), "1e-08", "", "(0, inf)"),
      row("solver.max_step", setting(s.solver, "max_step"), number(g.solver.max_step), "0 (no limit)", "s",
          "[0, inf)"),
      row("solver.substeps", setting(s.solver, "substeps"), std::to_string(g.solver.substeps), "1", "",
          "[1, 100000] (rk4)"),
      row("seed", seed, std::to_string(g.seed), "1", "", "[0, inf)"),
      row("log.period", log_period, "every base tick", "every base tick", "s", "a multiple of the base period"),
  };
}

std::vector<Row> subsystem_rows(const GraphSpec& s) {
  std::vector<Row> rows;
  for (const SubsystemParamSpec& p : s.parameters) {
    std::string set_at = p.value ? p.value->loc.str() : "not set";
    for (const ElementOverride& e : p.element_overrides) set_at += element_set(e);
    if (!p.from.empty()) set_at = "<- " + p.from + " (" + set_at + ")";
    std::string range = p.range ? "[" + number(p.range->first) + ", " + number(p.range->second) + "]" : "";
    rows.push_back({p.path, p.value ? flow(p.value->node) : "-", p.default_value ? flow(p.default_value->node) : "required",
                    p.unit, range, set_at});
  }
  return rows;
}

std::vector<Row> block_rows(const CompiledGraph& g) {
  std::vector<Row> rows;
  for (const CompiledBlock& b : g.blocks) {
    const BlockSpec* spec = g.spec.find_block(b.name);
    for (std::size_t i = 0; i < b.type->params.size(); ++i) {
      const ParamSpec& p = b.type->params[i];
      std::string set_at = b.param_given[i] ? b.param_sources[i].loc.str() : "default";
      if (spec != nullptr) {
        for (const ElementOverride& e : spec->element_overrides)
          if (e.param == p.name) set_at += element_set(e);
        if (const auto bound = spec->bound.find(p.name); bound != spec->bound.end())
          set_at = "<- " + bound->second + " (" + set_at + ")";
      }
      rows.push_back({b.name + "." + p.name, flow(param_to_yaml(b.params.values()[i])),
                      p.default_value ? flow(param_to_yaml(*p.default_value)) : "required", p.unit, range_of(p), set_at});
    }
    if (spec != nullptr && spec->sample_time) {
      std::string set_at = spec->sample_time->loc.str();
      if (const auto bound = spec->bound.find("sample_time"); bound != spec->bound.end())
        set_at = "<- " + bound->second + " (" + set_at + ")";
      rows.push_back({b.name + ".sample_time", b.sample_time.str(), "", "s", "", set_at});
    }
  }
  return rows;
}

}  // namespace

int params_command(const Options& o) {
  if (o.positional.size() != 1) {
    std::fprintf(stderr, "trellis: expected one graph file\n");
    return kUsage;
  }
  std::unique_ptr<CompiledGraph> g;
  try {
    g = compile_graph(load_graph(o.positional[0], o.load));
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    return kInvalidGraph;
  }
  std::printf("%s: tunables (override as --set PATH=VALUE, or PATH: VALUE in a -p file)\n\n", g->name.c_str());
  print_table("graph settings", settings_rows(*g));
  print_table("subsystem parameters", subsystem_rows(g->spec));
  print_table("block parameters", block_rows(*g));
  return kOk;
}

}  // namespace trellis::cli
