// The full NLP optimum of the SQP against Ipopt (same OCP, written independently in tests/nmpc/reference.h, all
// (stage, obstacle) pairs constrained, exact dual-number derivatives), and the KKT conditions of our solution.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/controller/nmpc/solver.h"
#include "tests/nmpc/ipopt_reference.h"
#include "tests/nmpc/reference.h"
#include "tests/nmpc/sim.h"

namespace trellis::nmpc {
namespace {

Params tight(int horizon) {
  Params p;
  p.horizon = horizon;
  p.max_sqp_iterations = 500;
  p.max_qp_iterations = 100;
  p.step_tolerance = 1e-9;
  p.qp_tolerance = 1e-11;
  p.time_budget = std::numeric_limits<double>::infinity();
  return p;
}

struct Case {
  const char* name;
  int horizon;
  Eigen::Vector3d x0;
  int path;  // 0 straight, 1 circle
  std::vector<sim::Obstacle> obstacles;
  // The problem is non-convex with obstacles: where the side to pass on is ambiguous, two solvers started at
  // the same point may end in different local optima. Then Ipopt is only asked to certify ours (started there).
  bool same_start = true;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class NmpcVersusIpopt : public ::testing::TestWithParam<Case> {};

TEST_P(NmpcVersusIpopt, SameOptimumAndKkt) {
  const Case& c = GetParam();
  Params p = tight(c.horizon);
  p.max_obstacles = 4;
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 10.0);
  const sim::Circle circle({0.0, 0.0}, 1.0, 0.7, 10.0);
  const sim::Path& path = c.path == 0 ? static_cast<const sim::Path&>(line) : circle;
  Problem pb;
  sim::fill_problem(p, path, 0.0, c.x0, Eigen::Vector2d(0.3, 0.0), c.obstacles, pb);

  Solver solver(p);
  const Result r = solver.solve(pb);
  ASSERT_EQ(r.status, Status::kSolved) << to_string(r.status) << " after " << r.sqp_iterations;
  ASSERT_EQ(r.fallback, Fallback::kNone);
  const Eigen::VectorXd U = solver.inputs();

  // Ipopt from the same starting point (the reference inputs, clipped).
  Eigen::VectorXd U0(2 * p.horizon);
  for (int k = 0; k < p.horizon; ++k) {
    U0.segment<2>(2 * k) = pb.u_ref[k].cwiseMax(Eigen::Vector2d(-p.u_max, -p.r_max))
                               .cwiseMin(Eigen::Vector2d(p.u_max, p.r_max));
  }
  const testing::IpoptResult same = testing::solve_ocp_ipopt(p, pb, U0, /*soft=*/false);
  ASSERT_TRUE(same.ok) << "Ipopt status " << same.status;
  RecordProperty("ipopt_same_start_cost", std::to_string(same.objective));
  RecordProperty("our_cost", std::to_string(r.cost));
  if (c.same_start) {
    EXPECT_NEAR(r.cost, same.objective, 1e-7 * (1.0 + std::abs(same.objective)));
    EXPECT_LT((U - same.x).lpNorm<Eigen::Infinity>(), 1e-5) << "ours\n" << U.transpose() << "\nipopt\n"
                                                            << same.x.transpose();
  }
  // Ipopt started at our solution stays there: it is a local optimum for Ipopt too.
  const testing::IpoptResult certify = testing::solve_ocp_ipopt(p, pb, U, /*soft=*/false);
  ASSERT_TRUE(certify.ok) << "Ipopt status " << certify.status;
  EXPECT_NEAR(r.cost, certify.objective, 1e-7 * (1.0 + std::abs(certify.objective)));
  EXPECT_LT((U - certify.x).lpNorm<Eigen::Infinity>(), 1e-5);

  // KKT at our solution, with our multipliers and the reference's derivatives.
  const QpSolver& qp = solver.qp();
  const CondensedOcp& ocp = solver.ocp();
  const Eigen::VectorXd grad = testing::cost_gradient(p, pb, U);
  const Eigen::MatrixXd jac = testing::constraint_jacobian(p, pb, U);
  const Eigen::VectorXd cons = testing::constraint_values(p, pb, U);
  Eigen::VectorXd stationarity = grad - qp.lambda_lower() + qp.lambda_upper();
  for (int i = 0; i < ocp.num_constraints(); ++i) {
    const int row = (ocp.constraint(i).stage - 1) * pb.num_obstacles + ocp.constraint(i).obstacle;
    stationarity -= qp.lambda_rows()(i) * jac.row(row).transpose();
    EXPECT_GE(qp.lambda_rows()(i), 0.0);
    EXPECT_LT(qp.lambda_rows()(i), 0.9 * p.obstacle_penalty) << "the L1 penalty must be exact";
    EXPECT_LT(std::abs(qp.lambda_rows()(i) * cons(row)), 1e-7);
  }
  EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), 1e-6);
  double max_lambda = 0.0;
  for (int i = 0; i < U.size(); ++i) {
    const double bound = (i % 2 == 0) ? p.u_max : p.r_max;
    EXPECT_LE(std::abs(U(i)), bound + 1e-12);
    EXPECT_GE(qp.lambda_lower()(i), 0.0);
    EXPECT_GE(qp.lambda_upper()(i), 0.0);
    EXPECT_LT(std::abs(qp.lambda_lower()(i) * (U(i) + bound)), 1e-7);
    EXPECT_LT(std::abs(qp.lambda_upper()(i) * (bound - U(i))), 1e-7);
    max_lambda = std::max({max_lambda, qp.lambda_lower()(i), qp.lambda_upper()(i)});
  }
  if (cons.size() > 0) {
    EXPECT_GT(cons.minCoeff(), -1e-8);  // every pair, pruned or not
  }
  EXPECT_LE(r.max_violation, 1e-8);
  RecordProperty("sqp_iterations", r.sqp_iterations);
  RecordProperty("qp_iterations", r.qp_iterations);
  RecordProperty("active_obstacle_rows", static_cast<int>((qp.lambda_rows().array() > 1e-6).count()));
  RecordProperty("max_bound_multiplier", std::to_string(max_lambda));
  RecordProperty("max_obstacle_multiplier",
                 std::to_string(ocp.num_constraints() > 0 ? qp.lambda_rows().maxCoeff() : 0.0));
}

INSTANTIATE_TEST_SUITE_P(
    Problems, NmpcVersusIpopt,
    ::testing::Values(
        Case{"N5_offset_start", 5, {0.0, 0.5, 0.3}, 0, {}},
        Case{"N15_offset_start", 15, {-0.3, -0.8, -0.5}, 0, {}},
        Case{"N15_circle_yaw_rate_bound", 15, {0.0, -0.3, 0.0}, 1, {}},
        Case{"N5_static_obstacle", 5, {0.0, 0.0, 0.0}, 0, {{{0.9, 0.05}, {0.0, 0.0}}}},
        Case{"N15_static_obstacle", 15, {0.0, 0.0, 0.0}, 0, {{{1.2, 0.1}, {0.0, 0.0}}}},
        Case{"N15_two_moving_obstacles", 15, {0.0, 0.1, 0.0}, 0,
             {{{2.0, -0.15}, {-0.5, 0.0}}, {{0.5, 1.2}, {0.2, -0.5}}}, false},
        Case{"N15_obstacle_on_circle", 15, {0.0, 0.0, 0.0}, 1, {{{0.8, 0.35}, {0.0, 0.0}}}, false},
        Case{"N15_head_on_moving_obstacle", 15, {0.0, 0.0, 0.0}, 0, {{{1.9, -0.25}, {-0.6, 0.0}}}, false},
        Case{"N15_obstacle_beside_path_and_moving_one", 15, {0.0, 0.0, 0.0}, 0,
             {{{0.9, -0.45}, {0.0, 0.0}}, {{3.0, 0.8}, {-0.4, -0.2}}}}),
    [](const ::testing::TestParamInfo<Case>& param) { return std::string(param.param.name); });

TEST(NmpcVersusIpoptSoft, StartInsideTheSafeCircleMatchesTheL1SoftProblem) {
  // The robot starts 0.3 m from an obstacle (inside r_safe = 0.6): the hard problem is infeasible at the first
  // stages; ours solves the exact-penalty problem, which Ipopt solves with explicit slacks.
  Params p = tight(15);
  p.max_obstacles = 1;
  p.obstacle_penalty = 100.0;
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 10.0);
  Problem pb;
  sim::fill_problem(p, line, 0.0, {0.0, 0.0, 0.0}, Eigen::Vector2d(0.7, 0.0), {{{0.3, 0.05}, {0.0, 0.0}}}, pb);
  Solver solver(p);
  const Result r = solver.solve(pb);
  ASSERT_EQ(r.status, Status::kSolved) << to_string(r.status);
  EXPECT_GT(r.max_violation, 0.05);  // unavoidable

  Eigen::VectorXd U0(2 * p.horizon);
  for (int k = 0; k < p.horizon; ++k) U0.segment<2>(2 * k) << 0.7, 0.0;
  const testing::IpoptResult ref = testing::solve_ocp_ipopt(p, pb, U0, /*soft=*/true);
  ASSERT_TRUE(ref.ok) << "Ipopt status " << ref.status;
  EXPECT_NEAR(r.merit, ref.objective, 1e-7 * (1.0 + std::abs(ref.objective)));
  EXPECT_LT((solver.inputs() - ref.x.head(2 * p.horizon)).lpNorm<Eigen::Infinity>(), 1e-5);
}

}  // namespace
}  // namespace trellis::nmpc
