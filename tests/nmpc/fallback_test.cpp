// The real-time contract's failure paths: forced failures (iteration cap 0, zero time budget, NaN/inf in the state,
// reference or obstacles, too many obstacles) fall back to the shifted previous solution when it is still valid,
// else to a stop, and are counted; the solver recovers on the next good problem. Also Params validation.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/controller/nmpc/solver.h"
#include "tests/nmpc/sim.h"

namespace trellis::nmpc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class NmpcFallback : public ::testing::Test {
 protected:
  NmpcFallback() : line_({0.0, 0.0}, 0.0, 0.7, 60.0) {
    params_.time_budget = kInf;
    params_.max_obstacles = 2;
  }
  // Runs `ticks` normal closed-loop steps; leaves the solver warm.
  void drive(Solver& solver, int ticks) {
    for (int k = 0; k < ticks; ++k) {
      problem_at(tick_);
      const Result r = solver.solve(pb_);
      ASSERT_EQ(r.fallback, Fallback::kNone);
      u_ = r.u0;
      x_ = sim::plant_step(x_, u_, params_.sample_time);
      ++tick_;
    }
  }
  void problem_at(int tick) {
    sim::fill_problem(params_, line_, tick * params_.sample_time, x_, u_, obstacles_, pb_);
  }
  static void expect_within_bounds(const Params& p, const Result& r) {
    EXPECT_LE(std::abs(r.u0(0)), p.u_max);
    EXPECT_LE(std::abs(r.u0(1)), p.r_max);
  }

  Params params_;
  sim::StraightLine line_;
  std::vector<sim::Obstacle> obstacles_;
  Problem pb_;
  Eigen::Vector3d x_{0.0, 0.3, 0.0};
  Eigen::Vector2d u_{0.0, 0.0};
  int tick_ = 0;
};

TEST_F(NmpcFallback, IterationCapZeroWithoutHistoryStops) {
  params_.max_sqp_iterations = 0;
  Solver solver(params_);
  problem_at(0);
  const Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kMaxIterations);
  EXPECT_EQ(r.fallback, Fallback::kStop);
  EXPECT_EQ(r.u0, Eigen::Vector2d::Zero());
  EXPECT_EQ(r.sqp_iterations, 0);
  EXPECT_EQ(solver.counters().fallbacks, 1);
  EXPECT_EQ(solver.counters().fallbacks_stop, 1);
  EXPECT_EQ(solver.counters().max_iterations, 1);
}

TEST_F(NmpcFallback, IterationCapZeroAfterGoodSolvesShiftsThePreviousSolution) {
  Solver solver(params_);
  drive(solver, 10);
  const Eigen::VectorXd previous = solver.inputs();
  ASSERT_TRUE(solver.set_max_sqp_iterations(0));
  problem_at(tick_);
  const Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kMaxIterations);
  EXPECT_EQ(r.fallback, Fallback::kShifted);
  EXPECT_EQ(r.u0, Eigen::Vector2d(previous.segment<2>(2)));  // u_1 of the previous plan
  for (int k = 0; k + 1 < params_.horizon; ++k) {
    EXPECT_EQ(solver.input(k), Eigen::Vector2d(previous.segment<2>(2 * k + 2)));
  }
  EXPECT_EQ(solver.input(params_.horizon - 1), Eigen::Vector2d(previous.segment<2>(2 * params_.horizon - 2)));
  EXPECT_EQ(solver.counters().fallbacks_shifted, 1);
  // Recovers as soon as iterations are allowed again.
  ASSERT_TRUE(solver.set_max_sqp_iterations(10));
  drive(solver, 3);
}

TEST_F(NmpcFallback, ZeroTimeBudgetTimesOutAndFallsBack) {
  Solver solver(params_);
  drive(solver, 5);
  ASSERT_TRUE(solver.set_time_budget(0.0));
  problem_at(tick_);
  const Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kTimeout);
  EXPECT_EQ(r.fallback, Fallback::kShifted);
  EXPECT_EQ(solver.counters().timeouts, 1);
  EXPECT_FALSE(solver.set_time_budget(-1.0));
  EXPECT_FALSE(solver.set_time_budget(kNan));
  ASSERT_TRUE(solver.set_time_budget(kInf));
  drive(solver, 2);
}

TEST_F(NmpcFallback, NonFiniteReferenceShiftsThePreviousSolution) {
  Solver solver(params_);
  drive(solver, 10);
  const Eigen::VectorXd previous = solver.inputs();
  problem_at(tick_);
  pb_.x_ref[7](1) = kNan;
  Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.fallback, Fallback::kShifted);
  EXPECT_EQ(r.u0, Eigen::Vector2d(previous.segment<2>(2)));
  problem_at(tick_);
  pb_.u_ref[0](0) = kInf;
  r = solver.solve(pb_);
  EXPECT_EQ(r.fallback, Fallback::kShifted);
  EXPECT_EQ(r.u0, Eigen::Vector2d(previous.segment<2>(4)));
  problem_at(tick_);
  pb_.u_prev(1) = -kInf;
  r = solver.solve(pb_);
  EXPECT_EQ(r.fallback, Fallback::kShifted);
  EXPECT_EQ(solver.counters().invalid_inputs, 3);
  EXPECT_EQ(solver.counters().fallbacks_shifted, 3);
  // Next good problem: solved normally again.
  drive(solver, 2);
}

TEST_F(NmpcFallback, NonFiniteStateOrObstacleStops) {
  Solver solver(params_);
  obstacles_ = {{{30.0, 5.0}, {0.0, 0.0}}};
  drive(solver, 5);
  problem_at(tick_);
  pb_.x0(2) = kNan;
  Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.fallback, Fallback::kStop);  // a plan cannot be checked against an unknown state
  EXPECT_EQ(r.u0, Eigen::Vector2d::Zero());
  EXPECT_FALSE(solver.has_previous_solution());

  drive(solver, 5);
  problem_at(tick_);
  pb_.obstacles[3][0](0) = kInf;
  r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.fallback, Fallback::kStop);
  EXPECT_EQ(solver.counters().fallbacks_stop, 2);
  drive(solver, 2);
}

TEST_F(NmpcFallback, TooManyObstaclesIsInvalidInput) {
  Solver solver(params_);
  drive(solver, 3);
  problem_at(tick_);
  pb_.num_obstacles = params_.max_obstacles + 1;
  Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.fallback, Fallback::kStop);
  pb_.num_obstacles = -1;
  r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
}

TEST_F(NmpcFallback, ShiftedSolutionThatNowHitsAnObstacleIsRejected) {
  Solver solver(params_);
  drive(solver, 5);
  // An obstacle appears right on the previously planned path; the reference is broken, so the solver cannot
  // re-plan: the old plan would drive into the obstacle, so the fallback is a stop.
  const Eigen::Vector3d ahead = solver.states().col(8);
  obstacles_ = {{{ahead(0), ahead(1)}, {0.0, 0.0}}};
  problem_at(tick_);
  pb_.x_ref[3](0) = kNan;
  const Result r = solver.solve(pb_);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.fallback, Fallback::kStop);
  EXPECT_EQ(r.u0, Eigen::Vector2d::Zero());
}

TEST_F(NmpcFallback, ShiftedPlanRunsOutAfterTheHorizon) {
  Solver solver(params_);
  drive(solver, 5);
  int shifted = 0;
  for (int k = 0; k < params_.horizon + 3; ++k) {
    problem_at(tick_);
    pb_.x_ref[1](0) = kNan;
    const Result r = solver.solve(pb_);
    expect_within_bounds(params_, r);
    if (r.fallback == Fallback::kShifted) {
      ++shifted;
    } else {
      EXPECT_EQ(r.fallback, Fallback::kStop);
    }
    u_ = r.u0;
    x_ = sim::plant_step(x_, u_, params_.sample_time);
    ++tick_;
  }
  EXPECT_EQ(shifted, params_.horizon - 1);  // N - 1 shifts, then the plan is spent
  EXPECT_EQ(solver.counters().fallbacks, params_.horizon + 3);
}

TEST_F(NmpcFallback, ResetForgetsThePreviousSolution) {
  Solver solver(params_);
  drive(solver, 5);
  ASSERT_TRUE(solver.has_previous_solution());
  solver.reset();
  EXPECT_FALSE(solver.has_previous_solution());
  problem_at(tick_);
  pb_.x_ref[2](2) = kNan;
  const Result r = solver.solve(pb_);
  EXPECT_EQ(r.fallback, Fallback::kStop);
}

TEST(NmpcParams, DefaultsAreThePapersAndValid) {
  const Params p;
  EXPECT_EQ(p.validate(), "");
  EXPECT_EQ(p.horizon, 15);
  EXPECT_DOUBLE_EQ(p.sample_time, 0.1);
  EXPECT_EQ(p.substeps, 5);
  EXPECT_DOUBLE_EQ(p.w_x, 10.0);
  EXPECT_DOUBLE_EQ(p.w_y, 5.0);
  EXPECT_DOUBLE_EQ(p.w_psi, 10.0);
  EXPECT_DOUBLE_EQ(p.w_u, 1.0);
  EXPECT_DOUBLE_EQ(p.w_r, 1.0);
  EXPECT_DOUBLE_EQ(p.w_s, 0.01);
  EXPECT_DOUBLE_EQ(p.u_max, 1.0);
  EXPECT_DOUBLE_EQ(p.r_max, 0.5);
  EXPECT_DOUBLE_EQ(p.r_safe, 0.6);
}

TEST(NmpcParams, EachInvalidFieldIsNamedWithItsRange) {
  struct Bad {
    const char* field;
    void (*apply)(Params&);
  };
  const Bad cases[] = {
      {"horizon", [](Params& p) { p.horizon = 0; }},
      {"horizon", [](Params& p) { p.horizon = kMaxHorizon + 1; }},
      {"sample_time", [](Params& p) { p.sample_time = 0.0; }},
      {"sample_time", [](Params& p) { p.sample_time = kNan; }},
      {"substeps", [](Params& p) { p.substeps = 0; }},
      {"w_x", [](Params& p) { p.w_x = -1.0; }},
      {"w_psi", [](Params& p) { p.w_psi = kInf; }},
      {"w_u, w_r, w_s", [](Params& p) { p.w_u = 0.0, p.w_s = 0.0; }},
      {"u_max", [](Params& p) { p.u_max = 0.0; }},
      {"r_max", [](Params& p) { p.r_max = -0.5; }},
      {"r_safe", [](Params& p) { p.r_safe = kNan; }},
      {"max_obstacles", [](Params& p) { p.max_obstacles = kMaxObstacles + 1; }},
      {"obstacle_penalty", [](Params& p) { p.obstacle_penalty = 0.0; }},
      {"max_sqp_iterations", [](Params& p) { p.max_sqp_iterations = -1; }},
      {"max_qp_iterations", [](Params& p) { p.max_qp_iterations = 0; }},
      {"time_budget", [](Params& p) { p.time_budget = -1e-3; }},
      {"step_tolerance", [](Params& p) { p.step_tolerance = 0.0; }},
      {"qp_tolerance", [](Params& p) { p.qp_tolerance = 1.0; }},
      {"armijo", [](Params& p) { p.armijo = 0.5; }},
      {"min_step", [](Params& p) { p.min_step = 2.0; }},
      {"fallback_clearance_tolerance", [](Params& p) { p.fallback_clearance_tolerance = -1.0; }},
      {"call_period", [](Params& p) { p.call_period = 10.0; }},
  };
  for (const Bad& c : cases) {
    Params p;
    c.apply(p);
    const std::string msg = p.validate();
    EXPECT_EQ(msg.rfind(c.field, 0), 0u) << c.field << ": " << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
    EXPECT_THROW(Solver{p}, std::invalid_argument);
    try {
      Solver s(p);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
  Params two;
  two.horizon = 0;
  two.r_max = 0.0;
  const std::string msg = two.validate();
  EXPECT_NE(msg.find("horizon"), std::string::npos);
  EXPECT_NE(msg.find("r_max"), std::string::npos);
}


// The ranges are written once (nmpc::param_specs()): a value just outside a declared range, read into the struct as
// the block reads it, is what validate() names, with the declaration's own words.
TEST(NmpcParams, ValidateChecksTheDeclaredRanges) {
  const std::vector<trellis::ParamSpec>& specs = param_specs();
  int checked = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const trellis::ParamSpec& spec = specs[i];
    if (spec.kind != trellis::ParamKind::Real && spec.kind != trellis::ParamKind::Integer) continue;
    const double outside = std::isfinite(spec.range.lo) ? spec.range.lo - 1.0 : spec.range.hi + 1.0;
    std::vector<trellis::ParamValue> values;
    for (const trellis::ParamSpec& s : specs) values.push_back(*s.default_value);
    if (spec.kind == trellis::ParamKind::Integer) values[i] = static_cast<std::int64_t>(outside);
    else values[i] = outside;
    Params p;
    read_params(trellis::Params(&specs, values), p);
    const std::string msg = p.validate();
    EXPECT_NE(msg.find("expected " + spec.describe_expected()), std::string::npos) << spec.name << ": " << msg;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace trellis::nmpc
