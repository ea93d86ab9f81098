#pragma once
// The scheduler. One major step at tick k (time t_k = k * base_period, exact):
//   1. outputs of every block with a sample hit at k, in feedthrough order (continuous blocks hit always);
//   2. the outputs that are used (logged, measured, plotted or read by a block) are checked: the first NaN or
//      infinity that its port does not declare as a value (OutputDecl::may_be_infinite, may_be_nan) throws a
//      NonFiniteSignal naming the block and port, before any observer sees it;
//   3. observers (log, metrics) see the signals of t_k;
//   4. discrete updates of the blocks that hit;
//   5. the continuous states are integrated to t_{k+1}; the integrator is reset first if any input of the
//      continuous part changed (a discrete output jumped), so it never integrates across a discontinuity.
// Discrete outputs are held between hits (zero-order hold) simply because nothing rewrites them.
// The clock is not here: a simulation calls step() back to back, the real-time executor at wall-clock deadlines.

#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/integrator.h"

namespace trellis {

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // Called after the outputs of tick k; must not allocate.
  virtual void on_step(std::int64_t k, double t) = 0;
};

// A block output a NaN or infinity it does not declare (step 2 above).
class NonFiniteSignal : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulator {
 public:
  explicit Simulator(CompiledGraph& graph);
  ~Simulator();

  // Initial states and constant outputs; must be called once before step().
  void initialize();
  // One major step; returns false once the final tick has been computed.
  bool step();
  // Calls every block's terminate() (once).
  void terminate();

  void add_observer(StepObserver* observer) { observers_.push_back(observer); }

  std::int64_t next_tick() const { return k_; }
  double time() const { return graph_.time_of(k_); }
  const CompiledGraph& graph() const { return graph_; }
  IntegratorStats integrator_stats() const;
  const char* integrator_name() const;

 private:
  static bool evaluate_derivative(void* self, double t, const double* x, double* dxdt);
  bool inputs_of_continuous_part_changed();
  std::string non_finite_continuous_values() const;
  void check_outputs_are_finite(double t) const;
  [[noreturn]] void report_non_finite(std::size_t check, double t) const;

  // A run of used output elements of one port, checked every major step.
  struct FiniteCheck {
    int block = 0, port = 0;
    int offset = 0, width = 0;  // into graph.signals
    bool infinity_allowed = false, nan_allowed = false;
  };

  CompiledGraph& graph_;
  std::vector<Block*> ordered_;          // blocks in execution order
  std::vector<int> ordered_rate_;        // their rate: >= 0 periodic, -1 continuous, -2 constant
  std::vector<Block*> minor_chain_;      // continuous blocks evaluated by the integrator, in order
  std::vector<Block*> state_blocks_;     // blocks with continuous states
  std::vector<std::pair<int, int>> boundary_;  // (offset, width) of signals entering the continuous part
  std::vector<double> boundary_values_;
  std::vector<char> hit_;                // per rate, for the current tick
  std::vector<FiniteCheck> finite_checks_;  // in execution order, so the first failure is the cause
  std::vector<StepObserver*> observers_;
  std::unique_ptr<Integrator> integrator_;
  std::int64_t k_ = 0;
  std::int64_t minor_k_ = 0;
  bool initialized_ = false;
  bool terminated_ = false;
  bool boundary_known_ = false;
  std::exception_ptr derivative_failure_;
  // The derivatives at the first evaluation of the current interval that gave a NaN or infinity, and its time;
  // named when the solver then fails (a solver may also recover by shrinking its step, and then nothing is said).
  std::vector<double> first_non_finite_derivative_;
  double first_non_finite_derivative_t_ = 0.0;
  bool non_finite_derivative_seen_ = false;
};

}  // namespace trellis
