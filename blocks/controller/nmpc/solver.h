#pragma once
// NMPC baseline of the paper (Sec. IV-E): the condensed OCP of ocp.h solved by an SQP (the Hessian of ocp.h: the
// Lagrangian's, convexified) with an L1 exact-penalty merit, Armijo backtracking and a second-order correction,
// each QP solved by the dense interior-point method of qp.h.
// Real-time contract: after construction, solve() allocates nothing, is capped in SQP iterations, QP iterations
// and wall-clock time, never throws, and always returns an input within the bounds (the solution, or a fallback:
// the shifted previous solution if it is still valid, else a stop). See docs/nmpc.md.

#include <chrono>

#include <Eigen/Core>

#include "blocks/controller/nmpc/ocp.h"
#include "blocks/controller/nmpc/params.h"
#include "blocks/controller/nmpc/problem.h"
#include "blocks/controller/nmpc/qp.h"

namespace trellis::nmpc {

// Why the SQP stopped. Which trajectory is applied is Result::fallback: a converged SQP iterate always; any other
// iterate (also the RTI step) if it improved on the warm start and its predicted clearance deficit is within
// fallback_clearance_tolerance or no worse than the warm start's; otherwise the shifted previous solution if it is
// still valid, else a stop.
enum class Status {
  kSolved,            // SQP converged (||d||_inf <= step_tolerance, or a step whose merit change is at rounding
                      // level, taken); in RTI mode: the one QP step was taken
  kMaxIterations,     // max_sqp_iterations QPs solved without convergence
  kTimeout,           // time_budget exceeded
  kLineSearchFailed,  // no sufficient decrease down to min_step
  kQpFailed,          // the QP solver failed (iteration cap or numerical breakdown)
  kInvalidInput,      // NaN/inf in the problem, or num_obstacles out of [0, max_obstacles]
};

enum class Fallback {
  kNone,     // the SQP iterate is applied
  kShifted,  // the previous solution, shifted by call_period
  kStop,     // u = 0, r = 0
};

const char* to_string(Status status);
const char* to_string(Fallback fallback);

struct Result {
  Eigen::Vector2d u0 = Eigen::Vector2d::Zero();  // the input to apply now, [u, r]
  Status status = Status::kSolved;
  Fallback fallback = Fallback::kNone;
  int sqp_iterations = 0;   // QPs solved (SQP steps; second-order corrections apart)
  int corrections = 0;      // second-order corrections (an extra QP each) after a rejected full step
  int accepted_steps = 0;   // SQP steps accepted by the line search
  int qp_iterations = 0;    // interior-point iterations, summed over all QPs (corrections included)
  int num_constraints = 0;  // obstacle constraint rows after reachability pruning
  double solve_time = 0.0;  // wall clock of the whole call [s]
  double cost = 0.0;        // J (45) of the returned trajectory (NaN if the reference is not finite)
  double merit = 0.0;       // J + obstacle_penalty * total squared-distance violation
  double max_violation = 0.0;  // max over k = 1..N, obstacles of (r_safe - ||p_k - p_o,k||)^+ [m], returned traj
  double step_norm = 0.0;      // ||d||_inf of the last QP
};

struct Counters {
  long long solves = 0;
  long long solved = 0, max_iterations = 0, timeouts = 0, line_search_failures = 0, qp_failures = 0,
            invalid_inputs = 0;
  long long fallbacks = 0, fallbacks_shifted = 0, fallbacks_stop = 0;
};

// What a QP observer sees after every QP solve (for tests and diagnostics; not called unless set).
struct QpSnapshot {
  const Eigen::MatrixXd& H;
  const Eigen::VectorXd& g;
  const Eigen::VectorXd& lower;
  const Eigen::VectorXd& upper;
  Eigen::Ref<const Eigen::MatrixXd> A;
  Eigen::Ref<const Eigen::VectorXd> b;
  double penalty;
  QpStatus status;
  const QpSolver& qp;
};
using QpObserver = void (*)(void* user, const QpSnapshot& snapshot);

class Solver {
 public:
  explicit Solver(const Params& params);  // throws std::invalid_argument with params.validate()'s message

  Result solve(const Problem& problem);
  // Forgets the previous solution: the next solve starts from the reference inputs (clipped to the bounds).
  void reset();
  void reset_counters() { counters_ = Counters{}; }
  // Run-time caps (e.g. a budget derived from the caller's tick period). Return false, changing nothing, if the
  // value is outside the range Params::validate() accepts.
  bool set_time_budget(double seconds);
  bool set_max_sqp_iterations(int iterations);

  const Params& params() const { return p_; }
  const Counters& counters() const { return counters_; }

  // The warm start of the next solve: the previous plan's inputs [u_0, r_0, ..., r_{N-1}], whether there is one,
  // and how far it has been shifted since it was computed [s]. solve() replaces it. A caller that keeps it as
  // state of its own (the runtime block's discrete state) restores it before each solve and reads it back after.
  bool has_previous_solution() const { return has_prev_; }
  double plan_age() const { return plan_age_; }
  const Eigen::VectorXd& previous_inputs() const { return prev_; }
  // Allocates nothing; `inputs` has 2N elements.
  void restore_warm_start(bool has_plan, double plan_age, const Eigen::Ref<const Eigen::VectorXd>& inputs);
  // How far the next solve() shifts the previous plan [stages] (default: call_period / T_s). A caller whose grid
  // moves by a varying amount per call (the runtime block's base_hold: 0 between the base's updates, one stage at
  // each) sets it before each solve.
  void set_warm_start_shift(double stages) { shift_ = stages; }
  // The obstacle rows' multipliers of the previous converged solve, per (stage k = 1..N, obstacle j) at index
  // (k - 1) max_obstacles + j (0 where no row was or the solve did not converge). The next solve's first Hessian
  // takes them, shifted with the plan by a whole number of stages (the SQP's multiplier warm start; without it the
  // first linearisation has mu = 0 and misses the rows' curvature through the dynamics). Restored like the plan.
  const Eigen::VectorXd& previous_multipliers() const { return prev_mu_; }
  void restore_multipliers(const Eigen::Ref<const Eigen::VectorXd>& multipliers) {
    prev_mu_.head(multipliers.size()) = multipliers;
  }

  // Trajectories returned by the last solve (solution or fallback): inputs [u_0, r_0, ..., r_{N-1}] and the
  // states predicted from x0 under them (3 x (N+1)).
  const Eigen::VectorXd& inputs() const { return inputs_; }
  const Eigen::Matrix3Xd& states() const { return states_; }
  Eigen::Vector2d input(int k) const { return inputs_.segment<2>(2 * k); }

  // The last linearisation and QP. At a converged solve (status kSolved, fallback kNone, SQP mode) these are
  // taken at the returned inputs, and the QP multipliers are the NLP's KKT multipliers (up to step_tolerance).
  const CondensedOcp& ocp() const { return ocp_; }
  const QpSolver& qp() const { return qp_; }

  void set_qp_observer(QpObserver observer, void* user) {
    observer_ = observer;
    observer_user_ = user;
  }

 private:
  bool problem_finite(const Problem& pb, bool& state_and_obstacles_ok) const;
  void shifted_previous(Eigen::VectorXd& out) const;
  void clip(Eigen::VectorXd& U) const;
  void apply_fallback(const Problem& pb, bool checkable, Result& r);
  // The first linearisation's row multipliers from prev_mu_ shifted by shift_ stages (none unless a whole number).
  void warm_start_multipliers();
  void store_multipliers(bool converged);
  // After a rejected full step: re-solves the QP with the constraints' curvature along the step, and returns
  // whether the corrected step reaches phi_target (then trial_ holds it).
  bool second_order_correction(const QpSettings& settings, double phi_target, Result& r);

  Params p_;
  int N_, n_;
  double shift_;  // the warm start's shift [stages]: call_period / T_s, or set_warm_start_shift()
  CondensedOcp ocp_;
  QpSolver qp_;
  Counters counters_;
  QpObserver observer_ = nullptr;
  void* observer_user_ = nullptr;

  Eigen::VectorXd U_, step_, soc_step_, trial_, prev_, inputs_, lower_, upper_, b_, soc_b_, bound_max_;
  Eigen::VectorXd prev_mu_, mu_;  // N max_obstacles, see previous_multipliers(); the current rows' (m_max)
  Eigen::Matrix3Xd states_;
  bool has_prev_ = false;
  double plan_age_ = 0.0;  // how far prev_ has been shifted since it was computed [s]
};

}  // namespace trellis::nmpc
