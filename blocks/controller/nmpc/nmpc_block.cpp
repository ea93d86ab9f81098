// control.nmpc: the paper's NMPC baseline (Sec. IV-E, Eqs. (44)-(46), Table II) as a runtime block around
// nmpc::Solver (blocks/controller/nmpc/solver.h; formulation, solver and real-time contract in docs/nmpc.md).
//
// Per call (each sample hit): the problem is filled in place from the pose, the reference window of
// reference.waypoints_horizon and the obstacle slots (constant-velocity prediction over the horizon), solved with
// the shifted previous solution as warm start, and the first input applied. The warm start and the previous input
// (u_prev of the rate penalty) are the block's declared discrete state: output() solves from them, update()
// stores the new plan, so that output() is a function of time, inputs, state and parameters. The hooks
// allocate nothing: the solver's workspace, the problem and the per-call timing buffers are allocated in the
// constructor or initialize(). Wall-clock and CPU solve times go to metrics.json (report()), never to a signal.

#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/controller/nmpc/solver.h"
#include "runtime/metrics.h"
#include "runtime/percentile.h"
#include "blocks/library/signal_layouts.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

constexpr int kMaxSlots = 64;  // obstacle slots the block reads (5 values each); the nearest max_obstacles are used

// The smallest d in (-pi, pi] with d = b - a modulo 2 pi.
double angle_difference(double b, double a) { return std::remainder(b - a, 2.0 * M_PI); }

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The block's parameters: the solver's declared fields (nmpc::param_specs(), the only place their ranges are
// written; the loader has checked them) and the checks across fields, reported as a ParamError on the first
// field named.
nmpc::Params params_of(const Params& p) {
  nmpc::Params q;
  nmpc::read_params(p, q);
  // The budget is the solver's wall-clock cap only when enforced; otherwise the block just counts the calls that
  // exceed it (simulation: logs stay byte-identical under any machine load).
  if (!p.boolean("enforce_time_budget")) q.time_budget = 1e300;
  const std::string errors = q.cross_field_errors();
  if (!errors.empty()) {
    std::string field = errors.substr(0, errors.find_first_of(" ,:"));
    if (field == "w_u") field = "w_s";  // the check names w_u, w_r, w_s together
    std::string message = errors;
    std::replace(message.begin(), message.end(), '\n', ';');
    throw ParamError(field, message);
  }
  return q;
}

class NmpcBlock final : public Block {
 public:
  NmpcBlock(const Params& p, Declarations& d)
      : params_(params_of(p)),
        budget_us_(1e6 * p.real("time_budget")),
        prefix_(p.text("metrics_prefix")),
        capacity_(static_cast<std::size_t>(p.integer("timing_capacity"))),
        base_hold_(p.boolean("base_hold")) {
    problem_ = std::make_unique<nmpc::Problem>();
    wall_us_.assign(capacity_, 0.0f);
    cpu_us_.assign(capacity_, 0.0f);
    rows_.assign(capacity_, 0);
    const int N = params_.horizon;
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)], the x_0 of (44b)");
    window_ = d.input("window", layouts::reference_window(),
                      "reference over the horizon, [T_s, (x_d, y_d, psi_d, u_d, r_d) for k = 0..N] "
                      "(reference.waypoints_horizon's 'window')");
    obstacles_ = d.optional_input("obstacles", layouts::obstacles(),
                                  "[x (m), y (m), vx (m/s), vy (m/s), r_safe (m)] per slot, r_safe <= 0: absent "
                                  "(unconnected: no obstacles); predicted with constant velocity");
    u_ = d.output("u", 2, "the first input of the optimal plan [u (m/s), r (rad/s)], within the bounds");
    status_ = d.output("status", 1,
                       "0 solved, 1 max_iterations, 2 timeout, 3 line_search_failed, 4 qp_failed, 5 invalid_input");
    fallback_ = d.output("fallback", 1, "0 the solver's iterate applied, 1 the shifted previous plan, 2 a stop");
    iterations_ = d.output("iterations", 2, "[SQP iterations (QPs solved), interior-point iterations] of the call");
    constraints_ = d.output("constraints", 1, "obstacle constraint rows in the QP (after reachability pruning)");
    plan_ = d.output("plan", 2 * (N + 1), "predicted positions [x_0, y_0, ..., x_N, y_N] of the applied plan (m)");
    d.discrete_states(kWarmStartInputs + 2 * N + N * params_.max_obstacles);
    // No sample time of its own: it inherits the controller's rate (100 Hz in the subsystems), or takes
    // `sample_time: 0.1` for the paper's 10 Hz. The warm-start shift is that period (Params::call_period).
  }

  void check() const override {
    const double period = sample_period();
    if (!(period > 0.0)) {
      throw std::invalid_argument(
          "control.nmpc needs a periodic sample time (it is called once per period and shifts its plan by it); "
          "give it a 'sample_time' or drive it from a periodic block such as a math.zero_order_hold of the pose");
    }
    const double span = params_.horizon * params_.sample_time;
    if (period > span * (1.0 + 1e-12)) {
      throw std::invalid_argument("control.nmpc runs every " + std::to_string(period) +
                                  " s, longer than its horizon N T_s = " + std::to_string(span) + " s");
    }
    const int expected = 1 + 5 * (params_.horizon + 1);
    if (width(window_) != expected) {
      throw std::invalid_argument("input 'window' is " + std::to_string(width(window_)) + " wide; expected " +
                                  std::to_string(expected) + " = 1 + 5 (N + 1) for horizon N = " +
                                  std::to_string(params_.horizon) +
                                  " (set reference.waypoints_horizon's 'horizon' to the NMPC's)");
    }
    if (base_hold_) {
      const double per_stage = params_.sample_time / period;
      if (std::abs(per_stage - std::round(per_stage)) > 1e-9 * per_stage) {
        throw std::invalid_argument("control.nmpc with base_hold runs every " + std::to_string(period) +
                                    " s, which does not divide its stage_period " +
                                    std::to_string(params_.sample_time) +
                                    " s (the base's update period): call it at the base's rate or a multiple of it");
      }
    }
    if ((width(obstacles_) % 5 != 0 || width(obstacles_) > 5 * kMaxSlots)) {
      throw std::invalid_argument("input 'obstacles' is " + std::to_string(width(obstacles_)) +
                                  " wide; expected 5 per obstacle [x, y, vx, vy, r_safe], at most " +
                                  std::to_string(kMaxSlots) + " slots");
    }
  }

  void initialize() override {
    const double period = sample_period();
    nmpc::Params q = params_;
    q.call_period = period > 0.0 ? period : 0.0;
    if (!solver_ || solver_->params().call_period != q.call_period) solver_.emplace(q);  // allocates: not a hook
    solver_->reset();
    solver_->reset_counters();
    discrete_state().setZero();  // no previous input, no plan
    calls_ = 0;
    max_wall_us_ = max_cpu_us_ = sum_wall_us_ = 0.0;
    sum_sqp_ = sum_qp_ = 0;
    max_sqp_ = max_qp_ = max_rows_ = 0;
    max_violation_ = 0.0;
    over_budget_ = 0;
    out<2>(u_).setZero();
    out(status_)[0] = out(fallback_)[0] = 0.0;
    out<2>(iterations_).setZero();
    out(constraints_)[0] = 0.0;
    out(plan_).setZero();
  }

  void output(const Tick& tick) override {
    nmpc::Problem& pb = *problem_;
    const int N = params_.horizon;
    const auto xd = discrete_state();
    solver_->restore_warm_start(xd[kHasPlan] != 0.0, xd[kPlanAge], xd.segment(kWarmStartInputs, 2 * N));
    solver_->restore_multipliers(xd.tail(N * params_.max_obstacles));
    // base_hold: the base executes the command it took at its last update (u_prev here) until its next one, tau
    // from now, whatever this call outputs; the plan starts there, on the base's grid (docs/nmpc.md, 2).
    const double tau = base_hold_ ? time_to_base_update(tick.t) : 0.0;
    if (base_hold_) {
      const double moved = tick.t + tau - (tick.t - sample_period() + time_to_base_update(tick.t - sample_period()));
      solver_->set_warm_start_shift(std::round(moved / params_.sample_time));
    }
    pb.u_prev = xd.head<2>();
    pb.x0 = tau > 0.0 ? nmpc::UnicycleRk4::held(in<3>(pose_), pb.u_prev, tau) : Eigen::Vector3d(in<3>(pose_));
    const auto w = in(window_);
    // A window built for another T_s is a configuration error that only shows at run time: it makes the
    // reference invalid, so the solver reports invalid_input and falls back (counted), instead of tracking a
    // reference at the wrong times.
    const bool spacing_ok = std::abs(w[0] - params_.sample_time) <= 1e-9 * params_.sample_time;
    fill_reference(pb, w.data() + 1, tau / params_.sample_time);
    if (!spacing_ok) pb.x_ref[N](0) = std::numeric_limits<double>::quiet_NaN();
    fill_obstacles(pb, tau);

    const double cpu0 = thread_cpu_seconds();
    const nmpc::Result r = solver_->solve(pb);
    const double cpu_us = 1e6 * (thread_cpu_seconds() - cpu0);

    out<2>(u_) = r.u0;
    out(status_)[0] = static_cast<double>(static_cast<int>(r.status));
    out(fallback_)[0] = static_cast<double>(static_cast<int>(r.fallback));
    out<2>(iterations_) = Eigen::Vector2d(r.sqp_iterations, r.qp_iterations);
    out(constraints_)[0] = r.num_constraints;
    auto plan = out(plan_);
    const Eigen::Matrix3Xd& X = solver_->states();
    for (int k = 0; k <= N; ++k) {
      plan[2 * k] = X(0, k);
      plan[2 * k + 1] = X(1, k);
    }
    record(r, cpu_us);
  }

  // The solve of this tick's output() left its plan in the solver; keep it, and the applied input, as state.
  // With base_hold, u_prev is the base's held command: it changes only at the base's updates, there by this
  // call's output within the base's rate limits.
  void update(const Tick& tick) override {
    auto xd = discrete_state();
    if (!base_hold_) {
      xd.head<2>() = out<2>(u_);
    } else if (time_to_base_update(tick.t) == 0.0) {
      const double limit[2] = {params_.max_du * params_.sample_time, params_.max_dr * params_.sample_time};
      for (int a = 0; a < 2; ++a) {
        const double change = out<2>(u_)[a] - xd[a];
        xd[a] += limit[a] > 0.0 ? std::clamp(change, -limit[a], limit[a]) : change;
      }
    }
    xd[kHasPlan] = solver_->has_previous_solution() ? 1.0 : 0.0;
    xd[kPlanAge] = solver_->plan_age();
    xd.segment(kWarmStartInputs, 2 * params_.horizon) = solver_->previous_inputs();
    xd.tail(params_.horizon * params_.max_obstacles) = solver_->previous_multipliers().head(params_.horizon * params_.max_obstacles);
  }

  void report(MetricsReport& m) const override {
    if (!solver_) return;
    auto set = [&](const char* name, MetricsReport::Value v) { m.set(prefix_ + name, std::move(v)); };
    const nmpc::Counters& c = solver_->counters();
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(calls_), capacity_);
    std::vector<float> wall(wall_us_.begin(), wall_us_.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<float> cpu(cpu_us_.begin(), cpu_us_.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<float> wall_rows, cpu_rows;
    for (std::size_t i = 0; i < n; ++i) {
      if (rows_[i] > 0) {
        wall_rows.push_back(wall_us_[i]);
        cpu_rows.push_back(cpu_us_[i]);
      }
    }
    set("solve_time_us_median", percentile(wall, 0.5));
    set("solve_time_us_p99", percentile(wall, 0.99));
    set("solver_failures", static_cast<std::int64_t>(c.fallbacks));
    set("nmpc_calls", static_cast<std::int64_t>(c.solves));
    set("nmpc_solve_time_us_max", max_wall_us_);
    set("nmpc_solve_time_us_mean", calls_ > 0 ? sum_wall_us_ / static_cast<double>(calls_) : 0.0);
    set("nmpc_solve_cpu_us_median", percentile(cpu, 0.5));
    set("nmpc_solve_cpu_us_p99", percentile(cpu, 0.99));
    set("nmpc_solve_cpu_us_max", max_cpu_us_);
    set("nmpc_calls_with_obstacle_rows", static_cast<std::int64_t>(wall_rows.size()));
    set("nmpc_solve_time_us_median_obstacle_rows", percentile(wall_rows, 0.5));
    set("nmpc_solve_time_us_p99_obstacle_rows", percentile(wall_rows, 0.99));
    set("nmpc_solve_cpu_us_median_obstacle_rows", percentile(cpu_rows, 0.5));
    set("nmpc_solve_cpu_us_p99_obstacle_rows", percentile(cpu_rows, 0.99));
    set("nmpc_timing_samples", static_cast<std::int64_t>(n));
    set("nmpc_calls_over_time_budget", static_cast<std::int64_t>(over_budget_));
    set("nmpc_solved", static_cast<std::int64_t>(c.solved));
    set("nmpc_max_iterations", static_cast<std::int64_t>(c.max_iterations));
    set("nmpc_timeouts", static_cast<std::int64_t>(c.timeouts));
    set("nmpc_line_search_failures", static_cast<std::int64_t>(c.line_search_failures));
    set("nmpc_qp_failures", static_cast<std::int64_t>(c.qp_failures));
    set("nmpc_invalid_inputs", static_cast<std::int64_t>(c.invalid_inputs));
    set("nmpc_fallbacks_shifted", static_cast<std::int64_t>(c.fallbacks_shifted));
    set("nmpc_fallbacks_stop", static_cast<std::int64_t>(c.fallbacks_stop));
    set("nmpc_sqp_iterations_mean", calls_ > 0 ? static_cast<double>(sum_sqp_) / static_cast<double>(calls_) : 0.0);
    set("nmpc_sqp_iterations_max", static_cast<std::int64_t>(max_sqp_));
    set("nmpc_qp_iterations_mean", calls_ > 0 ? static_cast<double>(sum_qp_) / static_cast<double>(calls_) : 0.0);
    set("nmpc_qp_iterations_max", static_cast<std::int64_t>(max_qp_));
    set("nmpc_obstacle_rows_max", static_cast<std::int64_t>(max_rows_));
    set("nmpc_predicted_clearance_deficit_max_m", max_violation_);
  }

 private:
  // Time from t to the base's next update [s], 0 at an update: the base updates at multiples of stage_period.
  double time_to_base_update(double t) const {
    const double ts = params_.sample_time;
    const double tau = std::ceil(t / ts - 1e-6) * ts - t;
    return tau > 1e-9 * ts ? tau : 0.0;
  }

  // The reference at t + (k + shift) T_s from the window's stages k = 0..N (s: stage 0's [x_d, y_d, psi_d, u_d,
  // r_d]), linear between stages (the heading along the shorter way) and extrapolated from the last two beyond N.
  void fill_reference(nmpc::Problem& pb, const double* s, double shift) const {
    const int N = params_.horizon;
    for (int k = 0; k <= N; ++k) {
      const double* p = s + 5 * k;
      if (shift == 0.0) {
        pb.x_ref[k] = Eigen::Vector3d(p[0], p[1], p[2]);
        pb.u_ref[k] = Eigen::Vector2d(p[3], p[4]);
        continue;
      }
      const int a = std::min(k, N - 1);
      const double g = k + shift - a;  // in (0, 1) inside the window, > 1 past its end
      p = s + 5 * a;
      const double* q = p + 5;
      pb.x_ref[k] = Eigen::Vector3d(p[0] + g * (q[0] - p[0]), p[1] + g * (q[1] - p[1]),
                                    p[2] + g * angle_difference(q[2], p[2]));
      pb.u_ref[k] = Eigen::Vector2d(p[3] + g * (q[3] - p[3]), p[4] + g * (q[4] - p[4]));
    }
  }

  // The present slots (r_safe > 0, or not a number: an unknown obstacle is kept, its NaN makes the solver stop),
  // the nearest max_obstacles of them, predicted with constant velocity at t + lead + k T_s.
  void fill_obstacles(nmpc::Problem& pb, double lead) {
    int n = 0;
    {
      const auto o = in(obstacles_);
      const int slots = static_cast<int>(o.size()) / 5;
      const Eigen::Vector2d p0 = pb.x0.head<2>();
      for (int i = 0; i < slots; ++i) {
        const double* s = o.data() + 5 * i;
        if (s[4] <= 0.0) continue;  // absent (false for NaN)
        const bool finite = std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]) &&
                            std::isfinite(s[3]) && std::isfinite(s[4]);
        const double d = finite ? (Eigen::Vector2d(s[0], s[1]) - p0).squaredNorm() : -1.0;  // unknown first
        candidates_[n++] = Candidate{std::isnan(d) ? -1.0 : d, i};
      }
      const int keep = std::min(n, params_.max_obstacles);
      if (keep < n) {
        std::partial_sort(candidates_.begin(), candidates_.begin() + keep, candidates_.begin() + n,
                          [](const Candidate& a, const Candidate& b) { return a.distance2 < b.distance2; });
      }
      for (int j = 0; j < keep; ++j) {
        const double* s = o.data() + 5 * candidates_[j].slot;
        positions_[j] = Eigen::Vector2d(s[0] + lead * s[2], s[1] + lead * s[3]);
        velocities_[j] = std::isfinite(s[4]) ? Eigen::Vector2d(s[2], s[3])
                                             : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
      }
      n = keep;
    }
    pb.set_obstacles_constant_velocity(n, positions_.data(), velocities_.data(), params_.horizon,
                                       params_.sample_time);
  }

  void record(const nmpc::Result& r, double cpu_us) {
    const double wall_us = 1e6 * r.solve_time;
    const std::size_t i = static_cast<std::size_t>(calls_) % capacity_;  // a ring once the buffer is full
    wall_us_[i] = static_cast<float>(wall_us);
    cpu_us_[i] = static_cast<float>(cpu_us);
    // The maxima in the buffer's precision, so that max >= p99 >= median holds exactly in metrics.json.
    max_wall_us_ = std::max(max_wall_us_, static_cast<double>(wall_us_[i]));
    max_cpu_us_ = std::max(max_cpu_us_, static_cast<double>(cpu_us_[i]));
    rows_[i] = static_cast<std::uint8_t>(std::min(r.num_constraints, 255));
    ++calls_;
    if (wall_us > budget_us_) ++over_budget_;
    sum_wall_us_ += wall_us;
    sum_sqp_ += r.sqp_iterations;
    sum_qp_ += r.qp_iterations;
    max_sqp_ = std::max(max_sqp_, r.sqp_iterations);
    max_qp_ = std::max(max_qp_, r.qp_iterations);
    max_rows_ = std::max(max_rows_, r.num_constraints);
    if (std::isfinite(r.max_violation)) max_violation_ = std::max(max_violation_, r.max_violation);
  }

  struct Candidate {
    double distance2;
    int slot;
  };

  // Discrete state: [u_prev (2), has_plan, plan_age (s), previous plan's inputs (2N), the obstacle rows' previous
  // multipliers (N max_obstacles, Solver::previous_multipliers())].
  static constexpr int kHasPlan = 2, kPlanAge = 3, kWarmStartInputs = 4;

  nmpc::Params params_;
  std::optional<nmpc::Solver> solver_;
  std::unique_ptr<nmpc::Problem> problem_;
  std::array<Candidate, kMaxSlots> candidates_{};
  std::array<Eigen::Vector2d, nmpc::kMaxObstacles> positions_{}, velocities_{};

  double budget_us_;
  std::string prefix_;
  std::size_t capacity_;
  bool base_hold_;
  std::vector<float> wall_us_, cpu_us_;
  std::vector<std::uint8_t> rows_;
  long long calls_ = 0, sum_sqp_ = 0, sum_qp_ = 0;
  int max_sqp_ = 0, max_qp_ = 0, max_rows_ = 0;
  long long over_budget_ = 0;
  double max_wall_us_ = 0.0, max_cpu_us_ = 0.0, sum_wall_us_ = 0.0, max_violation_ = 0.0;

  InputPort pose_, window_, obstacles_;
  OutputPort u_, status_, fallback_, iterations_, constraints_, plan_;
};

BlockType nmpc_type() {
  std::vector<ParamSpec> params = nmpc::param_specs();
  params.push_back(param::boolean(
      "enforce_time_budget", true,
      "true: the solver stops at time_budget (real time; a timeout depends on the machine's load, so logs may differ "
      "between runs); false: no wall-clock cap, only the iteration caps (simulation: byte-identical logs)"));
  params.push_back(param::boolean(
      "base_hold", false,
      "model the robot base's hold: the base takes the command at its updates, every stage_period from t = 0, and "
      "holds it until the next (the Husky: 0.1 s, docs/paper.md D23). The plan then starts at the next update from "
      "the state the held command reaches, on the base's grid, and u_{-1} is the held command (with max_du, max_dr "
      "the base's rate limits between updates). false: the plan starts now (the printed (44))"));
  params.push_back(param::integer("timing_capacity", 100000,
                                  "per-call solve times kept for the medians of metrics.json (preallocated; beyond it "
                                  "the most recent calls are kept)")
                       .in(Interval::closed(1, 100000000)));
  params.push_back(param::text("metrics_prefix", "",
                               "prepended to the names this block reports in metrics.json (a graph with two NMPC "
                               "blocks gives one of them a prefix; metric names are not per block)"));
  return {"control.nmpc",
          "NMPC trajectory tracker with obstacle constraints (Sec. IV-E, Eqs. (44)-(46), Table II).",
          "Single-shooting NMPC over the unicycle: horizon N intervals of T_s, RK4 with N_sub sub-steps, cost (45) "
          "with Table II's weights, hard input bounds |u| <= u_max, |r| <= r_max, and ||p_k - p_o,k||^2 >= r_safe^2 "
          "for every present obstacle within reach (soft, exact L1 penalty), solved by an SQP (exact Hessian of the "
          "Lagrangian, convexified; second-order correction) with a "
          "dense interior-point QP, warm-started from the previous plan shifted by the block's period "
          "(docs/nmpc.md). Inputs: pose; window = [T_s, (x_d, y_d, psi_d, u_d, r_d) for k = 0..N] from "
          "reference.waypoints_horizon (its first element must equal stage_period, else every call is invalid "
          "input and falls back); obstacles (optional: unconnected, there are none), 5 per slot [x, y, vx, vy, r_safe], r_safe <= 0 absent, "
          "predicted with constant velocity, the nearest max_obstacles used. u_{-1} of the smoothing term is the "
          "block's own last output. Output u (always within the bounds: the solution, or the solver's fallback, "
          "the shifted previous plan or a stop), status, fallback, iterations, constraints and the predicted plan; "
          "all deterministic unless a call hits an enforced wall-clock time_budget. Rate: inherited (the controller's "
          "100 Hz in the subsystems) or `sample_time: 0.1` for the paper's 10 Hz; it must be periodic and at most "
          "N T_s. metrics.json: solve_time_us_median, solve_time_us_p99 (wall clock), solver_failures (calls that "
          "fell back) and nmpc_* (statuses, fallbacks, iterations, CPU time, the same with obstacle rows). "
          "Non-finite pose or present obstacle: stop; non-finite reference: the shifted plan, else a stop.",
          std::move(params), factory_of<NmpcBlock>()};
}

TRELLIS_REGISTER_BLOCK(nmpc_type());

}  // namespace
}  // namespace trellis
