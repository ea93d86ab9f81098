// Turns a GraphSpec into a CompiledGraph: builds every block from its checked parameters, connects the wires,
// infers widths and sample times, orders the blocks by direct feedthrough (naming any algebraic loop), and binds
// each block to contiguous buffers. Each stage reports all of its problems at once, with file:line:column.

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "runtime/compiled_graph.h"
#include "runtime/param_convert.h"
#include "runtime/text_util.h"
#include "runtime/yaml_util.h"

namespace trellis {
namespace {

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

struct Wire {
  int from_block = -1, from_port = -1;
  int to_block = -1, to_port = -1;
  int begin = 0, end = -1;  // element slice of the source port; end resolved once widths are known
  const WireSpec* spec = nullptr;
};

class Compiler {
 public:
  Compiler(const GraphSpec& spec, const Registry& registry) : spec_(spec), registry_(registry) {}

  std::unique_ptr<CompiledGraph> run() {
    g_ = std::make_unique<CompiledGraph>();
    g_->spec = spec_;
    g_->name = spec_.name;
    settings();
    instantiate();
    connect();
    resolve_widths();
    check_inputs();
    sink_.throw_if_any();
    order_blocks();
    sink_.throw_if_any();
    resolve_sample_times();
    sink_.throw_if_any();
    bind();
    check_resolved();
    outputs_used_by_log_and_metrics();
    sink_.throw_if_any();
    return std::move(g_);
  }

 private:
  void settings();
  void instantiate();
  void connect();
  void resolve_widths();
  void check_inputs();
  void order_blocks();
  void resolve_sample_times();
  void bind();
  void check_resolved();
  void outputs_used_by_log_and_metrics();

  std::optional<SampleTime> parse_sample_time(const ValueSpec& v);
  std::optional<Rational> rational_setting(const ValueSpec& v, const char* what, bool positive);
  int block_named(const std::string& name, const SourceLoc& loc);

  const GraphSpec& spec_;
  const Registry& registry_;
  DiagnosticSink sink_;
  std::unique_ptr<CompiledGraph> g_;
  std::map<std::string, int> index_;
  std::vector<Wire> wires_;
  std::vector<bool> failed_;  // blocks that could not be built: their wires are not checked
  std::optional<Rational> base_period_setting_;
  std::optional<Rational> log_period_setting_;
  SourceLoc base_period_loc_, log_period_loc_;
};

std::optional<Rational> Compiler::rational_setting(const ValueSpec& v, const char* what, bool positive) {
  std::optional<Rational> r;
  if (v.node.IsScalar()) r = parse_rational(v.node.Scalar());
  if (!r || (positive ? !(Rational{0, 1} < *r) : *r < Rational{0, 1})) {
    sink_.error(v.loc, std::string(what) + " must be " + (positive ? "a positive" : "a non-negative") +
                           " number of seconds (e.g. 0.01 or 1/3), found " +
                           (v.node.IsScalar() ? "'" + v.node.Scalar() + "'" : std::string(yaml_type_name(v.node))));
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
  if (const ValueSpec* v = get("type")) {
    const std::string t = v->node.IsScalar() ? v->node.Scalar() : "";
    if (t == "cvode") s.type = SolverSettings::Type::Cvode;
    else if (t == "rk4") s.type = SolverSettings::Type::Rk4;
    else sink_.error(v->loc, "solver.type is one of: cvode, rk4; found '" + t + "'");
  }
  if (const ValueSpec* v = get("method")) {
    const std::string m = v->node.IsScalar() ? v->node.Scalar() : "";
    if (m == "adams") s.method = SolverSettings::Method::Adams;
    else if (m == "bdf") s.method = SolverSettings::Method::Bdf;
    else sink_.error(v->loc, "solver.method is one of: adams (non-stiff), bdf (stiff); found '" + m + "'");
  }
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
    sink_.error(v.loc, "bad sample_time '" + s + "': " + expected);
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
  for (const BlockSpec& b : spec_.blocks) {
    const int index = static_cast<int>(g_->blocks.size());
    index_[b.name] = index;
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
      sink_.error(b.type_loc, "unknown block type '" + b.type + "'" + hint + "; 'trellis blocks' lists every type");
      continue;
    }
    cb.type = type;

    bool params_ok = true;
    for (const auto& [name, value] : b.params) {
      const bool declared = std::any_of(type->params.begin(), type->params.end(),
                                        [&](const ParamSpec& p) { return p.name == name; });
      if (!declared) {
        std::string list;
        for (const auto& p : type->params) list += (list.empty() ? "" : ", ") + p.name;
        sink_.error(value.loc, "block '" + b.name + "' (" + b.type + ") has no parameter '" + name +
                                   "' (its parameters: " + (list.empty() ? "none" : list) + ")");
        params_ok = false;
      }
    }
    std::vector<ParamValue> values;
    for (const ParamSpec& p : type->params) {
      const auto given = std::find_if(b.params.begin(), b.params.end(), [&](const auto& kv) { return kv.first == p.name; });
      if (given == b.params.end()) {
        cb.param_sources.push_back({});
        cb.param_given.push_back(false);
        if (p.is_required()) {
          sink_.error(b.loc, "block '" + b.name + "' (" + b.type + ") needs parameter '" + p.name + "': " +
                                 p.describe_expected() + (p.doc.empty() ? "" : " (" + p.doc + ")"));
          params_ok = false;
          values.emplace_back(0.0);
        } else {
          values.push_back(*p.default_value);
        }
        continue;
      }
      cb.param_sources.push_back(given->second);
      cb.param_given.push_back(true);
      std::string why;
      if (auto v = convert_param(p, given->second, why)) {
        values.push_back(std::move(*v));
      } else {
        sink_.error(given->second.loc, "block '" + b.name + "' (" + b.type + "): " + why);
        params_ok = false;
        values.emplace_back(0.0);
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
                             (e.param().empty() ? "" : "parameter '" + e.param() + "': ") + e.what());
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
    failed_.back() = false;
  }
}

int Compiler::block_named(const std::string& name, const SourceLoc& loc) {
  const auto it = index_.find(name);
  if (it != index_.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& entry : index_) names.push_back(entry.first);
  const auto close = closest_matches(name, names, 1);
  const std::string hint = close.empty() ? "" : " (did you mean '" + close.front() + "'?)";
  sink_.error(loc, "the graph has no block '" + name + "'" + hint);
  return -1;
}

void Compiler::connect() {
  std::map<std::pair<int, int>, const WireSpec*> writer_of;
  for (const WireSpec& w : spec_.wires) {
    const int from = block_named(w.from.block, w.from.loc);
    const int to = block_named(w.to.block, w.to.loc);
    if (from < 0 || to < 0 || failed_[from] || failed_[to]) continue;
    const CompiledBlock& src = g_->blocks[from];
    const CompiledBlock& dst = g_->blocks[to];
    const int out = index_of_output(src.decl, w.from.port);
    if (out < 0) {
      const bool is_input = index_of_input(src.decl, w.from.port) >= 0;
      sink_.error(w.from.loc, "block '" + src.name + "' (" + src.type->name + ") has no output '" + w.from.port + "'" +
                                  (is_input ? " ('" + w.from.port + "' is an input; a wire starts at an output)" : "") +
                                  "; its outputs: " + names_of(src.decl.outputs()));
      continue;
    }
    const int in = index_of_input(dst.decl, w.to.port);
    if (in < 0) {
      const bool is_output = index_of_output(dst.decl, w.to.port) >= 0;
      sink_.error(w.to.loc, "block '" + dst.name + "' (" + dst.type->name + ") has no input '" + w.to.port + "'" +
                                (is_output ? " ('" + w.to.port + "' is an output; a wire ends at an input)" : "") +
                                "; its inputs: " + names_of(dst.decl.inputs()));
      continue;
    }
    const auto key = std::make_pair(to, in);
    if (auto prior = writer_of.find(key); prior != writer_of.end()) {
      sink_.error(w.to.loc, "input '" + w.to.str() + "' already has a writer ('" + prior->second->from.str() +
                                "', wired at " + prior->second->to.loc.str() + "); an input takes exactly one wire");
      continue;
    }
    writer_of[key] = &w;
    wires_.push_back({from, out, to, in, w.from.begin, w.from.sliced ? w.from.end : -1, &w});
    g_->blocks[to].in_writer[in] = from;
  }
}

void Compiler::resolve_widths() {
  // An optional input of inherited width that nothing drives is absent: 0 wide (check_inputs() reports an output
  // that would take its width from it).
  for (CompiledBlock& b : g_->blocks) {
    for (std::size_t i = 0; i < b.in_width.size(); ++i)
      if (b.in_writer[i] < 0 && b.in_width[i] < 0 && b.decl.inputs()[i].optional) b.in_width[i] = 0;
  }
  std::vector<bool> slice_reported(wires_.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < wires_.size(); ++i) {
      Wire& w = wires_[i];
      const int source_width = g_->blocks[w.from_block].out_width[w.from_port];
      if (source_width < 0 || slice_reported[i]) continue;
      const int end = w.end < 0 ? source_width : w.end;
      if (w.begin >= source_width || end > source_width) {
        sink_.error(w.spec->from.loc, "element selection '" + w.spec->from.str() + "' is outside the port, which has " +
                                          std::to_string(source_width) + " elements");
        slice_reported[i] = true;
        failed_[w.to_block] = true;  // its width cannot be known: say nothing more about it
        continue;
      }
      int& dst = g_->blocks[w.to_block].in_width[w.to_port];
      if (dst < 0) {
        dst = end - w.begin;
        changed = true;
      }
    }
    for (CompiledBlock& b : g_->blocks) {
      for (std::size_t o = 0; o < b.out_width.size(); ++o) {
        const int from_input = b.block ? b.decl.outputs()[o].width_of_input : -1;
        if (b.out_width[o] < 0 && from_input >= 0 && b.in_width[from_input] > 0) {
          b.out_width[o] = b.in_width[from_input];
          changed = true;
        }
      }
    }
  }
  for (std::size_t i = 0; i < wires_.size(); ++i) {
    Wire& w = wires_[i];
    const int source_width = g_->blocks[w.from_block].out_width[w.from_port];
    if (slice_reported[i] || source_width < 0) continue;
    if (w.end < 0) w.end = source_width;
    const CompiledBlock& dst = g_->blocks[w.to_block];
    const int carried = w.end - w.begin;
    if (dst.in_width[w.to_port] != carried) {
      sink_.error(w.spec->to.loc, "width mismatch: '" + w.spec->from.str() + "' carries " + std::to_string(carried) +
                                      (carried == 1 ? " element" : " elements") + " but input '" + w.spec->to.str() +
                                      "' of " + dst.type->name + " takes " + std::to_string(dst.in_width[w.to_port]));
    }
  }
  for (std::size_t b = 0; b < g_->blocks.size(); ++b) {
    const CompiledBlock& cb = g_->blocks[b];
    if (failed_[b]) continue;
    for (const auto& group : cb.decl.same_width_groups()) {
      const InputPort first = group.front();
      for (const InputPort p : group) {
        if (cb.in_width[p.index] > 0 && cb.in_width[first.index] > 0 && cb.in_width[p.index] != cb.in_width[first.index])
          sink_.error(cb.loc, "inputs '" + cb.decl.inputs()[first.index].name + "' (" + std::to_string(cb.in_width[first.index]) +
                                  " wide) and '" + cb.decl.inputs()[p.index].name + "' (" + std::to_string(cb.in_width[p.index]) +
                                  " wide) of block '" + cb.name + "' (" + cb.type->name + ") must have the same width");
      }
    }
    for (std::size_t i = 0; i < cb.in_width.size(); ++i) {
      if (cb.in_width[i] < 0 && cb.in_writer[i] >= 0)
        sink_.error(cb.loc, "cannot infer the width of input '" + cb.name + "." + cb.decl.inputs()[i].name +
                                "': it is wired in a loop of blocks whose widths follow their inputs");
    }
  }
}

void Compiler::check_inputs() {
  for (std::size_t b = 0; b < g_->blocks.size(); ++b) {
    const CompiledBlock& cb = g_->blocks[b];
    if (failed_[b]) continue;
    for (std::size_t i = 0; i < cb.decl.inputs().size(); ++i) {
      const InputDecl& in = cb.decl.inputs()[i];
      if (cb.in_writer[i] >= 0) continue;
      if (!in.optional) {
        sink_.error(cb.loc, "input '" + cb.name + "." + in.name + "' (" + cb.type->name + ", " +
                                (in.width > 0 ? std::to_string(in.width) + " wide" : std::string("of any width")) +
                                (in.doc.empty() ? "" : ": " + in.doc) + ") is not connected");
      } else if (in.width < 0) {
        for (const OutputDecl& o : cb.decl.outputs())
          if (o.width_of_input == static_cast<int>(i))
            sink_.error(cb.loc, "output '" + cb.name + "." + o.name + "' takes its width from the optional input '" +
                                    cb.name + "." + in.name + "', which is not connected; connect it");
      }
    }
  }
}

void Compiler::order_blocks() {
  const int n = static_cast<int>(g_->blocks.size());
  std::vector<std::vector<int>> next(n);
  std::vector<std::vector<std::string>> via(n);  // the input each edge enters, for messages
  for (const Wire& w : wires_) {
    const CompiledBlock& dst = g_->blocks[w.to_block];
    if (dst.decl.inputs()[w.to_port].feedthrough != Feedthrough::Direct) continue;
    next[w.from_block].push_back(w.to_block);
  }
  for (auto& list : next) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // Tarjan's strongly connected components: every component with a cycle is an algebraic loop.
  std::vector<int> index(n, -1), low(n, 0), stack;
  std::vector<bool> on_stack(n, false);
  int counter = 0;
  std::vector<std::vector<int>> loops;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (int w : next[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<int> component;
      int w = -1;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        component.push_back(w);
      } while (w != v);
      const bool self_loop = std::find(next[v].begin(), next[v].end(), v) != next[v].end();
      if (component.size() > 1 || self_loop) loops.push_back(component);
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);

  for (auto& component : loops) {
    // Walk one cycle inside the component, starting at its first-declared block, for a readable message.
    std::sort(component.begin(), component.end());
    const std::set<int> members(component.begin(), component.end());
    std::vector<int> path{component.front()};
    std::set<int> seen{component.front()};
    std::function<bool(int)> walk = [&](int v) {
      for (int w : next[v]) {
        if (!members.count(w)) continue;
        if (w == path.front()) return true;
        if (seen.count(w)) continue;
        seen.insert(w);
        path.push_back(w);
        if (walk(w)) return true;
        path.pop_back();
      }
      return false;
    };
    walk(component.front());
    std::string cycle;
    for (int v : path) cycle += g_->blocks[v].name + " -> ";
    cycle += g_->blocks[path.front()].name;
    sink_.error(g_->blocks[path.front()].loc,
                "algebraic loop: " + cycle + " (each block's output depends directly on its input); break it with a "
                "block without direct feedthrough, such as math.unit_delay or math.integrator");
  }
  if (!loops.empty()) return;

  // Kahn's algorithm, always taking the first-declared ready block, so the order is deterministic.
  std::vector<int> indegree(n, 0);
  for (int v = 0; v < n; ++v)
    for (int w : next[v]) ++indegree[w];
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int v = 0; v < n; ++v)
    if (indegree[v] == 0) ready.push(v);
  while (!ready.empty()) {
    const int v = ready.top();
    ready.pop();
    g_->order.push_back(v);
    for (int w : next[v])
      if (--indegree[w] == 0) ready.push(w);
  }
}

void Compiler::resolve_sample_times() {
  using Kind = SampleTime::Kind;
  const int n = static_cast<int>(g_->blocks.size());
  auto writers_of = [&](int b) {
    std::vector<int> w;
    for (int writer : g_->blocks[b].in_writer)
      if (writer >= 0) w.push_back(writer);
    return w;
  };
  // The base period: set in the clock, or the greatest common divisor of every explicit rate and offset.
  std::optional<Rational> base = base_period_setting_;
  if (!base) {
    for (const CompiledBlock& cb : g_->blocks) {
      if (cb.sample_time.kind != Kind::Periodic) continue;
      Rational r = base ? gcd(*base, cb.sample_time.period) : cb.sample_time.period;
      if (!cb.sample_time.offset.is_zero()) r = gcd(r, cb.sample_time.offset);
      base = r;
    }
  }
  const bool has_continuous = std::any_of(g_->blocks.begin(), g_->blocks.end(), [](const CompiledBlock& b) {
    return b.sample_time.kind == Kind::Continuous;
  });
  // Inherited blocks that nothing drives (sources such as a step or a sine) run at the base rate, as in Simulink.
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind != Kind::Inherited || !writers_of(b).empty()) continue;
    if (!base) {
      sink_.error(cb.loc, "block '" + cb.name + "' has no inputs and an inherited sample time, so it runs at the base "
                          "rate, but the graph has none: set clock.base_period, or this block's 'sample_time'");
      continue;
    }
    cb.sample_time = SampleTime::periodic(*base);
  }
  // Inherited blocks take the rate of what drives them: continuous if anything continuous drives them, else the
  // greatest common rate of their periodic drivers, else constant. Blocks in loops of inherited blocks take the
  // rate of the drivers that are known.
  for (int pass = 0; pass < 2; ++pass) {
    for (bool changed = true; changed;) {
      changed = false;
      for (int b = 0; b < n; ++b) {
        CompiledBlock& cb = g_->blocks[b];
        if (cb.sample_time.kind != Kind::Inherited) continue;
        bool continuous = false, unknown = false;
        std::optional<Rational> common;
        for (int w : writers_of(b)) {
          const SampleTime& st = g_->blocks[w].sample_time;
          if (st.kind == Kind::Continuous) continuous = true;
          else if (st.kind == Kind::Inherited) unknown = true;
          else if (st.kind == Kind::Periodic) {
            Rational r = common ? gcd(*common, st.period) : st.period;
            if (!st.offset.is_zero()) r = gcd(r, st.offset);
            common = r;
          }
        }
        if (continuous) cb.sample_time = SampleTime::continuous();
        else if (unknown && pass == 0) continue;
        else if (common) cb.sample_time = SampleTime::periodic(*common);
        else if (!unknown) cb.sample_time = SampleTime::constant();
        else continue;
        changed = true;
      }
    }
  }
  std::optional<Rational> common;
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind == Kind::Inherited) {
      sink_.error(cb.loc, "cannot infer a sample time for block '" + cb.name + "' (its inputs form a loop of inherited "
                          "sample times); set 'sample_time'");
    } else if (cb.sample_time.kind == Kind::Constant &&
               (cb.decl.discrete_states() > 0 || cb.decl.discrete_states_of_input() >= 0)) {
      sink_.error(cb.loc, "block '" + cb.name + "' has discrete states but only constant inputs, so it would never "
                          "update; set its 'sample_time'");
    } else if (cb.sample_time.kind == Kind::Periodic) {
      Rational r = common ? gcd(*common, cb.sample_time.period) : cb.sample_time.period;
      if (!cb.sample_time.offset.is_zero()) r = gcd(r, cb.sample_time.offset);
      common = r;
    }
  }
  if (!base) {
    if (common) {
      base = *common;
    } else {
      sink_.error({spec_.file, 1, 1}, std::string("the graph has no periodic blocks, so clock.base_period (the major "
                                                  "step") + (has_continuous ? " of the continuous solver" : "") +
                                          " must be set, e.g. 'clock: {base_period: 0.01}'");
      return;
    }
  }
  g_->base_period = *base;
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind != Kind::Periodic) continue;
    const auto p = exact_quotient(cb.sample_time.period, *base);
    const auto o = exact_quotient(cb.sample_time.offset, *base);
    if (!p || !o) {
      sink_.error(cb.loc, "sample time " + cb.sample_time.str() + " of block '" + cb.name +
                              "' is not a whole multiple of clock.base_period " + base->to_string() + " s");
      continue;
    }
    auto same = [&](const Rate& r) { return r.period == cb.sample_time.period && r.offset == cb.sample_time.offset; };
    auto it = std::find_if(g_->rates.begin(), g_->rates.end(), same);
    if (it == g_->rates.end()) {
      g_->rates.push_back({cb.sample_time.period, cb.sample_time.offset, *p, *o});
      it = g_->rates.end() - 1;
    }
    cb.rate = static_cast<int>(it - g_->rates.begin());
  }
  const Rational ticks = g_->duration / *base;
  g_->final_tick = g_->runs_forever ? std::numeric_limits<std::int64_t>::max() - 1 : ticks.num / ticks.den;
  if (log_period_setting_) {
    const auto every = exact_quotient(*log_period_setting_, *base);
    if (!every) sink_.error(log_period_loc_, "log.period must be a whole multiple of the base period " + base->to_string() + " s");
    else g_->log_every_ticks = *every;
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
      if (const BlockSpec* spec = spec_.find_block(b.name))
        for (const auto& [name, value] : spec->params)
          if (name == e.param()) where = value.loc;
      sink_.error(where, "block '" + b.name + "' (" + b.type->name + "): " +
                             (e.param().empty() ? "" : "parameter '" + e.param() + "': ") + e.what());
    } catch (const std::exception& e) {
      sink_.error(b.loc, "block '" + b.name + "' (" + b.type->name + "): " + e.what());
    }
  }
}

void Compiler::outputs_used_by_log_and_metrics() {
  std::set<std::string> logged;
  auto log = [&](const PortRef& ref) {
    try {
      const auto [offset, width] = g_->resolve_output(ref);
      const int begin = ref.sliced ? ref.begin : 0;
      for (int i = 0; i < width; ++i) {
        const std::string column = ref.block + "." + ref.port + "[" + std::to_string(begin + i) + "]";
        if (logged.insert(column).second) g_->log_columns.push_back({column, offset + i});
      }
    } catch (const GraphError& e) {
      for (const auto& d : e.diagnostics()) sink_.error(d.where, d.message);
    }
  };
  for (const PortRef& r : spec_.logged) log(r);
  for (const PlotSpec& p : spec_.plots) {
    for (const PanelSpec& panel : p.panels) {
      for (const SeriesSpec& s : panel.series) {
        log(s.y);
        if (s.x) log(*s.x);
      }
      for (const BandSpec& b : panel.bands) log(b.signal);
    }
  }
  static const std::map<std::string, Reduce> reductions = {
      {"min", Reduce::Min},   {"max", Reduce::Max},           {"max_abs", Reduce::MaxAbs},
      {"mean", Reduce::Mean}, {"rms", Reduce::Rms},           {"last", Reduce::Last},
      {"integral", Reduce::Integral}, {"time_nonzero", Reduce::TimeNonzero}, {"count_rising", Reduce::CountRising}};
  for (const MetricSpec& m : spec_.metrics) {
    const auto r = reductions.find(m.reduce);
    if (r == reductions.end()) {
      sink_.error(m.loc, "metric '" + m.name + "': reduce '" + m.reduce + "' is not one of: min, max, max_abs, mean, "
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
      g_->metrics.push_back({m.name, offset, r->second, m.from_time.value_or(-1e300), m.until_time.value_or(1e300)});
    } catch (const GraphError& e) {
      for (const auto& d : e.diagnostics()) sink_.error(d.where, d.message);
    }
  }
}

}  // namespace

int CompiledGraph::find_block(const std::string& n) const {
  for (std::size_t i = 0; i < blocks.size(); ++i)
    if (blocks[i].name == n) return static_cast<int>(i);
  return -1;
}

std::pair<int, int> CompiledGraph::resolve_output(const PortRef& given) const {
  PortRef ref = given;
  if (const auto alias = spec.output_aliases.find(given.block + "." + given.port); alias != spec.output_aliases.end()) {
    ref = alias->second;  // a subsystem's exported output: compose the slices
    if (given.sliced) {
      ref.begin = alias->second.begin + given.begin;
      ref.end = given.end < 0 ? alias->second.end : alias->second.begin + given.end;
      ref.sliced = true;
    }
  }
  const int b = find_block(ref.block);
  if (b < 0) throw GraphError(ref.loc, "the graph has no block '" + ref.block + "'");
  const CompiledBlock& cb = blocks[b];
  const int o = index_of_output(cb.decl, ref.port);
  if (o < 0) {
    throw GraphError(ref.loc, "block '" + cb.name + "' (" + cb.type->name + ") has no output '" + ref.port +
                                  "'; its outputs: " + names_of(cb.decl.outputs()));
  }
  const int width = cb.out_width[o];
  const int begin = ref.sliced ? ref.begin : 0;
  const int end = ref.sliced && ref.end >= 0 ? ref.end : width;
  if (begin >= width || end > width) {
    throw GraphError(ref.loc, "element selection '" + ref.str() + "' is outside the port, which has " +
                                  std::to_string(width) + " elements");
  }
  return {cb.out_offset[o] + begin, end - begin};
}

std::unique_ptr<CompiledGraph> compile_graph(const GraphSpec& spec, const Registry& registry) {
  return Compiler(spec, registry).run();
}

}  // namespace trellis
