// Turns a GraphSpec into a CompiledGraph: builds every block from its checked parameters, connects the wires,
// infers widths (graph_compiler_widths.cpp), orders the blocks by direct feedthrough, naming any algebraic loop
// (graph_compiler_order.cpp), resolves sample times (graph_compiler_rates.cpp), and binds each block to contiguous
// buffers. Each stage reports all of its problems at once, with file:line:column.

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "runtime/checked_int.h"
#include "runtime/graph_compiler.h"
#include "runtime/param_convert.h"
#include "runtime/param_element.h"
#include "runtime/solver_names.h"
#include "runtime/text_util.h"
#include "runtime/yaml_util.h"

namespace trellis {
namespace {

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

template <class Decl>
std::string names_of(const std::vector<Decl>& ports) {
  std::string s;
  for (const auto& p : ports) s += (s.empty() ? "" : ", ") + p.name;
  return s.empty() ? "none" : s;
}

template <class Decl>
std::string nearest_port(const std::string& name, const std::vector<Decl>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return did_you_mean(nearest_names(name, names));
}

int index_of_input(const Declarations& d, const std::string& name) {
  for (std::size_t i = 0; i < d.inputs().size(); ++i)
    if (d.inputs()[i].name == name) return static_cast<int>(i);
  return -1;
}

int index_of_output(const Declarations& d, const std::string& name) {
  for (std::size_t i = 0; i < d.outputs().size(); ++i)
    if (d.outputs()[i].name == name) return static_cast<int>(i);
  return -1;
}

// " (its elements set by overrides: static[0].r_safe at --set ...)": where the value a block complains about was
// changed, beside where it was written.
std::string element_overrides_note(const BlockSpec& b, const std::string& param) {
  std::string note;
  for (const ElementOverride& e : b.element_overrides) {
    if (e.param == param) note += (note.empty() ? "" : ", ") + e.path() + " at " + e.value.loc.str();
  }
  return note.empty() ? note : " (its elements set by overrides: " + note + ")";
}

}  // namespace

namespace compiling {

std::optional<Rational> Compiler::rational_setting(const ValueSpec& v, const char* what, bool positive) {
  std::optional<Rational> r;
  if (v.node.IsScalar()) r = parse_rational(v.node.Scalar());
  if (!r || (positive ? !(Rational{0, 1} < *r) : *r < Rational{0, 1})) {
    sink_.error(v.loc, std::string(what) + " must be " + (positive ? "a positive" : "a non-negative") +
                           " number of seconds (e.g. 0.01 or 1/3), found " +
                           (v.node.IsScalar() ? "'" + excerpt(v.node.Scalar()) + "'" : std::string(yaml_type_name(v.node))));
    return std::nullopt;
  }
  return r;
}

void Compiler::settings() {
  const SourceLoc graph_loc{spec_.file, 1, 1};
  if (auto it = spec_.clock.find("base_period"); it != spec_.clock.end()) {
    base_period_setting_ = rational_setting(it->second, "clock.base_period", true);
    base_period_loc_ = it->second.loc;
  }
  if (auto it = spec_.clock.find("duration"); it != spec_.clock.end()) {
    if (it->second.node.IsScalar() && it->second.node.Scalar() == "forever") g_->runs_forever = true;
    else if (auto d = rational_setting(it->second, "clock.duration", false)) g_->duration = *d;
  } else {
    sink_.error(graph_loc, "the graph has no clock.duration (seconds of simulated time); add 'clock: {duration: 60}'");
  }
  if (spec_.log_period) {
    log_period_setting_ = rational_setting(*spec_.log_period, "log.period", true);
    log_period_loc_ = spec_.log_period->loc;
  }
  if (spec_.seed) {
    ParamSpec seed = param::integer("seed", 1, "").in(Interval::at_least(0));
    std::string why;
    if (auto v = convert_param(seed, *spec_.seed, why)) g_->seed = static_cast<std::uint64_t>(std::get<std::int64_t>(*v));
    else sink_.error(spec_.seed->loc, "seed must be a non-negative integer");
  }

  SolverSettings& s = g_->solver;
  auto get = [&](const char* key) -> const ValueSpec* {
    auto it = spec_.solver.find(key);
    return it == spec_.solver.end() ? nullptr : &it->second;
  };
  auto real = [&](const char* key, double& into, Interval range) {
    if (const ValueSpec* v = get(key)) {
      std::string why;
      if (auto value = convert_param(param::real(std::string("solver.") + key, into, "", "").in(range), *v, why))
        into = std::get<double>(*value);
      else sink_.error(v->loc, why);
    }
  };
  // Each type reads only its own choice (cvode the method, erk the table), so that a graph written for one
  // solver switches to another with a single --set solver.type=...
  auto choose = [&](const char* key, auto& choices, auto& into, const std::string& expected) {
    if (const ValueSpec* v = get(key)) {
      const std::string name = v->node.IsScalar() ? v->node.Scalar() : "";
      if (auto choice = choice_named(choices, name)) into = *choice;
      else sink_.error(v->loc, std::string("solver.") + key + " is one of: " + expected + "; found '" + excerpt(name) +
                               "'");
    }
  };
  choose("type", kSolverTypes, s.type, names_of(kSolverTypes, ", "));
  choose("method", kCvodeMethods, s.method, "adams (non-stiff), bdf (stiff)");
  choose("table", kErkTables, s.table, names_of(kErkTables, ", "));
  real("rtol", s.rtol, Interval::above(0));
  real("atol", s.atol, Interval::above(0));
  real("max_step", s.max_step, Interval::at_least(0));
  if (const ValueSpec* v = get("substeps")) {
    std::string why;
    if (auto value = convert_param(param::integer("solver.substeps", 1, "").in(Interval::closed(1, 100000)), *v, why))
      s.substeps = static_cast<int>(std::get<std::int64_t>(*value));
    else sink_.error(v->loc, why);
  }
}

std::optional<SampleTime> Compiler::parse_sample_time(const ValueSpec& v) {
  const std::string expected =
      "expected 'continuous', 'inherited', 'constant', a period in seconds (0.01, 1/3) or {period, offset}";
  if (v.node.IsScalar()) {
    const std::string& s = v.node.Scalar();
    if (s == "continuous") return SampleTime::continuous();
    if (s == "inherited") return SampleTime::inherited();
    if (s == "constant") return SampleTime::constant();
    if (auto p = parse_rational(s); p && Rational{0, 1} < *p) return SampleTime::periodic(*p);
    sink_.error(v.loc, "bad sample_time '" + excerpt(s) + "': " + expected);
    return std::nullopt;
  }
  if (v.node.IsMap() && v.node["period"]) {
    const auto period = rational_setting({v.node["period"], loc_of(v.node["period"], v.loc.file)}, "sample_time.period", true);
    Rational offset{0, 1};
    if (v.node["offset"]) {
      auto o = rational_setting({v.node["offset"], loc_of(v.node["offset"], v.loc.file)}, "sample_time.offset", false);
      if (!o) return std::nullopt;
      offset = *o;
    }
    if (!period) return std::nullopt;
    if (!(offset < *period)) {
      sink_.error(v.loc, "sample_time offset must be smaller than its period");
      return std::nullopt;
    }
    return SampleTime::periodic(*period, offset);
  }
  sink_.error(v.loc, "bad sample_time: " + expected);
  return std::nullopt;
}

void Compiler::instantiate() {
  g_->blocks.reserve(spec_.blocks.size());
  for (const BlockSpec& b : spec_.blocks) {
    const int index = static_cast<int>(g_->blocks.size());
    g_->block_index[b.name] = index;
    g_->blocks.emplace_back();
    failed_.push_back(true);
    CompiledBlock& cb = g_->blocks.back();
    cb.name = b.name;
    cb.loc = b.loc;

    const BlockType* type = registry_.find(b.type);
    if (type == nullptr) {
      std::string hint;
      for (const auto& n : registry_.closest_names(b.type)) hint += (hint.empty() ? " (did you mean: " : ", ") + n;
      if (!hint.empty()) hint += "?)";
      sink_.error(b.type_loc, "unknown block type '" + excerpt(b.type) + "'" + hint + "; 'trellis blocks' lists every type");
      continue;
    }
    cb.type = type;

    bool params_ok = true;
    auto check_declared = [&](const std::string& name, const SourceLoc& loc) {
      const bool declared = std::any_of(type->params.begin(), type->params.end(),
                                        [&](const ParamSpec& p) { return p.name == name; });
      if (!declared) {
        std::string list;
        std::vector<std::string> names;
        for (const auto& p : type->params) list += (list.empty() ? "" : ", ") + p.name, names.push_back(p.name);
        sink_.error(loc, "block '" + b.name + "' (" + b.type + ") has no parameter '" + name + "' (its parameters: " +
                             (list.empty() ? "none" : list) + ")" + did_you_mean(nearest_names(name, names)));
        params_ok = false;
      }
    };
    for (const auto& [name, value] : b.params) check_declared(name, value.loc);
    for (const ElementOverride& e : b.element_overrides) check_declared(e.param, e.value.loc);
    std::vector<ParamValue> values;
    for (const ParamSpec& p : type->params) {
      const auto given = std::find_if(b.params.begin(), b.params.end(), [&](const auto& kv) { return kv.first == p.name; });
      const auto first_element = std::find_if(b.element_overrides.begin(), b.element_overrides.end(),
                                              [&](const ElementOverride& e) { return e.param == p.name; });
      cb.param_sources.push_back(given == b.params.end() ? ValueSpec{} : given->second);
      cb.param_given.push_back(given != b.params.end());
      if (given == b.params.end() && p.is_required()) {
        // Reported at the element override, if there is one: it changes a value the block does not have.
        const bool element = first_element != b.element_overrides.end();
        sink_.error(element ? first_element->value.loc : b.loc,
                    "block '" + b.name + "' (" + b.type + ") needs parameter '" + p.name + "'" +
                        (element ? " as a whole (the override of " + first_element->path() + " sets one element)"
                                 : "") +
                        ": " + p.describe_expected() + (p.doc.empty() ? "" : " (" + p.doc + ")"));
        params_ok = false;
        values.emplace_back(0.0);
        continue;
      }
      std::string why;
      if (given == b.params.end()) {
        values.push_back(*p.default_value);
      } else if (auto v = convert_param(p, given->second, why)) {
        values.push_back(std::move(*v));
      } else {
        sink_.error(given->second.loc, "block '" + b.name + "' (" + b.type + "): " + why);
        params_ok = false;
        values.emplace_back(0.0);
        continue;
      }
      for (auto e = first_element; e != b.element_overrides.end(); ++e) {
        if (e->param != p.name) continue;
        if (!apply_element_override(p, values.back(), *e, why)) {
          sink_.error(e->value.loc, "block '" + b.name + "' (" + b.type + "): " + why);
          params_ok = false;
        }
      }
    }
    if (!params_ok) continue;
    cb.params = Params(&type->params, std::move(values));

    try {
      cb.block = type->make(cb.params, cb.decl);
    } catch (const ParamError& e) {
      SourceLoc where = b.loc;
      for (const auto& [name, value] : b.params)
        if (name == e.param()) where = value.loc;
      sink_.error(where, "block '" + b.name + "' (" + b.type + "): " +
                             (e.param().empty() ? "" : "parameter '" + e.param() + "': ") + e.what() +
                             element_overrides_note(b, e.param()));
      continue;
    } catch (const std::exception& e) {
      sink_.error(b.loc, "block '" + b.name + "' (" + b.type + ") could not be configured: " + e.what());
      continue;
    }

    bool decl_ok = true;
    std::set<std::string> port_names;
    for (const auto& in : cb.decl.inputs()) {
      if (in.width == 0 || in.width < kInheritedWidth || !port_names.insert(in.name).second) decl_ok = false;
    }
    for (const auto& out : cb.decl.outputs()) {
      if (out.width == 0 || out.width < kInheritedWidth || !port_names.insert(out.name).second) decl_ok = false;
      if (out.width_of_input >= static_cast<int>(cb.decl.inputs().size())) decl_ok = false;
    }
    if (!decl_ok) {
      sink_.error(b.loc, "block type '" + b.type + "' declared invalid ports (zero width or duplicate names) for these parameters");
      continue;
    }

    cb.sample_time = cb.decl.sample_time();
    if (b.sample_time) {
      if (!cb.decl.sample_time_overridable()) {
        sink_.error(b.sample_time->loc, "block type '" + b.type + "' has a fixed sample time (" +
                                            cb.decl.sample_time().str() + "); remove 'sample_time'");
        continue;
      }
      const auto st = parse_sample_time(*b.sample_time);
      if (!st) continue;
      cb.sample_time = *st;
    }
    if (cb.decl.continuous_states() > 0 && cb.sample_time.kind != SampleTime::Kind::Continuous) {
      sink_.error(b.loc, "block '" + b.name + "' has continuous states and must have a continuous sample time");
      continue;
    }
    for (const auto& w : cb.decl.warnings()) g_->warnings.push_back(b.loc.str() + ": warning: block '" + b.name + "': " + w);
    cb.in_width.assign(cb.decl.inputs().size(), kInheritedWidth);
    cb.in_writer.assign(cb.decl.inputs().size(), -1);
    cb.in_offset.assign(cb.decl.inputs().size(), 0);
    cb.out_width.assign(cb.decl.outputs().size(), kInheritedWidth);
    cb.out_offset.assign(cb.decl.outputs().size(), 0);
    for (std::size_t i = 0; i < cb.decl.inputs().size(); ++i) cb.in_width[i] = cb.decl.inputs()[i].width;
    for (std::size_t i = 0; i < cb.decl.outputs().size(); ++i) cb.out_width[i] = cb.decl.outputs()[i].width;
    cb.in_layout.assign(cb.decl.inputs().size(), {});
    cb.out_layout.clear();
    for (const OutputDecl& out : cb.decl.outputs()) cb.out_layout.push_back(out.layout);
    failed_.back() = false;
  }
}

int Compiler::block_named(const std::string& name, const SourceLoc& loc) {
  const auto it = g_->block_index.find(name);
  if (it != g_->block_index.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& entry : g_->block_index) names.push_back(entry.first);
  sink_.error(loc, "the graph has no block '" + name + "'" + did_you_mean(nearest_names(name, names)));
  return -1;
}

void Compiler::connect() {
  std::map<std::pair<int, int>, const WireSpec*> writer_of;
  fed_by_failed_.resize(g_->blocks.size());
  for (std::size_t b = 0; b < g_->blocks.size(); ++b) fed_by_failed_[b].assign(g_->blocks[b].in_width.size(), false);
  for (const WireSpec& w : spec_.wires) {
    const int from = block_named(w.from.block, w.from.loc);
    const int to = block_named(w.to.block, w.to.loc);
    if (from < 0 || to < 0 || failed_[to]) continue;
    const CompiledBlock& dst = g_->blocks[to];
    if (failed_[from]) {
      // Its writer was reported where it failed; the input is not "unconnected", and what follows from its width
      // is not reported either (see failure_follows_wires()).
      if (const int in = index_of_input(dst.decl, w.to.port); in >= 0) fed_by_failed_[to][in] = true;
      continue;
    }
    const CompiledBlock& src = g_->blocks[from];
    const int out = index_of_output(src.decl, w.from.port);
    if (out < 0) {
      const bool is_input = index_of_input(src.decl, w.from.port) >= 0;
      sink_.error(w.from.loc, "block '" + src.name + "' (" + src.type->name + ") has no output '" + w.from.port + "'" +
                                  (is_input ? " ('" + w.from.port + "' is an input; a wire starts at an output)" : "") +
                                  "; its outputs: " + names_of(src.decl.outputs()) +
                                  (is_input ? "" : nearest_port(w.from.port, src.decl.outputs())));
      continue;
    }
    const int in = index_of_input(dst.decl, w.to.port);
    if (in < 0) {
      const bool is_output = index_of_output(dst.decl, w.to.port) >= 0;
      sink_.error(w.to.loc, "block '" + dst.name + "' (" + dst.type->name + ") has no input '" + w.to.port + "'" +
                                (is_output ? " ('" + w.to.port + "' is an output; a wire ends at an input)" : "") +
                                "; its inputs: " + names_of(dst.decl.inputs()) +
                                (is_output ? "" : nearest_port(w.to.port, dst.decl.inputs())));
      continue;
    }
    const auto key = std::make_pair(to, in);
    if (auto prior = writer_of.find(key); prior != writer_of.end()) {
      sink_.error(w.to.loc, "input '" + w.to.str() + "' already has a writer ('" + prior->second->from.str() +
                                "', wired at " + prior->second->to.loc.str() + "); an input takes exactly one wire");
      continue;
    }
    writer_of[key] = &w;
    wires_.push_back({from, out, to, in, w.from.sliced ? w.from.begin : 0, w.from.sliced ? w.from.end : -1, &w});
    g_->blocks[to].in_writer[in] = from;
  }
}

void Compiler::bind() {
  int total = 0, zeros = 1, nxc = 0, nxd = 0;
  for (CompiledBlock& b : g_->blocks) {
    for (std::size_t o = 0; o < b.out_width.size(); ++o) {
      b.out_offset[o] = total;
      total += b.out_width[o];
    }
    for (std::size_t i = 0; i < b.in_width.size(); ++i)
      if (b.in_writer[i] < 0) zeros = std::max(zeros, b.in_width[i]);
    b.nxc = b.decl.continuous_states();
    const int states_of = b.decl.discrete_states_of_input();
    b.nxd = states_of >= 0 ? b.in_width[states_of] : b.decl.discrete_states();
    b.xc_offset = nxc;
    b.xd_offset = nxd;
    nxc += b.nxc;
    nxd += b.nxd;
  }
  g_->signals.assign(total, 0.0);
  g_->zeros.assign(zeros, 0.0);
  g_->xc.assign(nxc, 0.0);
  g_->dxc.assign(nxc, 0.0);
  g_->xd.assign(nxd, 0.0);
  for (const Wire& w : wires_) {
    CompiledBlock& dst = g_->blocks[w.to_block];
    dst.in_offset[w.to_port] = g_->blocks[w.from_block].out_offset[w.from_port] + w.begin;
  }
  for (CompiledBlock& b : g_->blocks) {
    Block& block = *b.block;
    BlockBinding::size_ports(block, static_cast<int>(b.in_width.size()), static_cast<int>(b.out_width.size()));
    for (std::size_t i = 0; i < b.in_width.size(); ++i) {
      const bool connected = b.in_writer[i] >= 0;
      const double* data = connected ? g_->signals.data() + b.in_offset[i] : g_->zeros.data();
      BlockBinding::bind_input(block, static_cast<int>(i), data, b.in_width[i], connected);
      if (connected) BlockBinding::bind_input_layout(block, static_cast<int>(i), b.in_layout[i]);
    }
    for (std::size_t o = 0; o < b.out_width.size(); ++o)
      BlockBinding::bind_output(block, static_cast<int>(o), g_->signals.data() + b.out_offset[o], b.out_width[o]);
    BlockBinding::bind_states(block, g_->xc.data() + b.xc_offset, g_->dxc.data() + b.xc_offset, b.nxc,
                              g_->xd.data() + b.xd_offset, b.nxd);
    const double period = b.sample_time.kind == SampleTime::Kind::Periodic ? b.sample_time.period.to_double() : 0.0;
    BlockBinding::bind_timing(block, period, splitmix64(g_->seed ^ fnv1a(b.name)));
    BlockBinding::bind_name(block, b.name);
  }
}

// Blocks' own checks of what only resolution decides (input widths, sample periods).
void Compiler::check_resolved() {
  for (const CompiledBlock& b : g_->blocks) {
    try {
      b.block->check();
    } catch (const ParamError& e) {
      SourceLoc where = b.loc;
      std::string note;
      if (const BlockSpec* spec = spec_.find_block(b.name)) {
        for (const auto& [name, value] : spec->params)
          if (name == e.param()) where = value.loc;
        note = element_overrides_note(*spec, e.param());
      }
      sink_.error(where, "block '" + b.name + "' (" + b.type->name + "): " +
                             (e.param().empty() ? "" : "parameter '" + e.param() + "': ") + e.what() + note);
    } catch (const std::exception& e) {
      sink_.error(b.loc, "block '" + b.name + "' (" + b.type->name + "): " + e.what());
    }
  }
}

// Logs every output whose "block.port" matches the pattern's glob (a pattern without '.' is over block names:
// all their outputs); false when none does.
bool Compiler::log_pattern(const LogPattern& p, const std::function<void(const PortRef&)>& log) {
  const std::string glob = p.pattern.find('.') == std::string::npos ? p.pattern + ".*" : p.pattern;
  bool matched = false;
  for (const CompiledBlock& b : g_->blocks) {
    for (const OutputDecl& out : b.decl.outputs()) {
      if (::fnmatch(glob.c_str(), (b.name + "." + out.name).c_str(), 0) != 0) continue;
      matched = true;
      log(PortRef{b.name, out.name, 0, -1, false, p.loc});
    }
  }
  return matched;
}

// A metric over a window the run never reaches would reduce no sample (it used to say null): an error at the
// bound that puts it outside [0, clock.duration].
bool Compiler::window_within_run(const MetricSpec& m) {
  if (m.until_time && *m.until_time < 0) {
    sink_.error(m.until_loc, "metric '" + m.name + "': its window ends at until = " + number_text(*m.until_time) +
                                 " s, before the run starts at 0 s; it would reduce no sample");
    return false;
  }
  if (g_->runs_forever || !m.from_time) return true;
  const double duration = g_->duration.to_double();
  if (*m.from_time <= duration) return true;
  const std::string why = "metric '" + m.name + "': its window starts at from = " + number_text(*m.from_time) +
                          " s, after the run ends (clock.duration = " + number_text(duration) + " s)";
  // A duration from the command line (--set clock.duration=...: a shortened look at a long experiment) keeps
  // the metric, null in metrics.json, with a warning; a graph file that contradicts itself is an error.
  const auto duration_spec = spec_.clock.find("duration");
  if (duration_spec != spec_.clock.end() && duration_spec->second.loc.line == 0) {
    g_->warnings.push_back(m.from_loc.str() + ": warning: " + why + " by " + duration_spec->second.loc.str() +
                           "; its value is null");
    return true;
  }
  sink_.error(m.from_loc, why + "; it would reduce no sample (lengthen the run, or remove the metric in a variant)");
  return false;
}

void Compiler::outputs_used_by_log_and_metrics() {
  std::set<std::string> logged;
  auto log = [&](const PortRef& ref) -> std::optional<ResolvedSignal> {
    try {
      ResolvedSignal r = g_->resolve_signal(ref);
      for (int i = 0; i < r.width; ++i) {
        const std::string column = r.column(i);
        if (logged.insert(column).second) g_->log_columns.push_back({column, r.offset + i});
      }
      return r;
    } catch (const GraphError& e) {
      for (const auto& d : e.diagnostics()) sink_.error(d.where, d.message);
      return std::nullopt;
    }
  };
  for (const PortRef& r : spec_.logged) log(r);
  for (const LogPattern& p : spec_.log_patterns) {
    if (!log_pattern(p, log)) {
      sink_.error(p.loc, "log pattern '" + excerpt(p.pattern) + "' matches no output of any block (patterns are "
                         "globs over 'block.port', or over block names: 'robot.*', 'controller/*', all)");
    }
  }
  for (const PlotSpec& p : spec_.plots) {
    for (const PanelSpec& panel : p.panels) {
      for (const SeriesSpec& s : panel.series) {
        log(s.y);
        if (s.x) log(*s.x);
      }
      for (const BandSpec& b : panel.bands) log(b.signal);
      if (!panel.obstacles) continue;
      const auto r = log(*panel.obstacles);
      const std::vector<std::string>& fields = r ? r->layout.fields : std::vector<std::string>{};
      auto has = [&](const char* f) { return std::find(fields.begin(), fields.end(), f) != fields.end(); };
      if (r && (!has("x") || !has("y") || !has("r_safe")))
        sink_.error(panel.obstacles->loc, "a panel's 'obstacles' are records with fields x, y and r_safe; '" +
                                              panel.obstacles->str() + "' is " + r->layout.str());
    }
  }
  static const std::map<std::string, Reduce> reductions = {
      {"min", Reduce::Min},   {"max", Reduce::Max},           {"max_abs", Reduce::MaxAbs},
      {"mean", Reduce::Mean}, {"rms", Reduce::Rms},           {"last", Reduce::Last},
      {"integral", Reduce::Integral}, {"time_nonzero", Reduce::TimeNonzero}, {"count_rising", Reduce::CountRising}};
  for (const MetricSpec& m : spec_.metrics) {
    const auto r = reductions.find(m.reduce);
    if (r == reductions.end()) {
      sink_.error(m.loc, "metric '" + m.name + "': reduce '" + excerpt(m.reduce) + "' is not one of: min, max, max_abs, mean, "
                         "rms, last, integral, time_nonzero, count_rising");
      continue;
    }
    try {
      const auto [offset, width] = g_->resolve_output(m.signal);
      if (width != 1) {
        sink_.error(m.signal.loc, "metric '" + m.name + "' reduces one element; select it, e.g. '" + m.signal.block + "." +
                                      m.signal.port + "[0]'");
        continue;
      }
      if (!window_within_run(m)) continue;
      CompiledMetric compiled{m.name, offset, r->second, m.from_time.value_or(-1e300), m.until_time.value_or(1e300)};
      if (m.gate) {
        const auto [gate_offset, gate_width] = g_->resolve_output(m.gate->signal);
        if (!m.gate->equals.empty() && static_cast<int>(m.gate->equals.size()) != gate_width) {
          sink_.error(m.gate->equals_loc, "metric '" + m.name + "': 'while' compares " + std::to_string(gate_width) +
                                       " element(s) of '" + m.gate->signal.str() + "' with " +
                                       std::to_string(m.gate->equals.size()) + " value(s) in 'equals'; give one per element");
          continue;
        }
        compiled.gate_offset = gate_offset;
        compiled.gate_width = gate_width;
        compiled.gate_equals = m.gate->equals;
        compiled.gate_after = m.gate->after;
      }
      g_->metrics.push_back(std::move(compiled));
    } catch (const GraphError& e) {
      for (const auto& d : e.diagnostics()) sink_.error(d.where, d.message);
    }
  }
}

}  // namespace compiling

int CompiledGraph::find_block(const std::string& n) const {
  const auto it = block_index.find(n);
  return it == block_index.end() ? -1 : it->second;
}

ResolvedSignal CompiledGraph::resolve_signal(const PortRef& given) const {
  PortRef ref = given;
  if (const auto alias = spec.output_aliases.find(given.block + "." + given.port); alias != spec.output_aliases.end()) {
    ref = alias->second;  // a subsystem's exported output: compose the slices, carry the names
    ref.loc = given.loc;
    if (alias->second.named() && (given.sliced || given.named())) {
      throw GraphError(given.loc, "'" + given.str() + "' selects within '" + alias->second.str() +
                                      "', an exported selection by name; export the whole port to select within it");
    }
    if (given.named()) {
      ref.record = given.record;
      ref.field = given.field;
    }
    if (given.sliced) {
      const auto begin = checked_add(alias->second.begin, given.begin);
      const auto end = given.end < 0 ? std::optional<int>(alias->second.end) : checked_add(alias->second.begin, given.end);
      if (!begin || !end) throw GraphError(given.loc, "element selection '" + given.str() + "' starts outside any port");
      ref.begin = *begin;
      ref.end = *end;
      ref.sliced = true;
    }
  }
  if (ref.sliced && !valid_slice(ref.begin, ref.end))
    throw GraphError(given.loc, "element selection '" + given.str() + "' starts outside any port");
  const int b = find_block(ref.block);
  if (b < 0) {
    std::vector<std::string> names;
    for (const auto& block : blocks) names.push_back(block.name);
    throw GraphError(ref.loc, "the graph has no block '" + ref.block + "'" + did_you_mean(nearest_names(ref.block, names)));
  }
  const CompiledBlock& cb = blocks[b];
  const int o = index_of_output(cb.decl, ref.port);
  if (o < 0) {
    throw GraphError(ref.loc, "block '" + cb.name + "' (" + cb.type->name + ") has no output '" + ref.port +
                                  "'; its outputs: " + names_of(cb.decl.outputs()) + nearest_port(ref.port, cb.decl.outputs()));
  }
  std::string why;
  const auto sel = select_in(cb.out_layout[o], cb.out_width[o], ref.sliced ? ref.begin : 0, ref.sliced ? ref.end : -1,
                             ref.record, ref.field, why);
  if (!sel) throw GraphError(ref.loc, (ref.named() ? "'" : "element selection '") + ref.str() + "' " + why);
  return {cb.name, ref.port, cb.out_offset[o] + sel->begin, sel->begin, sel->end - sel->begin, sel->layout};
}

std::pair<int, int> CompiledGraph::resolve_output(const PortRef& ref) const {
  const ResolvedSignal r = resolve_signal(ref);
  return {r.offset, r.width};
}

std::unique_ptr<CompiledGraph> compile_graph(const GraphSpec& spec, const Registry& registry) {
  return compiling::Compiler(spec, registry).run();
}

}  // namespace trellis
