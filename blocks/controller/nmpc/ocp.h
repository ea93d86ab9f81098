#pragma once
// The condensed (single-shooting) OCP of Eqs. (44)-(46) as implemented, over U = [u_0, r_0, ..., u_{N-1}, r_{N-1}]:
//
//   J(U) = sum_{k=1..N}   w_x (x_k - x_d,k)^2 + w_y (y_k - y_d,k)^2 + w_psi 4 sin^2((psi_k - psi_d,k) / 2)
//        + sum_{k=0..N-1} w_u (u_k - u_d,k)^2 + w_r (r_k - r_d,k)^2 + w_s ||u_k - u_{k-1}||^2,  u_{-1} = u_prev
//   c_i(U) = ||p_k(U) - p_o,k,j||^2 - r_safe^2 >= 0   for the listed (stage k in 1..N, obstacle j) pairs
//   |u_k| <= u_max, |r_k| <= r_max
//   max_du T_s -+ (u_k - u_{k-1}) >= 0, max_dr T_s -+ (r_k - r_{k-1}) >= 0   (the base's rate limits, if set)
//
// with x_k(U) the RK4 rollout from x_0. The heading term is the squared chord between the unit heading vectors,
// (cos psi - cos psi_d)^2 + (sin psi - sin psi_d)^2 = 4 sin^2(e/2): smooth, 2 pi-periodic, = e^2 + O(e^4).
// Constraint pairs are kept only if the obstacle is reachable: ||p_0 - p_o,k,j|| < r_safe + k T_s u_max. A dropped
// pair is strictly satisfied by every U within the bounds (||p_k - p_0|| <= k T_s u_max for RK4), so dropping it
// changes nothing. The rate rows follow the obstacle rows, k = 0..N-1, on an axis only if its limit can bind
// (2 bound > max_d T_s). The merit (and soft objective) is phi(U) = J(U) + penalty * sum_i max(0, -c_i(U)) over
// all rows.

#include <cstddef>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "blocks/controller/nmpc/model.h"
#include "blocks/controller/nmpc/params.h"
#include "blocks/controller/nmpc/problem.h"

namespace trellis::nmpc {

struct ObstacleConstraint {
  int stage = 0;     // k in 1..N
  int obstacle = 0;  // j in 0..num_obstacles-1
};

class CondensedOcp {
 public:
  explicit CondensedOcp(const Params& params);  // params must be valid; allocates all workspace

  int horizon() const { return N_; }
  int num_inputs() const { return n_; }
  int max_constraints() const { return m_max_; }  // obstacle and rate rows
  const Params& params() const { return p_; }
  const UnicycleRk4& model() const { return model_; }

  // Takes x0, references, u_prev and obstacles, and builds the constraint list. The problem must be finite.
  void set_problem(const Problem& problem);

  // Multipliers of the constraint rows (>= 0, one per row of the current list) whose curvature through the
  // dynamics enters the next linearize()'s Hessian; set_problem() clears them.
  void set_row_multipliers(const Eigen::Ref<const Eigen::VectorXd>& multipliers);

  // Value only: rollout, cost, constraints. Returns the merit.
  double evaluate(const Eigen::VectorXd& U);
  // Value plus cost gradient, the QP's Hessian of J (Params::hessian), constraint Jacobian. Returns the merit.
  double linearize(const Eigen::VectorXd& U);

  double cost() const { return cost_; }
  double penalty_term() const { return penalty_term_; }  // penalty * sum max(0, -c_i)
  double merit() const { return cost_ + penalty_term_; }
  double max_violation() const { return max_violation_; }  // max_i (r_safe - ||p_k - p_o||)^+ [m]

  const Eigen::VectorXd& gradient() const { return grad_; }
  // The QP's Hessian: H_GN + theta C, with C the residual curvature of the Lagrangian J - mu^T c (second
  // derivatives of the rollout weighted by the adjoints of the cost and of the rows' multipliers mu, and the
  // heading chord's curvature; the rows' own curvature in position, -2 mu dp^T dp, is left out: it is negative
  // semidefinite, the non-convexity of avoidance, and a QP cannot take it) and theta = curvature_weight() the largest
  // of 1, 1/2, 1/4, 1/8, 0 for which H_GN + theta C >= kHessianMargin H_GN (positive definite with a margin).
  // theta = 1 is the exact Hessian of J; theta = 0 (always for HessianKind::kGaussNewton) is Gauss-Newton.
  const Eigen::MatrixXd& hessian() const { return hess_; }
  double curvature_weight() const { return theta_; }
  static constexpr double kHessianMargin = 1e-2;
  int num_constraints() const { return m_; }  // all rows: the obstacle rows first, then the rate rows
  int num_obstacle_constraints() const { return m_obs_; }
  auto constraints() const { return c_.head(m_); }
  auto jacobian() const { return jac_.topRows(m_); }
  // The obstacle row i < num_obstacle_constraints().
  const ObstacleConstraint& constraint(int i) const { return list_[static_cast<std::size_t>(i)]; }

  const Eigen::Matrix3Xd& states() const { return X_; }  // 3 x (N+1), column k = x_k
  // Column 3(k-1)+i = d x_k[i] / dU, k = 1..N (after linearize).
  const Eigen::MatrixXd& state_sensitivities() const { return St_; }

 private:
  void rollout_cost(const Eigen::VectorXd& U, bool derivatives);
  void input_terms(const Eigen::VectorXd& U, bool derivatives);
  void constraint_terms(bool derivatives);
  // The rate rows after the obstacle rows (their Jacobian is constant: +-1 at u_k and u_{k-1}).
  void rate_terms(const Eigen::VectorXd& U, bool derivatives);
  // Adds theta C to hess_ (the Gauss-Newton Hessian on entry), theta as documented at hessian().
  void add_residual_curvature(const Eigen::VectorXd& U);

  Params p_;
  UnicycleRk4 model_;
  int N_, n_;
  int rate_axes_[2] = {0, 0};  // 1 if the rate limit of u (0), r (1) can bind: 2 bound > max_d T_s
  int m_rate_;                 // 2 N per such axis
  int m_max_;
  int m_obs_ = 0, m_ = 0;

  // Problem data.
  Eigen::Vector3d x0_;
  Eigen::Matrix3Xd x_ref_;   // 3 x (N+1)
  Eigen::Matrix2Xd u_ref_;   // 2 x N
  Eigen::Vector2d u_prev_;
  Eigen::Matrix2Xd obs_;     // 2 x m_max: obstacle centre of each listed constraint
  std::vector<ObstacleConstraint> list_;  // sized m_max at construction

  // Evaluation.
  Eigen::Matrix3Xd X_;
  double cost_ = 0.0, penalty_term_ = 0.0, max_violation_ = 0.0;
  Eigen::VectorXd c_;        // m_max
  Eigen::VectorXd mu_;       // m_max, row multipliers for the Hessian
  Eigen::VectorXd grad_;     // n
  Eigen::MatrixXd hess_;     // n x n
  Eigen::MatrixXd hess_in_;  // n x n, constant input part
  Eigen::MatrixXd jac_;      // m_max x n
  Eigen::MatrixXd St_;       // n x 3N
  Eigen::VectorXd res_;      // 3N weighted state residual derivative factors
  Eigen::MatrixXd curv_;     // n x n, C of hessian()
  Eigen::MatrixXd trial_;    // n x n, the positive-definiteness test matrix
  Eigen::VectorXd psi_coef_; // N + 1: d^2 J / d psi_k^2 beyond Gauss-Newton, k = 0..N
  Eigen::LLT<Eigen::MatrixXd> llt_;
  double theta_ = 0.0;
};

}  // namespace trellis::nmpc
