#pragma once
// Integrates the graph's continuous states between two major steps. The scheduler resets it wherever the
// inputs of the continuous part jump (a discrete output changed), so that no method integrates across a
// discontinuity.

#include <cstdint>
#include <memory>

#include "runtime/compiled_graph.h"

namespace trellis {

// dx/dt = f(t, x): evaluated by the scheduler through the continuous blocks.
struct Derivative {
  void* context = nullptr;
  // Returns false when the evaluation failed (a block threw); the integrator then reports an error.
  bool (*evaluate)(void* context, double t, const double* x, double* dxdt) = nullptr;
};

struct IntegratorStats {
  std::int64_t steps = 0;
  std::int64_t derivative_evaluations = 0;
  std::int64_t resets = 0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts (or restarts, after a discontinuity) at time t with state x.
  virtual void reset(double t, const double* x) = 0;
  // Integrates from the current time to t_next; x holds the state at t_next afterwards. Throws on failure.
  virtual void advance(double t_next, double* x) = 0;
  virtual IntegratorStats stats() const = 0;
  virtual const char* name() const = 0;
};

// CVODE (Adams or BDF, settings.method) with rtol, atol and max_step.
std::unique_ptr<Integrator> make_cvode_integrator(int n, const SolverSettings& settings, Derivative f);
// ARKODE's explicit Runge-Kutta stepper ERKStep (Butcher table settings.table) with rtol, atol and max_step.
std::unique_ptr<Integrator> make_erk_integrator(int n, const SolverSettings& settings, Derivative f);
// Classic fourth-order Runge-Kutta with `substeps` fixed steps per major step.
std::unique_ptr<Integrator> make_rk4_integrator(int n, const SolverSettings& settings, Derivative f);

}  // namespace trellis
