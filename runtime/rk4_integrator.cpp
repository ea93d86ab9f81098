// Classic fixed-step RK4, for comparison with CVODE and for plants where a fixed step is wanted.

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "runtime/integrator.h"

namespace trellis {
namespace {

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(int n, const SolverSettings& settings, Derivative f)
      : n_(n), substeps_(settings.substeps), f_(f), x_(n), k1_(n), k2_(n), k3_(n), k4_(n), trial_(n) {}

  void reset(double t, const double*) override {
    t_ = t;
    ++stats_.resets;
  }

  void advance(double t_next, double* x_out) override {
    // The state is kept in a buffer of our own: evaluating f writes the trial states into the graph's state
    // vector, which may be the very array passed in.
    std::copy(x_out, x_out + n_, x_.begin());
    double* x = x_.data();
    const double h = (t_next - t_) / substeps_;
    for (int s = 0; s < substeps_; ++s) {
      // The last substep lands exactly on t_next, so major-step times never drift.
      const double t = t_ + s * h;
      const double t_end = s + 1 == substeps_ ? t_next : t_ + (s + 1) * h;
      const double step = t_end - t;
      eval(t, x, k1_.data());
      for (int i = 0; i < n_; ++i) trial_[i] = x[i] + 0.5 * step * k1_[i];
      eval(t + 0.5 * step, trial_.data(), k2_.data());
      for (int i = 0; i < n_; ++i) trial_[i] = x[i] + 0.5 * step * k2_[i];
      eval(t + 0.5 * step, trial_.data(), k3_.data());
      for (int i = 0; i < n_; ++i) trial_[i] = x[i] + step * k3_[i];
      eval(t_end, trial_.data(), k4_.data());
      for (int i = 0; i < n_; ++i) x[i] += step / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
      ++stats_.steps;
    }
    std::copy(x_.begin(), x_.end(), x_out);
    t_ = t_next;
  }

  IntegratorStats stats() const override { return stats_; }
  const char* name() const override { return "rk4"; }

 private:
  void eval(double t, const double* x, double* dxdt) {
    ++stats_.derivative_evaluations;
    if (!f_.evaluate(f_.context, t, x, dxdt))
      throw std::runtime_error("RK4: derivative evaluation failed at t = " + std::to_string(t) + " s");
  }

  int n_;
  int substeps_;
  Derivative f_;
  std::vector<double> x_, k1_, k2_, k3_, k4_, trial_;
  double t_ = 0.0;
  IntegratorStats stats_;
};

}  // namespace

std::unique_ptr<Integrator> make_rk4_integrator(int n, const SolverSettings& settings, Derivative f) {
  return std::make_unique<Rk4Integrator>(n, settings, f);
}

}  // namespace trellis
