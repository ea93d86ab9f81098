// The interior-point QP solver against Ipopt: random convex QPs of the class it solves (box bounds, L1-softened
// general rows, some infeasible), and the QPs the SQP generates on obstacle-avoidance problems. Also the QP's own
// KKT conditions.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "blocks/controller/nmpc/qp.h"
#include "blocks/controller/nmpc/solver.h"
#include "tests/nmpc/ipopt_reference.h"
#include "tests/nmpc/sim.h"

namespace trellis::nmpc {
namespace {

struct Qp {
  Eigen::MatrixXd H, A;
  Eigen::VectorXd g, lower, upper, b;
  double penalty = 0.0;
};

Qp random_qp(std::mt19937& rng, int n, int m, double penalty) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Qp q;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = uni(rng);
  q.H = M * M.transpose() / n + 0.05 * Eigen::MatrixXd::Identity(n, n);
  q.g.resize(n);
  q.lower.resize(n);
  q.upper.resize(n);
  for (int i = 0; i < n; ++i) {
    q.g(i) = 3.0 * uni(rng);
    q.lower(i) = -1.0 + 0.8 * uni(rng);
    q.upper(i) = q.lower(i) + 0.1 + (1.0 + uni(rng));
  }
  q.A.resize(m, n);
  q.b.resize(m);
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) q.A(r, j) = (uni(rng) > 0.3) ? uni(rng) : 0.0;
    // Mostly satisfiable rows; a few that the box makes infeasible (their slack must be positive).
    q.b(r) = (r % 7 == 3) ? q.A.row(r).cwiseAbs().sum() * 2.0 + 0.5 : 1.5 * uni(rng);
  }
  q.penalty = penalty;
  return q;
}

struct QpCheck {
  double objective_error = 0.0, solution_error = 0.0, kkt = 0.0;
};

QpCheck compare_with_ipopt(const Qp& q, QpSolver& solver, QpStatus& status) {
  QpSettings settings;
  settings.tolerance = 1e-10;
  settings.max_iterations = 100;
  status = solver.solve(q.H, q.g, q.lower, q.upper, q.A, q.b, q.penalty, settings);
  const testing::IpoptResult ref = testing::solve_qp_ipopt(q.H, q.g, q.lower, q.upper, q.A, q.b, q.penalty);
  EXPECT_TRUE(ref.ok) << "Ipopt status " << ref.status;
  const int n = static_cast<int>(q.g.size()), m = static_cast<int>(q.b.size());
  QpCheck c;
  c.objective_error = std::abs(solver.objective() - ref.objective) / (1.0 + std::abs(ref.objective));
  c.solution_error = (solver.d() - ref.x.head(n)).lpNorm<Eigen::Infinity>();
  // KKT of our solution, from its multipliers.
  const Eigen::VectorXd d = solver.d();
  Eigen::VectorXd stat = q.H * d + q.g - solver.lambda_lower() + solver.lambda_upper();
  if (m > 0) stat -= q.A.transpose() * solver.lambda_rows();
  double kkt = stat.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < n; ++i) {
    kkt = std::max({kkt, q.lower(i) - d(i), d(i) - q.upper(i), -solver.lambda_lower()(i), -solver.lambda_upper()(i),
                    std::abs(solver.lambda_lower()(i) * (d(i) - q.lower(i))),
                    std::abs(solver.lambda_upper()(i) * (q.upper(i) - d(i)))});
  }
  if (m > 0) {
    const Eigen::VectorXd row = q.A * d + solver.s() - q.b;
    for (int i = 0; i < m; ++i) {
      kkt = std::max({kkt, -row(i), -solver.s()(i), -solver.lambda_rows()(i), -solver.lambda_slack()(i),
                      std::abs(solver.lambda_rows()(i) + solver.lambda_slack()(i) - q.penalty),
                      std::abs(solver.lambda_rows()(i) * row(i)), std::abs(solver.lambda_slack()(i) * solver.s()(i))});
    }
  }
  c.kkt = kkt;
  return c;
}

TEST(NmpcQp, RandomConvexQpsMatchIpopt) {
  std::mt19937 rng(11);
  const int n = 30;
  QpSolver solver(n, 150);
  int total_iterations = 0, count = 0, worst_iterations = 0;
  for (int m : {0, 5, 30, 150}) {
    for (double penalty : {10.0, 1000.0}) {
      for (int trial = 0; trial < 5; ++trial) {
        const Qp q = random_qp(rng, n, m, penalty);
        QpStatus status;
        const QpCheck c = compare_with_ipopt(q, solver, status);
        ASSERT_EQ(status, QpStatus::kSolved) << "m " << m << " penalty " << penalty << " trial " << trial;
        EXPECT_LT(c.objective_error, 1e-8) << "m " << m << " trial " << trial;
        EXPECT_LT(c.solution_error, 1e-6) << "m " << m << " trial " << trial;
        EXPECT_LT(c.kkt, 1e-7) << "m " << m << " trial " << trial;
        total_iterations += solver.iterations();
        worst_iterations = std::max(worst_iterations, solver.iterations());
        ++count;
      }
    }
  }
  RecordProperty("mean_iterations", std::to_string(static_cast<double>(total_iterations) / count));
  RecordProperty("max_iterations", std::to_string(worst_iterations));
  EXPECT_LE(worst_iterations, 40);
}

TEST(NmpcQp, InfeasibleRowsAreAbsorbedBySlacksAtThePenaltyPrice) {
  // One row that no d in the box satisfies: the optimum puts the exact violation into s, and the row's multiplier
  // is the penalty.
  const int n = 2;
  Qp q;
  q.H = Eigen::Matrix2d::Identity();
  q.g = Eigen::Vector2d(0.0, 0.0);
  q.lower = Eigen::Vector2d(-1.0, -1.0);
  q.upper = Eigen::Vector2d(1.0, 1.0);
  q.A = Eigen::RowVector2d(1.0, 0.0);
  q.b = Eigen::VectorXd::Constant(1, 3.0);  // d_0 >= 3 impossible
  q.penalty = 100.0;
  QpSolver solver(n, 1);
  QpStatus status;
  const QpCheck c = compare_with_ipopt(q, solver, status);
  ASSERT_EQ(status, QpStatus::kSolved);
  EXPECT_NEAR(solver.d()(0), 1.0, 1e-8);
  EXPECT_NEAR(solver.s()(0), 2.0, 1e-8);
  EXPECT_NEAR(solver.lambda_rows()(0), 100.0, 1e-6);
  EXPECT_LT(c.objective_error, 1e-9);
}

TEST(NmpcQp, DeadlineInThePastTimesOut) {
  std::mt19937 rng(12);
  const Qp q = random_qp(rng, 10, 5, 100.0);
  QpSolver solver(10, 5);
  QpSettings settings;
  settings.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_EQ(solver.solve(q.H, q.g, q.lower, q.upper, q.A, q.b, q.penalty, settings), QpStatus::kTimeout);
}

struct Captured {
  std::vector<Qp> qps;
};

void capture(void* user, const QpSnapshot& s) {
  auto* c = static_cast<Captured*>(user);
  Qp q;
  q.H = s.H;
  q.g = s.g;
  q.lower = s.lower;
  q.upper = s.upper;
  q.A = s.A;
  q.b = s.b;
  q.penalty = s.penalty;
  c->qps.push_back(q);
}

TEST(NmpcQp, QpsGeneratedByTheSqpMatchIpopt) {
  // A short closed loop towards a static and a moving obstacle on the path: every QP the SQP builds is re-solved
  // by Ipopt.
  Params p;
  p.max_obstacles = 4;
  p.max_sqp_iterations = 20;
  p.step_tolerance = 1e-8;
  p.time_budget = std::numeric_limits<double>::infinity();
  Solver solver(p);
  Captured cap;
  solver.set_qp_observer(&capture, &cap);
  const sim::StraightLine path({0.0, 0.0}, 0.0, 0.7, 10.0);
  const std::vector<sim::Obstacle> obstacles = {{{2.0, 0.05}, {0.0, 0.0}}, {{4.5, -0.3}, {-0.3, 0.0}}};
  Problem pb;
  Eigen::Vector3d x(0.0, 0.2, 0.0);
  Eigen::Vector2d u(0.0, 0.0);
  for (int tick = 0; tick < 40; ++tick) {
    sim::fill_problem(p, path, tick * p.sample_time, x, u, obstacles, pb);
    const Result r = solver.solve(pb);
    u = r.u0;
    x = sim::plant_step(x, u, p.sample_time);
  }
  ASSERT_GT(cap.qps.size(), 40u);
  QpSolver qp(2 * p.horizon, p.horizon * p.max_obstacles);
  int with_rows = 0, checked = 0;
  double worst_obj = 0.0, worst_sol = 0.0, worst_kkt = 0.0;
  for (std::size_t i = 0; i < cap.qps.size(); i += 2) {  // every other one keeps the test fast
    const Qp& q = cap.qps[i];
    QpStatus status;
    const QpCheck c = compare_with_ipopt(q, qp, status);
    ASSERT_EQ(status, QpStatus::kSolved);
    worst_obj = std::max(worst_obj, c.objective_error);
    worst_sol = std::max(worst_sol, c.solution_error);
    worst_kkt = std::max(worst_kkt, c.kkt);
    with_rows += q.b.size() > 0;
    ++checked;
  }
  EXPECT_GT(with_rows, 10);
  EXPECT_LT(worst_obj, 1e-8);
  EXPECT_LT(worst_sol, 1e-6);
  EXPECT_LT(worst_kkt, 1e-7);
  RecordProperty("checked", checked);
}

}  // namespace
}  // namespace trellis::nmpc
