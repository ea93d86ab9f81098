#include "blocks/controller/nmpc/solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trellis::nmpc {

const char* to_string(Status status) {
  switch (status) {
    case Status::kSolved: return "solved";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kTimeout: return "timeout";
    case Status::kLineSearchFailed: return "line_search_failed";
    case Status::kQpFailed: return "qp_failed";
    case Status::kInvalidInput: return "invalid_input";
  }
  return "?";
}

const char* to_string(Fallback fallback) {
  switch (fallback) {
    case Fallback::kNone: return "none";
    case Fallback::kShifted: return "shifted";
    case Fallback::kStop: return "stop";
  }
  return "?";
}

namespace {

const Params& checked(const Params& params) {
  const std::string errors = params.validate();
  if (!errors.empty()) throw std::invalid_argument("nmpc::Params: " + errors);
  return params;
}

bool finite(const Eigen::Ref<const Eigen::VectorXd>& v) { return v.allFinite(); }

}  // namespace

Solver::Solver(const Params& params)
    : p_(checked(params)),
      N_(params.horizon),
      n_(2 * params.horizon),
      shift_((params.call_period > 0.0 ? params.call_period : params.sample_time) / params.sample_time),
      ocp_(params),
      qp_(2 * params.horizon, ocp_.max_constraints()) {
  U_.setZero(n_);
  step_.setZero(n_);
  soc_step_.setZero(n_);
  trial_.setZero(n_);
  prev_.setZero(n_);
  inputs_.setZero(n_);
  lower_.setZero(n_);
  upper_.setZero(n_);
  b_.setZero(std::max(ocp_.max_constraints(), 1));
  soc_b_.setZero(std::max(ocp_.max_constraints(), 1));
  bound_max_.setZero(n_);
  for (int k = 0; k < N_; ++k) bound_max_.segment<2>(2 * k) << p_.u_max, p_.r_max;
  states_.setZero(3, N_ + 1);
  prev_mu_.setZero(std::max(N_ * p_.max_obstacles, 1));
  mu_.setZero(std::max(ocp_.max_constraints(), 1));
}

bool Solver::set_time_budget(double seconds) {
  Params q = p_;
  q.time_budget = seconds;
  if (!q.validate().empty()) return false;
  p_.time_budget = seconds;
  return true;
}

bool Solver::set_max_sqp_iterations(int iterations) {
  Params q = p_;
  q.max_sqp_iterations = iterations;
  if (!q.validate().empty()) return false;
  p_.max_sqp_iterations = iterations;
  return true;
}

void Solver::reset() {
  has_prev_ = false;
  plan_age_ = 0.0;
  prev_mu_.setZero();
}

void Solver::warm_start_multipliers() {
  const int m = ocp_.num_obstacle_constraints();
  const int shift = static_cast<int>(std::lround(shift_));
  if (!has_prev_ || m == 0 || std::abs(shift_ - shift) > 1e-9) return;
  mu_.head(ocp_.num_constraints()).setZero();
  for (int i = 0; i < m; ++i) {
    const ObstacleConstraint& row = ocp_.constraint(i);
    const int from = row.stage + shift;
    if (from <= N_) mu_(i) = prev_mu_((from - 1) * p_.max_obstacles + row.obstacle);
  }
  ocp_.set_row_multipliers(mu_.head(ocp_.num_constraints()));
}

void Solver::store_multipliers(bool converged) {
  prev_mu_.setZero();
  if (!converged) return;
  const auto lambda = qp_.lambda_rows();
  for (int i = 0; i < ocp_.num_obstacle_constraints(); ++i) {
    const ObstacleConstraint& row = ocp_.constraint(i);
    prev_mu_((row.stage - 1) * p_.max_obstacles + row.obstacle) = lambda(i);
  }
}

void Solver::restore_warm_start(bool has_plan, double plan_age, const Eigen::Ref<const Eigen::VectorXd>& inputs) {
  has_prev_ = has_plan;
  plan_age_ = plan_age;
  prev_ = inputs;
}

void Solver::clip(Eigen::VectorXd& U) const { U = U.cwiseMax(-bound_max_).cwiseMin(bound_max_); }

bool Solver::problem_finite(const Problem& pb, bool& state_and_obstacles_ok) const {
  bool obstacles_ok = pb.num_obstacles >= 0 && pb.num_obstacles <= p_.max_obstacles;
  if (obstacles_ok) {
    for (int k = 0; k <= N_ && obstacles_ok; ++k) {
      for (int j = 0; j < pb.num_obstacles; ++j) {
        if (!pb.obstacles[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)].allFinite()) {
          obstacles_ok = false;
          break;
        }
      }
    }
  }
  state_and_obstacles_ok = obstacles_ok && pb.x0.allFinite();
  bool ok = state_and_obstacles_ok && pb.u_prev.allFinite();
  for (int k = 0; k <= N_ && ok; ++k) {
    ok = pb.x_ref[static_cast<std::size_t>(k)].allFinite() &&
         (k == N_ || pb.u_ref[static_cast<std::size_t>(k)].allFinite());
  }
  return ok;
}

void Solver::shifted_previous(Eigen::VectorXd& out) const {
  for (int k = 0; k < N_; ++k) {
    const double pos = k + shift_;
    int i = static_cast<int>(std::floor(pos));
    double w = pos - i;
    if (w < 1e-9) w = 0.0;
    if (w > 1.0 - 1e-9) {
      w = 0.0;
      ++i;
    }
    const int a = std::min(i, N_ - 1), b = std::min(i + 1, N_ - 1);
    out.segment<2>(2 * k) = (1.0 - w) * prev_.segment<2>(2 * a) + w * prev_.segment<2>(2 * b);
  }
}

bool Solver::second_order_correction(const QpSettings& settings, double phi_target, Result& r) {
  // Called right after the rejected full step U + d was evaluated, so ocp_.constraints() = c(U + d) while the
  // gradient, Hessian and Jacobian are still U's. The full step can raise the L1 merit only through the
  // curvature of the constraints, which the QP's linearisation c(U) + A d misses (the Maratos effect: near a
  // solution on an obstacle constraint, every step is rejected and the SQP stalls). The corrected QP asks for
  // c(U + d) + A (d_soc - d) >= 0, i.e. A d_soc + s >= A d - c(U + d), and its step is accepted against the
  // full step's sufficient-decrease target.
  const int m = ocp_.num_constraints();
  const Eigen::VectorXd& d = step_;
  soc_b_.head(m).noalias() = ocp_.jacobian() * d;
  soc_b_.head(m) -= ocp_.constraints();
  const QpStatus qstat = qp_.solve(ocp_.hessian(), ocp_.gradient(), lower_, upper_, ocp_.jacobian(), soc_b_.head(m),
                                   p_.obstacle_penalty, settings);
  ++r.corrections;
  r.qp_iterations += qp_.iterations();
  if (observer_ != nullptr) {
    observer_(observer_user_, QpSnapshot{ocp_.hessian(), ocp_.gradient(), lower_, upper_, ocp_.jacobian(),
                                         soc_b_.head(m), p_.obstacle_penalty, qstat, qp_});
  }
  if (qstat != QpStatus::kSolved) return false;
  soc_step_ = qp_.d();
  if (!soc_step_.allFinite()) return false;
  trial_ = U_ + soc_step_;
  clip(trial_);
  return ocp_.evaluate(trial_) <= phi_target;
}

void Solver::apply_fallback(const Problem& pb, bool checkable, Result& r) {
  // The shifted previous solution is valid if there is one, the plan it comes from still covers the horizon
  // (it has been shifted by less than (N-1) T_s in total), and its prediction from the current state keeps every
  // clearance within fallback_clearance_tolerance of r_safe.
  const double age = plan_age_ + shift_ * p_.sample_time;
  bool shifted_ok = false;
  if (has_prev_ && checkable && age <= (N_ - 1) * p_.sample_time + 1e-9) {
    shifted_previous(trial_);
    clip(trial_);
    ocp_.set_problem(pb);
    ocp_.evaluate(trial_);
    shifted_ok = finite(trial_) && ocp_.max_violation() <= p_.fallback_clearance_tolerance;
  }
  ++counters_.fallbacks;
  if (shifted_ok) {
    ++counters_.fallbacks_shifted;
    r.fallback = Fallback::kShifted;
    inputs_ = trial_;
    prev_ = trial_;
    plan_age_ = age;
    states_ = ocp_.states();
    r.cost = ocp_.cost();
    r.merit = ocp_.merit();
    r.max_violation = ocp_.max_violation();
  } else {
    ++counters_.fallbacks_stop;
    r.fallback = Fallback::kStop;
    inputs_.setZero();
    has_prev_ = false;
    plan_age_ = 0.0;
    if (checkable) {
      ocp_.set_problem(pb);
      ocp_.evaluate(inputs_);
      states_ = ocp_.states();
      r.cost = ocp_.cost();
      r.merit = ocp_.merit();
      r.max_violation = ocp_.max_violation();
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      states_.setConstant(nan);
      r.cost = r.merit = r.max_violation = nan;
    }
  }
}

Result Solver::solve(const Problem& pb) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  Clock::time_point deadline = Clock::time_point::max();
  if (p_.time_budget < 1e6) {
    deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p_.time_budget));
  }
  ++counters_.solves;
  Result r;

  bool checkable = false;
  if (!problem_finite(pb, checkable)) {
    r.status = Status::kInvalidInput;
    ++counters_.invalid_inputs;
    apply_fallback(pb, checkable, r);
    r.u0 = inputs_.head<2>();
    r.solve_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }

  ocp_.set_problem(pb);
  r.num_constraints = ocp_.num_obstacle_constraints();
  if (has_prev_) {
    shifted_previous(U_);
  } else {
    for (int k = 0; k < N_; ++k) U_.segment<2>(2 * k) = pb.u_ref[static_cast<std::size_t>(k)];
  }
  clip(U_);
  warm_start_multipliers();

  const int m = ocp_.num_constraints();
  Status status = Status::kMaxIterations;
  QpSettings qs;
  qs.max_iterations = p_.max_qp_iterations;
  qs.tolerance = p_.qp_tolerance;
  qs.deadline = deadline;
  const int max_iter = (p_.mode == Mode::kRti) ? std::min(p_.max_sqp_iterations, 1) : p_.max_sqp_iterations;
  double warm_violation = 0.0;
  for (int it = 0; it < max_iter; ++it) {
    if (Clock::now() >= deadline) {
      status = Status::kTimeout;
      break;
    }
    const double phi = ocp_.linearize(U_);
    if (it == 0) warm_violation = ocp_.max_violation();
    lower_ = -bound_max_ - U_;
    upper_ = bound_max_ - U_;
    if (m > 0) b_.head(m) = -ocp_.constraints();
    const QpStatus qstat =
        qp_.solve(ocp_.hessian(), ocp_.gradient(), lower_, upper_, ocp_.jacobian(), b_.head(m), p_.obstacle_penalty, qs);
    ++r.sqp_iterations;
    r.qp_iterations += qp_.iterations();
    if (observer_ != nullptr) {
      observer_(observer_user_, QpSnapshot{ocp_.hessian(), ocp_.gradient(), lower_, upper_, ocp_.jacobian(),
                                           b_.head(m), p_.obstacle_penalty, qstat, qp_});
    }
    if (qstat == QpStatus::kTimeout) {
      status = Status::kTimeout;
      break;
    }
    if (qstat != QpStatus::kSolved) {
      status = Status::kQpFailed;
      break;
    }
    step_ = qp_.d();
    const Eigen::VectorXd& d = step_;
    // The next linearisation's Hessian is the Lagrangian's at these multipliers (the SQP's multiplier update).
    if (m > 0) ocp_.set_row_multipliers(qp_.lambda_rows());
    r.step_norm = d.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(r.step_norm)) {
      status = Status::kQpFailed;
      break;
    }
    if (p_.mode == Mode::kRti) {
      U_ += d;
      clip(U_);
      ++r.accepted_steps;
      status = Status::kSolved;
      break;
    }
    if (r.step_norm <= p_.step_tolerance) {
      status = Status::kSolved;
      break;
    }
    // Directional derivative of phi = J + penalty * ||c^-||_1 along d, bounded through the linearised constraints;
    // the QP makes it <= -1/2 d^T H d < 0.
    double viol_now = 0.0, viol_lin = 0.0;
    if (m > 0) {
      const auto c = ocp_.constraints();
      const auto A = ocp_.jacobian();
      for (int i = 0; i < m; ++i) {
        viol_now += std::max(0.0, -c(i));
        viol_lin += std::max(0.0, -(c(i) + A.row(i).dot(d)));
      }
    }
    const double slope = ocp_.gradient().dot(d) + p_.obstacle_penalty * (viol_lin - viol_now);
    double alpha = 1.0;
    bool accepted = false, timed_out = false;
    while (alpha >= p_.min_step) {
      trial_ = U_ + alpha * d;
      clip(trial_);
      const double phi_trial = ocp_.evaluate(trial_);
      if (phi_trial <= phi + p_.armijo * alpha * slope) {
        accepted = true;
        break;
      }
      if (alpha == 1.0 && m > 0 && second_order_correction(qs, phi + p_.armijo * slope, r)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
      if (Clock::now() >= deadline) {
        timed_out = true;
        break;
      }
    }
    if (!accepted) {
      // A predicted change at rounding level of phi means U is stationary to what the merit can tell apart: the
      // interior-point QP leaves each bound it holds a distance ~ mu / lambda inside, which costs ~ mu, as much
      // as such a step gains, so the merit cannot arbitrate. The step is the QP's correction towards the KKT
      // point (it removes the stationarity residual H d); take it in full and stop.
      if (-slope <= 1e-12 * (1.0 + std::abs(phi))) {
        U_ += d;
        clip(U_);
        ++r.accepted_steps;
        status = Status::kSolved;
      } else {
        status = timed_out ? Status::kTimeout : Status::kLineSearchFailed;
      }
      break;
    }
    U_.swap(trial_);
    ++r.accepted_steps;
  }

  // Value of the final iterate (also restores the OCP state after a rejected trial).
  ocp_.evaluate(U_);
  // A converged SQP iterate is the optimum of the exact-penalty problem and is applied as it is (a violation left
  // in it cannot be avoided). Any other iterate (iteration cap, time budget, line-search failure, the RTI step)
  // improved the merit over the warm start; it is applied if its predicted clearance deficit is within the
  // tolerance or no worse than the warm start's, else the fallback decides.
  const bool converged = status == Status::kSolved && p_.mode == Mode::kSqp;
  const bool iterate_ok =
      finite(U_) && std::isfinite(ocp_.merit()) &&
      (converged || (r.accepted_steps > 0 && (ocp_.max_violation() <= p_.fallback_clearance_tolerance ||
                                              ocp_.max_violation() <= warm_violation)));
  r.status = status;
  switch (status) {
    case Status::kSolved: ++counters_.solved; break;
    case Status::kMaxIterations: ++counters_.max_iterations; break;
    case Status::kTimeout: ++counters_.timeouts; break;
    case Status::kLineSearchFailed: ++counters_.line_search_failures; break;
    case Status::kQpFailed: ++counters_.qp_failures; break;
    case Status::kInvalidInput: ++counters_.invalid_inputs; break;
  }
  store_multipliers(converged && r.sqp_iterations > 0);
  if (iterate_ok) {
    inputs_ = U_;
    prev_ = U_;
    has_prev_ = true;
    plan_age_ = 0.0;
    states_ = ocp_.states();
    r.cost = ocp_.cost();
    r.merit = ocp_.merit();
    r.max_violation = ocp_.max_violation();
  } else {
    apply_fallback(pb, true, r);
  }
  r.u0 = inputs_.head<2>();
  r.solve_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace trellis::nmpc
