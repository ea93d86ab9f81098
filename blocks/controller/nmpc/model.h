#pragma once
// Unicycle kinematics (paper Eqs. (1)-(3)): x' = u cos(psi), y' = u sin(psi), psi' = r, integrated over one
// control interval T_s by N_sub classical RK4 sub-steps with the input held constant (zero-order hold).
//
// Because psi' = r does not depend on the state, every RK4 stage of every sub-step evaluates cos/sin at one of the
// angles psi + i * h r / 2, i = 0..2 N_sub (h = T_s / N_sub), and the composed map is exactly
//   x+ = x + (h/6) u sum_i w_i cos(psi + i h r / 2),  y+ = y + (h/6) u sum_i w_i sin(...),  psi+ = psi + T_s r,
// with w = 1, 4, 2, 4, 2, ..., 4, 1. This file evaluates that closed form (bit-for-bit the RK4 map up to rounding;
// tests/nmpc/model_test.cpp compares it with a textbook RK4 loop) and its exact Jacobians.

#include <Eigen/Core>

namespace trellis::nmpc {

struct IntervalJacobians {
  // d x+ / d x = I + a e_psi^T, so only a = d(x+, y+)/d psi is stored.
  Eigen::Vector2d dp_dpsi;
  // d x+ / d [u, r]
  Eigen::Matrix<double, 3, 2> B;
};

class UnicycleRk4 {
 public:
  UnicycleRk4(double sample_time, int substeps);

  double sample_time() const { return ts_; }
  int substeps() const { return nsub_; }

  // x+ = F(x, u).
  Eigen::Vector3d step(const Eigen::Vector3d& x, const Eigen::Vector2d& u) const;
  // x+ = F(x, u) and its Jacobians.
  Eigen::Vector3d step(const Eigen::Vector3d& x, const Eigen::Vector2d& u, IntervalJacobians& jac) const;

  // Second derivatives of lambda^T (x+, y+) with respect to (psi, u, r), the only variables the map is nonlinear
  // in (psi+ is linear): the curvature an exact Hessian of the condensed cost needs, lambda being the adjoint of
  // the interval's end position (docs/nmpc.md, 3.1).
  Eigen::Matrix3d position_curvature(double psi, const Eigen::Vector2d& u, const Eigen::Vector2d& lambda) const;

  // Full Jacobian d x+ / d x (3x3), assembled from IntervalJacobians.
  static Eigen::Matrix3d state_jacobian(const IntervalJacobians& jac);
  // The exact solution of (1)-(3) after tau >= 0 under the constant input u: an arc of radius u / r (a straight
  // line for r = 0). The state the robot reaches while its base still holds a command the solver cannot change.
  static Eigen::Vector3d held(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double tau);

 private:
  double ts_;
  int nsub_;
  double h_;
};

}  // namespace trellis::nmpc
