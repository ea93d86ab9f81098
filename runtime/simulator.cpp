#include "runtime/simulator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

namespace trellis {
namespace {

constexpr int kContinuous = -1;
constexpr int kConstant = -2;

std::string listed(const double* v, int n) {
  std::string text = "[";
  for (int i = 0; i < n; ++i) {
    char number[32];
    const auto end = std::to_chars(number, number + sizeof number, v[i]).ptr;
    text += (i > 0 ? ", " : "") + std::string(number, end);
  }
  return text + "]";
}

// Whether an element of graph.signals is read: by a block's input, the log (and so the plots, which are drawn
// from it) or a metric. Unused outputs may hold anything.
std::vector<char> used_signal_elements(const CompiledGraph& g) {
  std::vector<char> used(g.signals.size(), 0);
  auto mark = [&](int offset, int width) { std::fill_n(used.begin() + offset, width, 1); };
  for (const CompiledBlock& b : g.blocks)
    for (std::size_t i = 0; i < b.in_offset.size(); ++i)
      if (b.in_writer[i] >= 0) mark(b.in_offset[i], b.in_width[i]);
  for (const LoggedColumn& c : g.log_columns) mark(c.offset, 1);
  for (const CompiledMetric& m : g.metrics) mark(m.offset, 1);
  return used;
}

}  // namespace

Simulator::Simulator(CompiledGraph& graph) : graph_(graph) {
  using Kind = SampleTime::Kind;
  for (int b : graph_.order) {
    const CompiledBlock& cb = graph_.blocks[b];
    ordered_.push_back(cb.block.get());
    ordered_rate_.push_back(cb.sample_time.kind == Kind::Continuous ? kContinuous
                            : cb.sample_time.kind == Kind::Constant ? kConstant
                                                                    : cb.rate);
  }
  hit_.assign(graph_.rates.size(), 0);

  const std::vector<char> used = used_signal_elements(graph_);
  for (int b : graph_.order) {
    const CompiledBlock& cb = graph_.blocks[b];
    for (std::size_t p = 0; p < cb.out_offset.size(); ++p) {
      const OutputDecl& d = cb.decl.outputs()[p];
      if (d.may_be_infinite && d.may_be_nan) continue;
      const int begin = cb.out_offset[p], end = begin + cb.out_width[p];
      for (int i = begin; i < end;) {
        if (!used[i]) {
          ++i;
          continue;
        }
        int j = i;
        while (j < end && used[j]) ++j;
        finite_checks_.push_back({b, static_cast<int>(p), i, j - i, d.may_be_infinite, d.may_be_nan});
        i = j;
      }
    }
  }

  // The continuous part the integrator must re-evaluate: blocks with states, and every continuous block that
  // feeds them through direct-feedthrough paths (a state block reads all of its inputs in derivatives()).
  std::set<int> chain;
  std::vector<int> work;
  for (std::size_t b = 0; b < graph_.blocks.size(); ++b) {
    if (graph_.blocks[b].nxc > 0) {
      chain.insert(static_cast<int>(b));
      work.push_back(static_cast<int>(b));
    }
  }
  while (!work.empty()) {
    const int b = work.back();
    work.pop_back();
    const CompiledBlock& cb = graph_.blocks[b];
    for (std::size_t i = 0; i < cb.in_writer.size(); ++i) {
      const int w = cb.in_writer[i];
      if (w < 0 || chain.count(w)) continue;
      const bool read_in_minor_steps = cb.nxc > 0 || cb.decl.inputs()[i].feedthrough == Feedthrough::Direct;
      if (read_in_minor_steps && graph_.blocks[w].sample_time.kind == Kind::Continuous) {
        chain.insert(w);
        work.push_back(w);
      }
    }
  }
  for (int b : graph_.order) {
    if (!chain.count(b)) continue;
    const CompiledBlock& cb = graph_.blocks[b];
    minor_chain_.push_back(cb.block.get());
    if (cb.nxc > 0) state_blocks_.push_back(cb.block.get());
    for (std::size_t i = 0; i < cb.in_writer.size(); ++i) {
      const int w = cb.in_writer[i];
      if (w >= 0 && !chain.count(w)) boundary_.emplace_back(cb.in_offset[i], cb.in_width[i]);
    }
  }
  std::size_t boundary_size = 0;
  for (const auto& [offset, width] : boundary_) boundary_size += width;
  boundary_values_.assign(boundary_size, 0.0);

  first_non_finite_derivative_.assign(graph_.dxc.size(), 0.0);
  if (!graph_.xc.empty()) {
    const Derivative f{this, &Simulator::evaluate_derivative};
    const int n = static_cast<int>(graph_.xc.size());
    switch (graph_.solver.type) {
      case SolverSettings::Type::Cvode: integrator_ = make_cvode_integrator(n, graph_.solver, f); break;
      case SolverSettings::Type::Erk: integrator_ = make_erk_integrator(n, graph_.solver, f); break;
      case SolverSettings::Type::Rk4: integrator_ = make_rk4_integrator(n, graph_.solver, f); break;
    }
  }
}

Simulator::~Simulator() = default;

void Simulator::initialize() {
  if (initialized_) throw std::logic_error("Simulator::initialize called twice");
  for (Block* b : ordered_) b->initialize();
  const Tick tick{0.0, 0, true};
  for (std::size_t i = 0; i < ordered_.size(); ++i)
    if (ordered_rate_[i] == kConstant) ordered_[i]->output(tick);
  k_ = 0;
  initialized_ = true;
}

bool Simulator::step() {
  if (!initialized_) throw std::logic_error("Simulator::step before initialize");
  if (k_ > graph_.final_tick) return false;
  const double t = graph_.time_of(k_);
  const Tick tick{t, k_, true};
  for (std::size_t r = 0; r < graph_.rates.size(); ++r) {
    const Rate& rate = graph_.rates[r];
    hit_[r] = k_ >= rate.offset_ticks && (k_ - rate.offset_ticks) % rate.period_ticks == 0;
  }
  auto active = [&](std::size_t i) {
    const int rate = ordered_rate_[i];
    return rate == kContinuous || (rate >= 0 && hit_[rate]);
  };

  for (std::size_t i = 0; i < ordered_.size(); ++i)
    if (active(i)) ordered_[i]->output(tick);
  check_outputs_are_finite(t);
  for (StepObserver* o : observers_) o->on_step(k_, t);
  if (k_ == graph_.final_tick) {
    ++k_;
    return false;
  }
  for (std::size_t i = 0; i < ordered_.size(); ++i)
    if (active(i)) ordered_[i]->update(tick);

  if (integrator_) {
    if (inputs_of_continuous_part_changed()) integrator_->reset(t, graph_.xc.data());
    minor_k_ = k_;
    non_finite_derivative_seen_ = false;
    try {
      integrator_->advance(graph_.time_of(k_ + 1), graph_.xc.data());
    } catch (const std::exception& e) {
      // A block that threw inside a solver evaluation is the real cause; report it rather than the solver.
      if (derivative_failure_) std::rethrow_exception(derivative_failure_);
      // So is a non-finite input, state or derivative, which no step size can integrate; name it for the user.
      const std::string culprit = non_finite_continuous_values();
      if (culprit.empty()) throw;
      throw std::runtime_error(culprit + " (" + e.what() + ")");
    }
  }
  ++k_;
  return true;
}

bool Simulator::inputs_of_continuous_part_changed() {
  bool changed = !boundary_known_;
  std::size_t at = 0;
  for (const auto& [offset, width] : boundary_) {
    const double* now = graph_.signals.data() + offset;
    if (std::memcmp(now, boundary_values_.data() + at, sizeof(double) * width) != 0) {
      changed = true;
      std::memcpy(boundary_values_.data() + at, now, sizeof(double) * width);
    }
    at += width;
  }
  boundary_known_ = true;
  return changed;
}

// One pass over the used outputs; a branch-free test per element (|v| <= max is false for NaN and +-inf), so
// that the loop vectorises. Allocates nothing unless it fails.
void Simulator::check_outputs_are_finite(double t) const {
  const double* signals = graph_.signals.data();
  constexpr double kMax = std::numeric_limits<double>::max();
  for (std::size_t c = 0; c < finite_checks_.size(); ++c) {
    const FiniteCheck& check = finite_checks_[c];
    const double* v = signals + check.offset;
    bool bad = false;
    if (check.infinity_allowed) {
      for (int i = 0; i < check.width; ++i) bad |= v[i] != v[i];
    } else if (check.nan_allowed) {
      for (int i = 0; i < check.width; ++i) bad |= std::fabs(v[i]) > kMax;
    } else {
      for (int i = 0; i < check.width; ++i) bad |= !(std::fabs(v[i]) <= kMax);
    }
    if (bad) report_non_finite(c, t);
  }
}

void Simulator::report_non_finite(std::size_t c, double t) const {
  const FiniteCheck& check = finite_checks_[c];
  const CompiledBlock& b = graph_.blocks[static_cast<std::size_t>(check.block)];
  const int port_offset = b.out_offset[static_cast<std::size_t>(check.port)];
  const int port_width = b.out_width[static_cast<std::size_t>(check.port)];
  char time[32];
  const auto end = std::to_chars(time, time + sizeof time, t).ptr;
  throw NonFiniteSignal("block '" + b.name + "' output '" + b.decl.outputs()[check.port].name + "' = " +
                        listed(graph_.signals.data() + port_offset, port_width) + " is not finite at t = " +
                        std::string(time, end) + " s");
}

// The first continuous block whose input or state is NaN or infinite, as "input 'robot.u' = [inf, 1] is not
// finite", else the first whose derivative was in this interval; empty when all were finite. Called on a solver
// failure only.
std::string Simulator::non_finite_continuous_values() const {
  auto finite = [](const double* v, int n) { return std::all_of(v, v + n, [](double x) { return std::isfinite(x); }); };
  for (const CompiledBlock& b : graph_.blocks) {
    if (b.sample_time.kind != SampleTime::Kind::Continuous) continue;
    for (std::size_t i = 0; i < b.in_width.size(); ++i) {
      if (b.in_writer[i] < 0) continue;
      const double* v = graph_.signals.data() + b.in_offset[i];
      if (!finite(v, b.in_width[i]))
        return "input '" + b.name + "." + b.decl.inputs()[i].name + "' = " + listed(v, b.in_width[i]) +
               " is not finite";
    }
    if (b.nxc > 0 && !finite(graph_.xc.data() + b.xc_offset, b.nxc))
      return "the continuous state of '" + b.name + "' = " + listed(graph_.xc.data() + b.xc_offset, b.nxc) +
             " is not finite";
  }
  if (!non_finite_derivative_seen_) return {};
  for (const CompiledBlock& b : graph_.blocks) {
    const double* derivative = first_non_finite_derivative_.data() + b.xc_offset;
    if (b.nxc > 0 && !finite(derivative, b.nxc)) {
      char time[32];
      const auto end = std::to_chars(time, time + sizeof time, first_non_finite_derivative_t_).ptr;
      return "the derivative of the continuous state of '" + b.name + "' = " + listed(derivative, b.nxc) +
             " is not finite at t = " + std::string(time, end) + " s";
    }
  }
  return {};
}

bool Simulator::evaluate_derivative(void* self_ptr, double t, const double* x, double* dxdt) {
  auto* self = static_cast<Simulator*>(self_ptr);
  CompiledGraph& g = self->graph_;
  try {
    std::memcpy(g.xc.data(), x, sizeof(double) * g.xc.size());
    const Tick tick{t, self->minor_k_, false};
    for (Block* b : self->minor_chain_) b->output(tick);
    for (Block* b : self->state_blocks_) b->derivatives(tick);
    std::memcpy(dxdt, g.dxc.data(), sizeof(double) * g.dxc.size());
    if (!self->non_finite_derivative_seen_) {
      constexpr double kMax = std::numeric_limits<double>::max();
      bool bad = false;
      for (const double v : g.dxc) bad |= !(std::fabs(v) <= kMax);  // branch-free, as in check_outputs_are_finite
      if (bad) {
        self->non_finite_derivative_seen_ = true;
        self->first_non_finite_derivative_t_ = t;
        std::copy(g.dxc.begin(), g.dxc.end(), self->first_non_finite_derivative_.begin());
      }
    }
    return true;
  } catch (...) {
    self->derivative_failure_ = std::current_exception();
    return false;
  }
}

void Simulator::terminate() {
  if (terminated_) return;
  terminated_ = true;
  for (Block* b : ordered_) b->terminate();
}

IntegratorStats Simulator::integrator_stats() const { return integrator_ ? integrator_->stats() : IntegratorStats{}; }
const char* Simulator::integrator_name() const { return integrator_ ? integrator_->name() : "none"; }

}  // namespace trellis
