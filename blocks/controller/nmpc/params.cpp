#include "blocks/controller/nmpc/params.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <variant>

namespace trellis::nmpc {
namespace {

// One declared field: the member it fills, its name in validate()'s messages (the member's), and its declaration.
struct Field {
  const char* member_name;
  std::variant<int Params::*, double Params::*> member;
  ParamSpec spec;
  bool infinity_allowed = false;  // time_budget: +inf means no budget (a graph cannot write it, a caller can)
};

const std::vector<Field>& fields() {
  const Params d;  // Table II and the solver defaults (docs/nmpc.md)
  const Interval nonneg = Interval::at_least(0.0);
  static const std::vector<Field> table = {
      {"horizon", &Params::horizon,
       param::integer("horizon", d.horizon, "N, prediction intervals").in(Interval::closed(1, kMaxHorizon))},
      {"sample_time", &Params::sample_time,
       param::real("stage_period", d.sample_time, "s",
                   "T_s of (44): the interval of the prediction grid (Params::sample_time; the call rate is the "
                   "block's sample time)")
           .in(Interval{0.0, 60.0, true, false})},
      {"substeps", &Params::substeps,
       param::integer("substeps", d.substeps, "N_sub, RK4 steps per interval").in(Interval::closed(1, kMaxSubsteps))},
      {"w_x", &Params::w_x, param::real("w_x", d.w_x, "1/m^2", "x tracking weight (Table II)").in(nonneg)},
      {"w_y", &Params::w_y, param::real("w_y", d.w_y, "1/m^2", "y tracking weight (Table II)").in(nonneg)},
      {"w_psi", &Params::w_psi,
       param::real("w_psi", d.w_psi, "1/rad^2", "heading tracking weight, on the chord 2 sin(e/2) (Table II)")
           .in(nonneg)},
      {"w_u", &Params::w_u, param::real("w_u", d.w_u, "s^2/m^2", "surge-speed tracking weight (Table II)").in(nonneg)},
      {"w_r", &Params::w_r, param::real("w_r", d.w_r, "s^2/rad^2", "yaw-rate tracking weight (Table II)").in(nonneg)},
      {"w_s", &Params::w_s,
       param::real("w_s", d.w_s, "", "input smoothing weight ||u_k - u_{k-1}||^2 (Table II)").in(nonneg)},
      {"u_max", &Params::u_max, param::real("u_max", d.u_max, "m/s", "|u| bound (Table II)").in(Interval::above(0.0))},
      {"r_max", &Params::r_max,
       param::real("r_max", d.r_max, "rad/s", "|r| bound (Table II)").in(Interval::above(0.0))},
      {"max_du", &Params::max_du,
       param::real("max_du", d.max_du, "m/s^2",
                   "the base's surge acceleration limit: |u_k - u_{k-1}| <= max_du T_s, soft (0: none, the printed "
                   "(44); the Husky's base: 3)")
           .in(nonneg)},
      {"max_dr", &Params::max_dr,
       param::real("max_dr", d.max_dr, "rad/s^2",
                   "the base's yaw acceleration limit: |r_k - r_{k-1}| <= max_dr T_s, soft (0: none; the Husky's "
                   "base: 6)")
           .in(nonneg)},
      {"r_safe", &Params::r_safe,
       param::real("r_safe", d.r_safe, "m",
                   "safe radius of (46) for every obstacle (Table II); the slots' own r_safe only says present")
           .in(nonneg)},
      {"max_obstacles", &Params::max_obstacles,
       param::integer("max_obstacles", d.max_obstacles, "obstacles constrained per call (the nearest present ones)")
           .in(Interval::closed(0, kMaxObstacles))},
      {"obstacle_penalty", &Params::obstacle_penalty,
       param::real("obstacle_penalty", d.obstacle_penalty, "1/m^2",
                   "exact L1 penalty on the violation of (46) (soft constraint)")
           .in(Interval::above(0.0))},
      {"max_sqp_iterations", &Params::max_sqp_iterations,
       param::integer("max_sqp_iterations", d.max_sqp_iterations, "QPs per call (0: none, the call falls back)")
           .in(Interval::closed(0, 1000))},
      {"max_qp_iterations", &Params::max_qp_iterations,
       param::integer("max_qp_iterations", d.max_qp_iterations, "interior-point iterations per QP")
           .in(Interval::closed(1, 1000))},
      {"time_budget", &Params::time_budget,
       param::real("time_budget", d.time_budget, "s",
                   "wall-clock cap per call (steady_clock), when enforced: a timed-out call applies its last "
                   "acceptable iterate or falls back. Calls over it are counted either way")
           .in(nonneg),
       true},
      {"step_tolerance", &Params::step_tolerance,
       param::real("step_tolerance", d.step_tolerance, "", "SQP converged when ||d||_inf <= this (m/s, rad/s)")
           .in(Interval::above(0.0))},
      {"qp_tolerance", &Params::qp_tolerance,
       param::real("qp_tolerance", d.qp_tolerance, "", "interior-point tolerance").in(Interval::closed(1e-14, 1e-2))},
      {"armijo", &Params::armijo,
       param::real("armijo", d.armijo, "", "line-search sufficient-decrease constant").in(Interval{0.0, 0.5, true, true})},
      {"min_step", &Params::min_step,
       param::real("min_step", d.min_step, "", "smallest line-search step").in(Interval{0.0, 1.0, true, false})},
      {"fallback_clearance_tolerance", &Params::fallback_clearance_tolerance,
       param::real("fallback_clearance_tolerance", d.fallback_clearance_tolerance, "m",
                   "a non-converged or shifted plan is acceptable if no predicted clearance is short by more")
           .in(nonneg)},
  };
  return table;
}

double value_of(const Field& f, const Params& p) {
  return std::visit([&](auto member) { return static_cast<double>(p.*member); }, f.member);
}

}  // namespace

const std::vector<ParamSpec>& param_specs() {
  static const std::vector<ParamSpec> specs = [] {
    std::vector<ParamSpec> s;
    for (const Field& f : fields()) s.push_back(f.spec);
    s.push_back(param::choice("mode", to_string(Params{}.mode), {"sqp", "rti"},
                              "sqp: SQP to convergence (or the caps); rti: one QP step per call"));
    s.push_back(param::choice("hessian", to_string(Params{}.hessian), {"exact", "gauss_newton"},
                              "the QP's Hessian: exact (the Lagrangian's residual curvature included, convexified "
                              "towards Gauss-Newton where it is not positive definite) or gauss_newton"));
    return s;
  }();
  return specs;
}

void read_params(const trellis::Params& values, Params& out) {
  for (const Field& f : fields()) {
    if (const auto* m = std::get_if<int Params::*>(&f.member)) {
      out.*(*m) = static_cast<int>(values.integer(f.spec.name));
    } else {
      out.*std::get<double Params::*>(f.member) = values.real(f.spec.name);
    }
  }
  out.mode = values.text("mode") == "rti" ? Mode::kRti : Mode::kSqp;
  out.hessian = values.text("hessian") == "gauss_newton" ? HessianKind::kGaussNewton : HessianKind::kExact;
}

std::string Params::validate() const {
  std::ostringstream out;
  for (const Field& f : fields()) {
    const double v = value_of(f, *this);
    const bool ok = f.spec.admits(v) || (f.infinity_allowed && v == INFINITY);
    if (!ok) out << f.member_name << " = " << v << ": expected " << f.spec.describe_expected() << "\n";
  }
  std::string errors = out.str() + cross_field_errors();
  if (!errors.empty() && errors.back() == '\n') errors.pop_back();
  return errors;
}

std::string Params::cross_field_errors() const {
  std::ostringstream out;
  if (std::isfinite(w_u) && std::isfinite(w_r) && std::isfinite(w_s) && w_s <= 0.0 && (w_u <= 0.0 || w_r <= 0.0)) {
    out << "w_u, w_r, w_s = " << w_u << ", " << w_r << ", " << w_s
        << ": expected w_s > 0, or both w_u > 0 and w_r > 0 (the QP Hessian must be positive definite)\n";
  }
  if (mode != Mode::kSqp && mode != Mode::kRti) out << "mode: expected sqp or rti\n";
  if (hessian != HessianKind::kExact && hessian != HessianKind::kGaussNewton) {
    out << "hessian: expected exact or gauss_newton\n";
  }
  if (call_period != 0.0) {
    const double span = horizon * sample_time;
    if (!(call_period > 0.0 && call_period <= span)) {
      out << "call_period = " << call_period << ": expected 0 (= sample_time) or a value in (0, horizon * sample_time = "
          << span << "] s\n";
    }
  }
  std::string errors = out.str();
  if (!errors.empty()) errors.pop_back();
  return errors;
}

const char* to_string(HessianKind hessian) {
  switch (hessian) {
    case HessianKind::kExact: return "exact";
    case HessianKind::kGaussNewton: return "gauss_newton";
  }
  return "?";
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kSqp: return "sqp";
    case Mode::kRti: return "rti";
  }
  return "?";
}

}  // namespace trellis::nmpc
