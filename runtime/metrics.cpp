#include "runtime/metrics.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "runtime/output_file.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return std::string(text, end);
}

}  // namespace

void MetricsReport::set(const std::string& name, Value value) {
  for (auto& [n, v] : entries_) {
    if (n == name) {
      v = std::move(value);
      return;
    }
  }
  entries_.emplace_back(name, std::move(value));
}

const MetricsReport::Value* MetricsReport::find(const std::string& name) const {
  for (const auto& [n, v] : entries_)
    if (n == name) return &v;
  return nullptr;
}

std::string MetricsReport::to_json() const {
  std::string out = "{\n";
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& [name, value] = entries_[i];
    out += "  " + json_quoted(name) + ": ";
    if (const auto* d = std::get_if<double>(&value)) out += json_number(*d);
    else if (const auto* n = std::get_if<std::int64_t>(&value)) out += std::to_string(*n);
    else out += json_quoted(std::get<std::string>(value));
    out += i + 1 < entries_.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

void MetricsReport::write_json(const std::string& path) const { write_file_atomically(path, to_json()); }

SignalMetrics::SignalMetrics(const CompiledGraph& graph) : graph_(graph), accumulators_(graph.metrics.size()) {}

// Whether the `while:` gate lets the sample at t count: the gate is open when its elements equal the values (are
// non-zero without values), and the sample counts once it has been open `gate_after` seconds without a break.
bool SignalMetrics::gate_counts(const CompiledMetric& m, double t, Accumulator& a) const {
  bool open = true;
  for (int j = 0; j < m.gate_width && open; ++j) {
    const double g = graph_.signals[m.gate_offset + j];
    open = m.gate_equals.empty() ? g != 0.0 : g == m.gate_equals[j];
  }
  if (!open) {
    a.gate_open = false;
    return false;
  }
  if (!a.gate_open) a.gate_open = true, a.gate_opened_at = t;
  return t - a.gate_opened_at >= m.gate_after;
}

void SignalMetrics::on_step(std::int64_t, double t) {
  for (std::size_t i = 0; i < graph_.metrics.size(); ++i) {
    const CompiledMetric& m = graph_.metrics[i];
    if (t < m.from_time || t > m.until_time) continue;
    Accumulator& a = accumulators_[i];
    if (m.gate_width > 0 && !gate_counts(m, t, a)) continue;
    const double v = graph_.signals[m.offset];
    if (a.samples == 0) {
      a.min = a.max = v;
    } else {
      a.min = std::fmin(a.min, v);
      a.max = std::fmax(a.max, v);
    }
    a.max_abs = std::fmax(a.max_abs, std::fabs(v));
    a.sum += v;
    a.sum_squares += v * v;
    a.last = v;
    const bool nonzero = v != 0.0;
    if (nonzero) a.nonzero_ticks += 1;
    if (nonzero && !a.previous_nonzero && a.samples > 0) ++a.rising;
    a.previous_nonzero = nonzero;
    ++a.samples;
  }
}

void SignalMetrics::report(MetricsReport& into) const {
  const double dt = graph_.base_period.to_double();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < graph_.metrics.size(); ++i) {
    const CompiledMetric& m = graph_.metrics[i];
    const Accumulator& a = accumulators_[i];
    const double n = static_cast<double>(a.samples);
    switch (m.reduce) {
      case Reduce::Min: into.set(m.name, a.samples ? a.min : nan); break;
      case Reduce::Max: into.set(m.name, a.samples ? a.max : nan); break;
      case Reduce::MaxAbs: into.set(m.name, a.samples ? a.max_abs : nan); break;
      case Reduce::Mean: into.set(m.name, a.samples ? a.sum / n : nan); break;
      case Reduce::Rms: into.set(m.name, a.samples ? std::sqrt(a.sum_squares / n) : nan); break;
      case Reduce::Last: into.set(m.name, a.samples ? a.last : nan); break;
      case Reduce::Integral: into.set(m.name, a.sum * dt); break;
      case Reduce::TimeNonzero: into.set(m.name, a.nonzero_ticks * dt); break;
      case Reduce::CountRising: into.set(m.name, a.rising); break;
    }
  }
}

}  // namespace trellis
