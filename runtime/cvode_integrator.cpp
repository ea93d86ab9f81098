// CVODE (SUNDIALS 6.4) between major steps: Adams with a fixed-point nonlinear solver for non-stiff plants,
// BDF with a dense Newton solver for stiff ones. CVodeReInit restarts the method where the inputs of the
// continuous part jump, keeping the other settings. No stop time is set: while the inputs stay the same CVODE may
// step past the next major step and interpolate back to it (its steps stay long), and where they change the
// restart discards whatever it computed beyond that time.

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "runtime/integrator.h"

namespace trellis {
namespace {

// CVodeGetReturnFlagName mallocs the name it returns; the caller frees it.
std::string return_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : "flag " + std::to_string(flag);
  std::free(name);
  return text;
}

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(int n, const SolverSettings& settings, Derivative f) : n_(n), f_(f) {
    try {
      set_up(settings);
    } catch (...) {
      release();  // a destructor does not run after a throwing constructor
      throw;
    }
  }

  ~CvodeIntegrator() override { release(); }

  void reset(double t, const double* x) override {
    long steps = 0;
    CVodeGetNumSteps(memory_, &steps);  // CVodeReInit restarts CVODE's own counters
    steps_before_reset_ += steps;
    std::memcpy(N_VGetArrayPointer(y_), x, sizeof(double) * n_);
    check(CVodeReInit(memory_, t, y_), "CVodeReInit");
    t_ = t;
    ++resets_;
  }

  void advance(double t_next, double* x) override {
    double reached = t_;
    const int flag = CVode(memory_, t_next, y_, &reached, CV_NORMAL);
    if (flag < 0) {
      throw std::runtime_error("CVODE failed integrating from t = " + std::to_string(t_) + " s to " +
                               std::to_string(t_next) + " s: " + return_flag_name(flag) +
                               (last_error_[0] ? std::string(" (") + last_error_ + ")" : std::string()));
    }
    t_ = t_next;
    std::memcpy(x, N_VGetArrayPointer(y_), sizeof(double) * n_);
  }

  IntegratorStats stats() const override {
    long steps = 0;
    CVodeGetNumSteps(memory_, &steps);
    return {steps_before_reset_ + steps, evaluations_, resets_};
  }

  const char* name() const override { return "cvode"; }

 private:
  void set_up(const SolverSettings& settings) {
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(n_, context_);
    if (y_ == nullptr) throw std::runtime_error("CVODE: cannot allocate the state vector");
    N_VConst(0.0, y_);
    const bool bdf = settings.method == SolverSettings::Method::Bdf;
    memory_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, context_);
    if (memory_ == nullptr) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(memory_, &CvodeIntegrator::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(memory_, this), "CVodeSetUserData");
    check(CVodeSStolerances(memory_, settings.rtol, settings.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(memory_, 100000), "CVodeSetMaxNumSteps");
    if (settings.max_step > 0) check(CVodeSetMaxStep(memory_, settings.max_step), "CVodeSetMaxStep");
    if (bdf) {
      matrix_ = SUNDenseMatrix(n_, n_, context_);
      linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
      check(CVodeSetLinearSolver(memory_, linear_solver_, matrix_), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(memory_, &CvodeIntegrator::jacobian), "CVodeSetJacFn");
    } else {
      nonlinear_solver_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
      check(CVodeSetNonlinearSolver(memory_, nonlinear_solver_), "CVodeSetNonlinearSolver");
    }
    check(CVodeSetErrHandlerFn(memory_, &CvodeIntegrator::on_error, this), "CVodeSetErrHandlerFn");
  }

  // Frees what set_up made, in reverse order; a handle it never made is still null and skipped.
  void release() noexcept {
    if (memory_ != nullptr) CVodeFree(&memory_);
    if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
    if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    if (y_ != nullptr) N_VDestroy(y_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }

  static int rhs(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    ++self->evaluations_;
    return self->f_.evaluate(self->f_.context, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : -1;
  }

  // A forward-difference Jacobian, column by column, in CVODE's scratch vectors. CVODE's own difference
  // quotient (cvLsDenseDQJac) allocates a vector header on every evaluation; this one allocates nothing.
  static int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector perturbed,
                      N_Vector f_perturbed, N_Vector) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    const int n = self->n_;
    const double* y0 = N_VGetArrayPointer(y);
    const double* f0 = N_VGetArrayPointer(fy);
    double* yp = N_VGetArrayPointer(perturbed);
    double* fp = N_VGetArrayPointer(f_perturbed);
    std::memcpy(yp, y0, sizeof(double) * n);
    const double root_eps = 1.4901161193847656e-08;  // sqrt of double epsilon
    for (int j = 0; j < n; ++j) {
      const double step = root_eps * std::max(std::fabs(y0[j]), 1.0);
      yp[j] = y0[j] + step;
      if (rhs(t, perturbed, f_perturbed, user) != 0) return -1;
      double* column = SUNDenseMatrix_Column(J, j);
      for (int i = 0; i < n; ++i) column[i] = (fp[i] - f0[i]) / step;
      yp[j] = y0[j];
    }
    return 0;
  }

  static void on_error(int, const char*, const char*, char* message, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    std::strncpy(self->last_error_, message, sizeof self->last_error_ - 1);
  }

  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed with flag " + std::to_string(flag));
  }

  int n_;
  Derivative f_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
  double t_ = 0.0;
  std::int64_t resets_ = 0;
  std::int64_t steps_before_reset_ = 0;
  std::int64_t evaluations_ = 0;
  char last_error_[256] = {};
};

}  // namespace

std::unique_ptr<Integrator> make_cvode_integrator(int n, const SolverSettings& settings, Derivative f) {
  return std::make_unique<CvodeIntegrator>(n, settings, f);
}

}  // namespace trellis
