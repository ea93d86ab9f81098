#include "blocks/controller/nmpc/params.h"

#include <cmath>
#include <sstream>

namespace trellis::nmpc {
namespace {

class Checker {
 public:
  void integer(const char* name, int value, int lo, int hi) {
    if (value < lo || value > hi) {
      out_ << name << " = " << value << ": expected an integer in [" << lo << ", " << hi << "]\n";
    }
  }
  // lo_open: value must be > lo (else >= lo). hi may be +inf (allowed only if allow_inf).
  void real(const char* name, double value, double lo, bool lo_open, double hi, bool allow_inf, const char* range) {
    bool ok = !std::isnan(value);
    if (ok && std::isinf(value)) ok = allow_inf && value > 0;
    if (ok && std::isfinite(value)) ok = (lo_open ? value > lo : value >= lo) && value <= hi;
    if (!ok) out_ << name << " = " << value << ": expected " << range << "\n";
  }
  void fail(const std::string& message) { out_ << message << "\n"; }
  std::string str() const {
    std::string s = out_.str();
    if (!s.empty()) s.pop_back();
    return s;
  }

 private:
  std::ostringstream out_;
};

constexpr double kHuge = 1e300;

}  // namespace

std::string Params::validate() const {
  Checker c;
  c.integer("horizon", horizon, 1, kMaxHorizon);
  c.real("sample_time", sample_time, 0.0, true, 60.0, false, "a finite value in (0, 60] s");
  c.integer("substeps", substeps, 1, kMaxSubsteps);
  c.real("w_x", w_x, 0.0, false, kHuge, false, "a finite value >= 0");
  c.real("w_y", w_y, 0.0, false, kHuge, false, "a finite value >= 0");
  c.real("w_psi", w_psi, 0.0, false, kHuge, false, "a finite value >= 0");
  c.real("w_u", w_u, 0.0, false, kHuge, false, "a finite value >= 0");
  c.real("w_r", w_r, 0.0, false, kHuge, false, "a finite value >= 0");
  c.real("w_s", w_s, 0.0, false, kHuge, false, "a finite value >= 0");
  if (std::isfinite(w_u) && std::isfinite(w_r) && std::isfinite(w_s) && w_s <= 0.0 && (w_u <= 0.0 || w_r <= 0.0)) {
    c.fail("w_u, w_r, w_s = " + std::to_string(w_u) + ", " + std::to_string(w_r) + ", " + std::to_string(w_s) +
           ": expected w_s > 0, or both w_u > 0 and w_r > 0 (the QP Hessian must be positive definite)");
  }
  c.real("u_max", u_max, 0.0, true, kHuge, false, "a finite value > 0 m/s");
  c.real("r_max", r_max, 0.0, true, kHuge, false, "a finite value > 0 rad/s");
  c.real("r_safe", r_safe, 0.0, false, kHuge, false, "a finite value >= 0 m");
  c.integer("max_obstacles", max_obstacles, 0, kMaxObstacles);
  c.real("obstacle_penalty", obstacle_penalty, 0.0, true, kHuge, false, "a finite value > 0");
  if (mode != Mode::kSqp && mode != Mode::kRti) c.fail("mode: expected sqp or rti");
  if (call_period != 0.0) {
    const double span = horizon * sample_time;
    c.real("call_period", call_period, 0.0, true, std::isfinite(span) ? span : 0.0, false,
           "0 (= sample_time) or a value in (0, horizon * sample_time] s");
  }
  c.integer("max_sqp_iterations", max_sqp_iterations, 0, 1000);
  c.integer("max_qp_iterations", max_qp_iterations, 1, 1000);
  c.real("time_budget", time_budget, 0.0, false, kHuge, true, "a value >= 0 s (inf for no budget)");
  c.real("step_tolerance", step_tolerance, 0.0, true, kHuge, false, "a finite value > 0");
  c.real("qp_tolerance", qp_tolerance, 1e-14, false, 1e-2, false, "a value in [1e-14, 1e-2]");
  c.real("armijo", armijo, 0.0, true, 0.5, false, "a value in (0, 0.5)");
  if (armijo == 0.5) c.fail("armijo = 0.5: expected a value in (0, 0.5)");
  c.real("min_step", min_step, 0.0, true, 1.0, false, "a value in (0, 1]");
  c.real("fallback_clearance_tolerance", fallback_clearance_tolerance, 0.0, false, kHuge, false,
         "a finite value >= 0 m");
  return c.str();
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kSqp: return "sqp";
    case Mode::kRti: return "rti";
  }
  return "?";
}

}  // namespace trellis::nmpc
