#pragma once
// Ipopt (COIN-OR, Debian coinor-libipopt-dev) as the trusted reference solver of the tests: a dense NLP adaptor,
// a QP front end for nmpc::QpSolver's problem class, and the OCP (hard or L1-soft obstacle constraints) with
// derivatives from tests/nmpc/reference.h.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "blocks/controller/nmpc/params.h"
#include "blocks/controller/nmpc/problem.h"

namespace trellis::nmpc::testing {

struct DenseNlp {
  int n = 0, m = 0;
  std::vector<double> x_lower, x_upper, g_lower, g_upper, x_start;
  std::function<double(const double*)> f;
  std::function<void(const double*, double*)> grad;              // n
  std::function<void(const double*, double*)> g;                 // m
  std::function<void(const double*, double*)> jac;               // m x n, row-major
  // Optional exact Hessian of obj_factor f + sum lambda_i g_i, n x n row-major; else L-BFGS.
  std::function<void(const double*, double, const double*, double*)> hess;
  bool linear_constraints = false;
  bool quadratic_objective = false;
};

struct IpoptResult {
  bool ok = false;
  int status = 0;
  int iterations = 0;
  double objective = 0.0;
  Eigen::VectorXd x, z_lower, z_upper, lambda;
};

IpoptResult solve_ipopt(const DenseNlp& nlp, double tolerance);

// min 1/2 d'Hd + g'd + penalty 1's  s.t. lower <= d <= upper, A d + s >= b, s >= 0 (the class nmpc::QpSolver solves).
IpoptResult solve_qp_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                           double penalty, double tolerance = 1e-11);

// The OCP over U (2N) from start U0. hard: c_i >= 0 for all pairs. soft: extra variables s >= 0 per pair,
// c_i + s_i >= 0, objective J + obstacle_penalty sum s (x = [U; s]).
IpoptResult solve_ocp_ipopt(const Params& p, const Problem& pb, const Eigen::VectorXd& U0, bool soft,
                            double tolerance = 1e-10);

}  // namespace trellis::nmpc::testing
