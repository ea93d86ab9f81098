// ARKODE's ERKStep (SUNDIALS 6.4) between major steps: an adaptive explicit Runge-Kutta method whose embedded
// error estimate keeps each step within rtol and atol, for non-stiff plants. Where the inputs of the continuous
// part jump, ERKStepReset restarts it at the new state and keeps everything else, including the step size
// reached so far (CVodeReInit instead restarts CVODE at order 1 with a new first-step estimate): a reset costs
// one derivative evaluation, so frequent discontinuities stay cheap.
//
// Unlike CVODE, ERKStep stops at each major step (a stop time), so the state handed back is the solution of a
// step, not an interpolation. CVODE interpolates at no cost and to its method's order; ERKStep's Hermite
// interpolant is of lower order, and since a reset keeps the step size, most steps after one would overshoot
// the next major step, where the interpolated state would become the next reset's initial value. Where the
// inputs change every tick or two (every closed loop in graphs/) the stop time costs no more evaluations and
// lands 1.6 to 140 times closer to a tight-tolerance reference; where they stay constant it costs at least one
// step per major step (docs/performance.md, "Choosing a solver", "ERK's settings").

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "runtime/integrator.h"

namespace trellis {
namespace {

// The tables offered are those ERKStep 6.4 runs correctly. It takes any table whose last stage sits at the end
// of the step (c[s-1] = 1) to be first-same-as-last and reuses that stage's derivative as the next step's first
// one; for tables that are not FSAL this is wrong (fixed in SUNDIALS 6.7). That rules out Heun-Euler,
// Sayfy-Aburub, Verner 6(5), Fehlberg 8(7) and the ARK pairs' explicit tables; Bogacki-Shampine and
// Dormand-Prince really are FSAL, and Zonneveld's and Cash-Karp's last stages lie inside the step.
ARKODE_ERKTableID table_id(SolverSettings::Table table) {
  switch (table) {
    case SolverSettings::Table::BogackiShampine: return ARKODE_BOGACKI_SHAMPINE_4_2_3;
    case SolverSettings::Table::Zonneveld: return ARKODE_ZONNEVELD_5_3_4;
    case SolverSettings::Table::CashKarp: return ARKODE_CASH_KARP_6_4_5;
    case SolverSettings::Table::DormandPrince: return ARKODE_DORMAND_PRINCE_7_4_5;
  }
  throw std::logic_error("unknown ERK table");
}

// ERKStepGetReturnFlagName mallocs the name it returns; the caller frees it.
std::string return_flag_name(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : "flag " + std::to_string(flag);
  std::free(name);
  return text;
}

class ErkIntegrator final : public Integrator {
 public:
  ErkIntegrator(int n, const SolverSettings& settings, Derivative f) : n_(n), f_(f) {
    try {
      set_up(settings);
    } catch (...) {
      release();  // a destructor does not run after a throwing constructor
      throw;
    }
  }

  ~ErkIntegrator() override { release(); }

  // ERKStepReset keeps ERKStep's counters, so its step count needs no bookkeeping across resets.
  void reset(double t, const double* x) override {
    std::memcpy(N_VGetArrayPointer(y_), x, sizeof(double) * n_);
    check(ERKStepReset(memory_, t, y_), "ERKStepReset");
    t_ = t;
    ++resets_;
  }

  void advance(double t_next, double* x) override {
    double reached = t_;
    // Reaching the stop time clears it (as ERKStepReset does), so it is set for every interval.
    check(ERKStepSetStopTime(memory_, t_next), "ERKStepSetStopTime");
    const int flag = ERKStepEvolve(memory_, t_next, y_, &reached, ARK_NORMAL);
    if (flag < 0) {
      throw std::runtime_error("ARKODE ERKStep failed integrating from t = " + std::to_string(t_) + " s to " +
                               std::to_string(t_next) + " s: " + return_flag_name(flag) +
                               (last_error_[0] ? std::string(" (") + last_error_ + ")" : std::string()));
    }
    t_ = t_next;
    std::memcpy(x, N_VGetArrayPointer(y_), sizeof(double) * n_);
  }

  IntegratorStats stats() const override {
    long steps = 0;
    ERKStepGetNumSteps(memory_, &steps);
    return {steps, evaluations_, resets_};
  }

  const char* name() const override { return "erk"; }

 private:
  void set_up(const SolverSettings& settings) {
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(n_, context_);
    if (y_ == nullptr) throw std::runtime_error("ARKODE: cannot allocate the state vector");
    N_VConst(0.0, y_);
    memory_ = ERKStepCreate(&ErkIntegrator::rhs, 0.0, y_, context_);
    if (memory_ == nullptr) throw std::runtime_error("ERKStepCreate failed");
    check(ERKStepSetUserData(memory_, this), "ERKStepSetUserData");
    check(ERKStepSetTableNum(memory_, table_id(settings.table)), "ERKStepSetTableNum");
    check(ERKStepSStolerances(memory_, settings.rtol, settings.atol), "ERKStepSStolerances");
    check(ERKStepSetMaxNumSteps(memory_, 100000), "ERKStepSetMaxNumSteps");
    if (settings.max_step > 0) check(ERKStepSetMaxStep(memory_, settings.max_step), "ERKStepSetMaxStep");
    // Output is only ever asked for at the stop time, which the last step reaches to within roundoff (6.4 still
    // interpolates there); a cubic Hermite needs no derivative evaluation, the default quartic of the 5th-order
    // tables one per major step.
    check(ERKStepSetInterpolantDegree(memory_, 3), "ERKStepSetInterpolantDegree");
    check(ERKStepSetErrHandlerFn(memory_, &ErkIntegrator::on_error, this), "ERKStepSetErrHandlerFn");
  }

  // Frees what set_up made, in reverse order; a handle it never made is still null and skipped.
  void release() noexcept {
    if (memory_ != nullptr) ERKStepFree(&memory_);
    if (y_ != nullptr) N_VDestroy(y_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }

  static int rhs(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<ErkIntegrator*>(user);
    ++self->evaluations_;
    return self->f_.evaluate(self->f_.context, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : -1;
  }

  static void on_error(int, const char*, const char*, char* message, void* user) {
    auto* self = static_cast<ErkIntegrator*>(user);
    std::strncpy(self->last_error_, message, sizeof self->last_error_ - 1);
  }

  static void check(int flag, const char* what) {
    if (flag < 0)
      throw std::runtime_error(std::string("ARKODE: ") + what + " failed with flag " + std::to_string(flag));
  }

  int n_;
  Derivative f_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* memory_ = nullptr;
  double t_ = 0.0;
  std::int64_t resets_ = 0;
  std::int64_t evaluations_ = 0;
  char last_error_[256] = {};
};

}  // namespace

std::unique_ptr<Integrator> make_erk_integrator(int n, const SolverSettings& settings, Derivative f) {
  return std::make_unique<ErkIntegrator>(n, settings, f);
}

}  // namespace trellis
