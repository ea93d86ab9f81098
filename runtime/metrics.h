#pragma once
// Run metrics: the graph's declared reductions of signals (computed online, every major step, weighted by the
// base period), block-level figures (solver statistics), and the run's own timing. Written as metrics.json.
//
// Reductions over the samples of one element between `from` and `until`:
//   min, max, max_abs, mean, rms, last; integral (sum of value * base period); time_nonzero (seconds with
//   value != 0); count_rising (transitions from 0 to non-zero).
// With a `while:` gate only the samples where the gate signal equals its values (is non-zero) count, from `after`
// seconds after the gate opened (for instance the command while an intent is active, after a settling time).

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {

// An ordered set of named values; later values of the same name replace earlier ones.
class MetricsReport {
 public:
  using Value = std::variant<double, std::int64_t, std::string>;
  void set(const std::string& name, Value value);
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
  const Value* find(const std::string& name) const;
  std::string to_json() const;  // one object, numbers that read back exactly, NaN and infinity as null
  void write_json(const std::string& path) const;  // through PATH.partial; throws OutputError

 private:
  std::vector<std::pair<std::string, Value>> entries_;
};

class SignalMetrics final : public StepObserver {
 public:
  explicit SignalMetrics(const CompiledGraph& graph);
  void on_step(std::int64_t k, double t) override;
  void report(MetricsReport& into) const;

 private:
  struct Accumulator {
    double min = 0, max = 0, max_abs = 0, sum = 0, sum_squares = 0, last = 0, nonzero_ticks = 0;
    std::int64_t samples = 0, rising = 0;
    bool previous_nonzero = false;
    bool gate_open = false;
    double gate_opened_at = 0;
  };
  bool gate_counts(const CompiledMetric& m, double t, Accumulator& a) const;
  const CompiledGraph& graph_;
  std::vector<Accumulator> accumulators_;
};

}  // namespace trellis
