// Derivatives of the RK4 map and of the condensed cost and constraint functions, against a textbook RK4 loop,
// forward-mode dual numbers and central finite differences.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "blocks/controller/nmpc/model.h"
#include "blocks/controller/nmpc/ocp.h"
#include "tests/nmpc/reference.h"

namespace trellis::nmpc {
namespace {

using testing::Dual;
using testing::State;

Eigen::Vector3d textbook_step(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double ts, int nsub) {
  const State<double> s = testing::rk4(State<double>{x(0), x(1), x(2)}, u(0), u(1), ts, nsub);
  return {s.x, s.y, s.psi};
}

// A random problem with obstacles near the robot's path.
Problem random_problem(const Params& p, std::mt19937& rng, int num_obstacles) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Problem pb;
  pb.x0 << uni(rng), uni(rng), 3.0 * uni(rng);
  for (int k = 0; k <= p.horizon; ++k) {
    const double t = k * p.sample_time;
    pb.x_ref[k] << pb.x0(0) + 0.7 * t * std::cos(pb.x0(2)) + 0.3 * uni(rng),
        pb.x0(1) + 0.7 * t * std::sin(pb.x0(2)) + 0.3 * uni(rng), pb.x0(2) + 0.5 * uni(rng);
    pb.u_ref[k] << 0.7 + 0.2 * uni(rng), 0.3 * uni(rng);
  }
  pb.u_prev << 0.5 * uni(rng), 0.3 * uni(rng);
  std::vector<Eigen::Vector2d> pos, vel;
  for (int j = 0; j < num_obstacles; ++j) {
    pos.emplace_back(pb.x0(0) + 0.6 * std::cos(pb.x0(2)) + 0.4 * uni(rng),
                     pb.x0(1) + 0.6 * std::sin(pb.x0(2)) + 0.4 * uni(rng));
    vel.emplace_back(0.3 * uni(rng), 0.3 * uni(rng));
  }
  pb.set_obstacles_constant_velocity(num_obstacles, pos.data(), vel.data(), p.horizon, p.sample_time);
  return pb;
}

Eigen::VectorXd random_inputs(const Params& p, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd U(2 * p.horizon);
  for (int k = 0; k < p.horizon; ++k) U.segment<2>(2 * k) << p.u_max * uni(rng), p.r_max * uni(rng);
  return U;
}

TEST(NmpcModel, ClosedFormEqualsTextbookRk4) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int nsub : {1, 2, 5, 13}) {
    const UnicycleRk4 model(0.1, nsub);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d x(5 * uni(rng), 5 * uni(rng), 4 * uni(rng));
      const Eigen::Vector2d u(2 * uni(rng), (trial % 10 == 0) ? 0.0 : 5 * uni(rng));
      const Eigen::Vector3d a = model.step(x, u);
      const Eigen::Vector3d b = textbook_step(x, u, 0.1, nsub);
      EXPECT_LT((a - b).lpNorm<Eigen::Infinity>(), 1e-14) << "nsub " << nsub << " trial " << trial;
      IntervalJacobians jac;
      const Eigen::Vector3d c = model.step(x, u, jac);
      EXPECT_EQ((a - c).lpNorm<Eigen::Infinity>(), 0.0);
    }
  }
}

TEST(NmpcModel, IntervalJacobiansMatchDualNumbersAndCentralDifferences) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const UnicycleRk4 model(0.1, 5);
  double worst_fd = 0.0, worst_dual = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x(5 * uni(rng), 5 * uni(rng), 4 * uni(rng));
    const Eigen::Vector2d u(uni(rng), (trial % 10 == 0) ? 0.0 : 2 * uni(rng));
    IntervalJacobians jac;
    model.step(x, u, jac);
    Eigen::Matrix<double, 3, 5> analytic;
    analytic.leftCols<3>() = UnicycleRk4::state_jacobian(jac);
    analytic.rightCols<2>() = jac.B;

    // Central differences of the textbook map.
    Eigen::Matrix<double, 3, 5> fd;
    const double h = 1e-6;
    for (int i = 0; i < 5; ++i) {
      Eigen::Vector3d xp = x, xm = x;
      Eigen::Vector2d up = u, um = u;
      if (i < 3) {
        xp(i) += h;
        xm(i) -= h;
      } else {
        up(i - 3) += h;
        um(i - 3) -= h;
      }
      fd.col(i) = (textbook_step(xp, up, 0.1, 5) - textbook_step(xm, um, 0.1, 5)) / (2 * h);
    }
    worst_fd = std::max(worst_fd, (analytic - fd).lpNorm<Eigen::Infinity>());

    // Dual numbers through the textbook map.
    const State<Dual> s = testing::rk4(State<Dual>{Dual::variable(x(0), 0), Dual::variable(x(1), 1),
                                                   Dual::variable(x(2), 2)},
                                       Dual::variable(u(0), 3), Dual::variable(u(1), 4), 0.1, 5);
    Eigen::Matrix<double, 3, 5> dual;
    for (int i = 0; i < 5; ++i) dual.col(i) << s.x.g[i], s.y.g[i], s.psi.g[i];
    worst_dual = std::max(worst_dual, (analytic - dual).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst_fd, 1e-8);  // central differences, h = 1e-6: truncation ~1e-12, rounding ~1e-9
  EXPECT_LT(worst_dual, 1e-14);
}

TEST(NmpcModel, PositionCurvatureMatchesCentralDifferencesOfTheJacobians) {
  // position_curvature() = d^2 (lambda^T p+) / d(psi, u, r)^2; the first derivatives it differentiates are exact
  // (previous test), so central differences of them check it to truncation level.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const UnicycleRk4 model(0.1, 5);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x(5 * uni(rng), 5 * uni(rng), 4 * uni(rng));
    const Eigen::Vector2d u(uni(rng), (trial % 10 == 0) ? 0.0 : 2 * uni(rng));
    const Eigen::Vector2d lambda(10 * uni(rng), 10 * uni(rng));
    // lambda^T d p+/d(psi, u, r) as a function of (psi, u, r).
    auto first = [&](const Eigen::Vector3d& v) {
      IntervalJacobians jac;
      model.step(Eigen::Vector3d(x(0), x(1), v(0)), Eigen::Vector2d(v(1), v(2)), jac);
      return Eigen::Vector3d(lambda.dot(jac.dp_dpsi), lambda.dot(jac.B.col(0).head<2>()),
                             lambda.dot(jac.B.col(1).head<2>()));
    };
    const Eigen::Vector3d v(x(2), u(0), u(1));
    Eigen::Matrix3d fd;
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d vp = v, vm = v;
      vp(i) += h;
      vm(i) -= h;
      fd.col(i) = (first(vp) - first(vm)) / (2 * h);
    }
    const Eigen::Matrix3d W = model.position_curvature(x(2), u, lambda);
    EXPECT_EQ((W - W.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
    worst = std::max(worst, (W - fd).lpNorm<Eigen::Infinity>() / (1.0 + fd.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LT(worst, 1e-8);
}

class NmpcOcpDerivatives : public ::testing::TestWithParam<int> {};

TEST_P(NmpcOcpDerivatives, GradientJacobianAndSensitivitiesMatchCentralDifferences) {
  Params p;
  p.horizon = GetParam();
  p.max_obstacles = 3;
  std::mt19937 rng(3 + GetParam());
  CondensedOcp ocp(p);
  for (int trial = 0; trial < 10; ++trial) {
    const Problem pb = random_problem(p, rng, 3);
    ocp.set_problem(pb);
    const Eigen::VectorXd U = random_inputs(p, rng);
    ocp.linearize(U);
    const int n = 2 * p.horizon, m = ocp.num_constraints();
    const Eigen::VectorXd grad = ocp.gradient();
    const Eigen::MatrixXd jac = ocp.jacobian();
    const Eigen::MatrixXd St = ocp.state_sensitivities();
    ASSERT_GT(m, 0);

    Eigen::VectorXd fd_grad(n);
    Eigen::MatrixXd fd_jac(m, n), fd_St(n, 3 * p.horizon);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd up = U, dn = U;
      up(i) += h;
      dn(i) -= h;
      ocp.evaluate(up);
      const double cp = ocp.cost();
      const Eigen::VectorXd conp = ocp.constraints();
      Eigen::Matrix3Xd Xp = ocp.states();
      ocp.evaluate(dn);
      fd_grad(i) = (cp - ocp.cost()) / (2 * h);
      fd_jac.col(i) = (conp - ocp.constraints()) / (2 * h);
      const Eigen::Matrix3Xd dX = (Xp - ocp.states()) / (2 * h);
      for (int k = 1; k <= p.horizon; ++k) fd_St.block(i, 3 * (k - 1), 1, 3) = dX.col(k).transpose();
    }
    EXPECT_LT((grad - fd_grad).lpNorm<Eigen::Infinity>(), 1e-6 * (1 + grad.lpNorm<Eigen::Infinity>()));
    EXPECT_LT((jac - fd_jac).lpNorm<Eigen::Infinity>(), 1e-7 * (1 + jac.lpNorm<Eigen::Infinity>()));
    EXPECT_LT((St - fd_St).lpNorm<Eigen::Infinity>(), 1e-8);

    // And exactly (to rounding) against the independent dual-number reference.
    const Eigen::VectorXd ref_grad = testing::cost_gradient(p, pb, U);
    EXPECT_LT((grad - ref_grad).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + grad.lpNorm<Eigen::Infinity>()));
    const Eigen::MatrixXd ref_jac = testing::constraint_jacobian(p, pb, U);
    for (int i = 0; i < m; ++i) {
      const ObstacleConstraint& oc = ocp.constraint(i);
      const int row = (oc.stage - 1) * pb.num_obstacles + oc.obstacle;
      EXPECT_LT((jac.row(i) - ref_jac.row(row)).lpNorm<Eigen::Infinity>(), 1e-11);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Horizons, NmpcOcpDerivatives, ::testing::Values(1, 5, 15));

// base_hold's lead interval: the closed-form arc equals a fine RK4 integration of (1)-(3), for turning and
// straight inputs, and is the identity at tau = 0.
TEST(NmpcModel, HeldCommandArcEqualsFineIntegration) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d x(3 * uni(rng), 3 * uni(rng), 3 * uni(rng));
    const Eigen::Vector2d u(uni(rng), trial % 5 == 0 ? 0.0 : 2 * uni(rng));
    const double tau = 0.1 * std::abs(uni(rng));
    const UnicycleRk4 fine(tau, 200);
    const Eigen::Vector3d expected = fine.step(x, u);
    const Eigen::Vector3d got = UnicycleRk4::held(x, u, tau);
    EXPECT_LT((got - expected).norm(), 1e-12) << trial;
    EXPECT_EQ(UnicycleRk4::held(x, u, 0.0), x);
  }
}

// The base's rate rows (max_du, max_dr): after the obstacle rows, 2 per stage and axis, the values
// max_d T_s -+ (v_k - v_{k-1}) with v_{-1} = u_prev, and their constant Jacobian, checked entry by entry.
TEST(NmpcOcp, RateRowsLimitTheChangeBetweenStages) {
  Params p;
  p.max_obstacles = 2;
  p.max_du = 3.0;
  p.max_dr = 6.0;
  std::mt19937 rng(6);
  CondensedOcp ocp(p);
  const int N = p.horizon;
  for (int trial = 0; trial < 10; ++trial) {
    Problem pb = random_problem(p, rng, 2);
    ocp.set_problem(pb);
    const Eigen::VectorXd U = random_inputs(p, rng);
    ocp.linearize(U);
    const int m_obs = ocp.num_obstacle_constraints();
    ASSERT_EQ(ocp.num_constraints(), m_obs + 4 * N);  // both axes can bind: 2 u_max > 0.3, 2 r_max > 0.6
    double violation = 0.0;
    int i = m_obs;
    for (int a = 0; a < 2; ++a) {
      const double limit = (a == 0 ? p.max_du : p.max_dr) * p.sample_time;
      for (int k = 0; k < N; ++k) {
        const double change = U(2 * k + a) - (k == 0 ? pb.u_prev(a) : U(2 * (k - 1) + a));
        for (const double side : {-1.0, 1.0}) {
          EXPECT_NEAR(ocp.constraints()(i), limit + side * change, 1e-15);
          violation += std::max(0.0, -(limit + side * change));
          Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(2 * N);
          row(2 * k + a) = side;
          if (k > 0) row(2 * (k - 1) + a) = -side;
          EXPECT_EQ(ocp.jacobian().row(i), row) << "row " << i;
          ++i;
        }
      }
    }
    // The merit's penalty covers them like the obstacle rows.
    double obstacle_violation = 0.0;
    for (int r = 0; r < m_obs; ++r) obstacle_violation += std::max(0.0, -ocp.constraints()(r));
    EXPECT_NEAR(ocp.penalty_term(), p.obstacle_penalty * (obstacle_violation + violation),
                1e-9 * (1.0 + ocp.penalty_term()));
  }
}

TEST(NmpcOcp, CostAndConstraintsEqualTheTextbookReference) {
  Params p;
  p.max_obstacles = 4;
  std::mt19937 rng(4);
  CondensedOcp ocp(p);
  for (int trial = 0; trial < 20; ++trial) {
    Problem pb = random_problem(p, rng, 4);
    // Headings across the +-pi seam: the chord cost does not care about 2 pi.
    if (trial % 2 == 0) {
      for (int k = 0; k <= p.horizon; ++k) pb.x_ref[k](2) += 2.0 * M_PI * ((k % 3) - 1);
    }
    ocp.set_problem(pb);
    const Eigen::VectorXd U = random_inputs(p, rng);
    ocp.evaluate(U);
    EXPECT_NEAR(ocp.cost(), testing::cost_value(p, pb, U), 1e-11 * (1 + ocp.cost()));
    const Eigen::VectorXd all = testing::constraint_values(p, pb, U);
    for (int i = 0; i < ocp.num_constraints(); ++i) {
      const ObstacleConstraint& oc = ocp.constraint(i);
      EXPECT_NEAR(ocp.constraints()(i), all((oc.stage - 1) * pb.num_obstacles + oc.obstacle), 1e-12);
    }
  }
}

TEST(NmpcOcp, ReachabilityPruningDropsOnlyConstraintsNoBoundedInputCanViolate) {
  Params p;
  p.max_obstacles = 8;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  CondensedOcp ocp(p);
  int dropped = 0, kept = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Problem pb = random_problem(p, rng, 0);
    std::vector<Eigen::Vector2d> pos, vel;
    for (int j = 0; j < 8; ++j) {
      pos.emplace_back(pb.x0(0) + 3 * uni(rng), pb.x0(1) + 3 * uni(rng));
      vel.emplace_back(uni(rng), uni(rng));
    }
    pb.set_obstacles_constant_velocity(8, pos.data(), vel.data(), p.horizon, p.sample_time);
    ocp.set_problem(pb);
    std::vector<bool> listed(static_cast<std::size_t>(p.horizon * 8), false);
    for (int i = 0; i < ocp.num_constraints(); ++i) {
      listed[static_cast<std::size_t>((ocp.constraint(i).stage - 1) * 8 + ocp.constraint(i).obstacle)] = true;
    }
    // Extreme inputs (full speed, full turn, bang-bang) and random ones.
    for (int u_trial = 0; u_trial < 20; ++u_trial) {
      Eigen::VectorXd U = random_inputs(p, rng);
      if (u_trial < 4) {
        for (int k = 0; k < p.horizon; ++k) {
          U.segment<2>(2 * k) << ((u_trial & 1) ? 1 : -1) * p.u_max, ((u_trial & 2) ? 1 : -1) * p.r_max * (k % 2);
        }
      }
      const Eigen::VectorXd c = testing::constraint_values(p, pb, U);
      for (int i = 0; i < c.size(); ++i) {
        if (!listed[static_cast<std::size_t>(i)]) {
          EXPECT_GT(c(i), 0.0);
        }
      }
    }
    for (bool l : listed) (l ? kept : dropped) += 1;
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(kept, 0);
}

TEST(NmpcOcp, GaussNewtonHessianIsTheExactHessianAtZeroResidual) {
  // With the reference equal to the rollout of U* (and u_d = U*, u_prev = u*_0), all residuals vanish at U*, where
  // the Gauss-Newton Hessian equals the true Hessian of J: compare with central differences of the gradient.
  Params p;
  p.max_obstacles = 0;
  p.w_s = 0.0;  // a random U* is not smooth; the smoothing term is quadratic (its Hessian is exact anyway)
  std::mt19937 rng(6);
  CondensedOcp ocp(p);
  const Eigen::VectorXd Ustar = random_inputs(p, rng);
  Problem pb = random_problem(p, rng, 0);
  auto xs = testing::rollout(p, pb, Ustar.data());
  for (int k = 0; k <= p.horizon; ++k) {
    pb.x_ref[k] << xs[k].x, xs[k].y, xs[k].psi;
    if (k < p.horizon) pb.u_ref[k] = Ustar.segment<2>(2 * k);
  }
  pb.u_prev = Ustar.head<2>();
  ocp.set_problem(pb);
  ocp.linearize(Ustar);
  const Eigen::MatrixXd H = ocp.hessian();
  EXPECT_LT(ocp.gradient().lpNorm<Eigen::Infinity>(), 1e-12);
  Eigen::MatrixXd fd(H.rows(), H.cols());
  const double h = 1e-5;
  for (int i = 0; i < H.cols(); ++i) {
    Eigen::VectorXd up = Ustar, dn = Ustar;
    up(i) += h;
    dn(i) -= h;
    ocp.linearize(up);
    const Eigen::VectorXd gp = ocp.gradient();
    ocp.linearize(dn);
    fd.col(i) = (gp - ocp.gradient()) / (2 * h);
  }
  EXPECT_LT((H - fd).lpNorm<Eigen::Infinity>(), 1e-6 * (1 + H.lpNorm<Eigen::Infinity>()));
  EXPECT_LT((H - H.transpose()).lpNorm<Eigen::Infinity>(), 1e-12);
}

// Central differences of the gradient of the Lagrangian J - mu^T c (c the listed rows) at U.
Eigen::MatrixXd lagrangian_hessian_fd(CondensedOcp& ocp, const Eigen::VectorXd& U, const Eigen::VectorXd& mu) {
  const int n = static_cast<int>(U.size());
  Eigen::MatrixXd fd(n, n);
  const double h = 1e-6;
  auto gradient = [&](const Eigen::VectorXd& V) {
    ocp.linearize(V);
    Eigen::VectorXd g = ocp.gradient();
    if (ocp.num_constraints() > 0) g -= ocp.jacobian().transpose() * mu;
    return g;
  };
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd up = U, dn = U;
    up(i) += h;
    dn(i) -= h;
    fd.col(i) = (gradient(up) - gradient(dn)) / (2 * h);
  }
  return 0.5 * (fd + fd.transpose());
}

TEST(NmpcOcp, ExactHessianIsTheLagrangiansButForTheRowsOwnCurvature) {
  // Away from the reference (residuals of up to a metre) and with obstacle rows priced by multipliers, the QP's
  // Hessian with curvature weight 1 is the Hessian of J - mu^T c except for the rows' own curvature in position,
  // -2 mu_i dp_k^T dp_k, which is left out by design (ocp.h). Central differences of the gradient decide.
  Params p;
  p.max_obstacles = 3;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  CondensedOcp ocp(p);
  int exact = 0, with_rows = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Problem pb = random_problem(p, rng, 3);
    for (int k = 1; k <= p.horizon; ++k) pb.x_ref[k].head<2>() += Eigen::Vector2d(0.5, -0.5) * (trial % 3);
    ocp.set_problem(pb);
    const int m = ocp.num_constraints();
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(std::max(m, 1));
    for (int i = 0; i < m; ++i) mu(i) = 5.0 * uni(rng);
    ocp.set_row_multipliers(mu.head(m));
    const Eigen::VectorXd U = random_inputs(p, rng);  // strictly inside the bounds: no input is held
    ocp.linearize(U);
    const Eigen::MatrixXd H = ocp.hessian();
    const double theta = ocp.curvature_weight();
    const Eigen::MatrixXd St = ocp.state_sensitivities();
    Eigen::MatrixXd expected = lagrangian_hessian_fd(ocp, U, mu.head(m));
    for (int i = 0; i < m; ++i) {
      const int c = 3 * (ocp.constraint(i).stage - 1);
      expected += 2.0 * mu(i) * (St.col(c) * St.col(c).transpose() + St.col(c + 1) * St.col(c + 1).transpose());
    }
    if (theta != 1.0) continue;  // convexified: the next test
    ++exact;
    with_rows += m > 0;
    EXPECT_LT((H - expected).lpNorm<Eigen::Infinity>(), 1e-6 * (1 + H.lpNorm<Eigen::Infinity>())) << trial;
    EXPECT_EQ((H - H.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
  }
  EXPECT_GE(exact, 10);
  EXPECT_GT(with_rows, 0);
}

TEST(NmpcOcp, ConvexifiedHessianStaysPositiveDefiniteFarFromTheReference) {
  // From 10 m off the reference with the inputs at their bounds (the exp1/exp3 start) the exact Hessian is
  // indefinite; what the QP gets is H_GN + theta C with theta < 1 where needed, never less than kHessianMargin
  // H_GN, and Gauss-Newton's rows for the inputs the gradient holds at a bound.
  Params p;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  CondensedOcp ocp(p);
  Params gn_params = p;
  gn_params.hessian = HessianKind::kGaussNewton;
  CondensedOcp gn(gn_params);
  int reduced = 0, held_rows_checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Problem pb = random_problem(p, rng, 0);
    const Eigen::Vector2d offset(10.0 * uni(rng), 10.0 * uni(rng));
    for (int k = 0; k <= p.horizon; ++k) pb.x_ref[k].head<2>() += offset;
    Eigen::VectorXd U = random_inputs(p, rng);
    for (int i = 0; i < U.size(); ++i) {
      if (trial % 2 == 0 && uni(rng) > 0.0) U(i) = (i % 2 == 0 ? p.u_max : p.r_max) * (uni(rng) > 0.0 ? 1.0 : -1.0);
    }
    ocp.set_problem(pb);
    gn.set_problem(pb);
    ocp.linearize(U);
    gn.linearize(U);
    const double theta = ocp.curvature_weight();
    reduced += theta < 1.0;
    const Eigen::MatrixXd margin = ocp.hessian() - CondensedOcp::kHessianMargin * gn.hessian();
    Eigen::LLT<Eigen::MatrixXd> llt(margin);
    EXPECT_EQ(llt.info(), Eigen::Success) << "trial " << trial << " theta " << theta;
    for (int i = 0; i < U.size(); ++i) {
      const double bound = (i % 2 == 0) ? p.u_max : p.r_max;
      if (std::abs(U(i)) == bound && ocp.gradient()(i) * U(i) < 0.0) {
        EXPECT_EQ((ocp.hessian().row(i) - gn.hessian().row(i)).lpNorm<Eigen::Infinity>(), 0.0);
        ++held_rows_checked;
      }
    }
  }
  EXPECT_GT(reduced, 0);  // the convexification was needed
  EXPECT_GT(held_rows_checked, 0);
  RecordProperty("calls_with_reduced_curvature_weight", reduced);
}

}  // namespace
}  // namespace trellis::nmpc
