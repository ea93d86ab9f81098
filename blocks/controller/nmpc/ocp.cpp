#include "blocks/controller/nmpc/ocp.h"

#include <algorithm>
#include <cmath>

namespace trellis::nmpc {
namespace {

// 1 if |v_k - v_{k-1}| <= max_d T_s can be violated by inputs within |v| <= bound (else the row is dropped).
int rate_row_binds(double max_d, double bound, double ts) { return max_d > 0.0 && 2.0 * bound > max_d * ts ? 1 : 0; }

}  // namespace

CondensedOcp::CondensedOcp(const Params& params)
    : p_(params),
      model_(params.sample_time, params.substeps),
      N_(params.horizon),
      n_(2 * params.horizon),
      rate_axes_{rate_row_binds(params.max_du, params.u_max, params.sample_time),
                 rate_row_binds(params.max_dr, params.r_max, params.sample_time)},
      m_rate_(2 * params.horizon * (rate_axes_[0] + rate_axes_[1])),
      m_max_(params.horizon * params.max_obstacles + m_rate_) {
  x0_.setZero();
  x_ref_.setZero(3, N_ + 1);
  u_ref_.setZero(2, N_);
  u_prev_.setZero();
  obs_.setZero(2, std::max(m_max_, 1));
  list_.resize(static_cast<std::size_t>(std::max(m_max_, 1)));
  X_.setZero(3, N_ + 1);
  c_.setZero(std::max(m_max_, 1));
  mu_.setZero(std::max(m_max_, 1));
  grad_.setZero(n_);
  hess_.setZero(n_, n_);
  jac_.setZero(std::max(m_max_, 1), n_);
  St_.setZero(n_, 3 * N_);
  res_.setZero(3 * N_);
  curv_.setZero(n_, n_);
  trial_.setZero(n_, n_);
  psi_coef_.setZero(N_ + 1);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n_);

  // Constant input part of the Hessian: 2 diag(w_u, w_r) per stage + 2 w_s D^T D, D the first difference with
  // u_{-1} fixed (block tridiagonal: 2 on the diagonal except 1 for the last stage, -1 off the diagonal).
  hess_in_.setZero(n_, n_);
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < 2; ++i) {
      const int a = 2 * k + i;
      const double w = (i == 0) ? p_.w_u : p_.w_r;
      hess_in_(a, a) = 2.0 * w + 2.0 * p_.w_s * ((k + 1 < N_) ? 2.0 : 1.0);
      if (k + 1 < N_) {
        hess_in_(a, a + 2) = -2.0 * p_.w_s;
        hess_in_(a + 2, a) = -2.0 * p_.w_s;
      }
    }
  }
}

void CondensedOcp::set_problem(const Problem& problem) {
  x0_ = problem.x0;
  for (int k = 0; k <= N_; ++k) x_ref_.col(k) = problem.x_ref[static_cast<std::size_t>(k)];
  for (int k = 0; k < N_; ++k) u_ref_.col(k) = problem.u_ref[static_cast<std::size_t>(k)];
  u_prev_ = problem.u_prev;

  // Constraint list with reachability pruning; stage-major so that rows of early stages come first.
  mu_.setZero();
  m_ = 0;
  const int count = std::clamp(problem.num_obstacles, 0, p_.max_obstacles);
  const Eigen::Vector2d p0 = x0_.head<2>();
  for (int k = 1; k <= N_; ++k) {
    const double reach = p_.r_safe + k * p_.sample_time * p_.u_max + 1e-9;
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector2d& o = problem.obstacles[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      if ((p0 - o).norm() < reach) {
        list_[static_cast<std::size_t>(m_)] = {k, j};
        obs_.col(m_) = o;
        ++m_;
      }
    }
  }
  m_obs_ = m_;
  m_ += m_rate_;
}

void CondensedOcp::set_row_multipliers(const Eigen::Ref<const Eigen::VectorXd>& multipliers) {
  mu_.head(m_) = multipliers.head(m_);
}

void CondensedOcp::rollout_cost(const Eigen::VectorXd& U, bool derivatives) {
  X_.col(0) = x0_;
  double state_cost = 0.0;
  IntervalJacobians jac;
  for (int k = 0; k < N_; ++k) {
    const Eigen::Vector2d uk = U.segment<2>(2 * k);
    if (derivatives) {
      X_.col(k + 1) = model_.step(X_.col(k), uk, jac);
      // d x_{k+1}/dU = d x_k/dU + a d psi_k/dU (only the first 2k entries are non-zero) + B_k at inputs 2k, 2k+1.
      const int c = 3 * k;
      if (k > 0) {
        const auto prev = St_.middleCols(c - 3, 3).topRows(2 * k);
        St_.col(c).head(2 * k) = prev.col(0) + jac.dp_dpsi(0) * prev.col(2);
        St_.col(c + 1).head(2 * k) = prev.col(1) + jac.dp_dpsi(1) * prev.col(2);
        St_.col(c + 2).head(2 * k) = prev.col(2);
      }
      St_.block<2, 3>(2 * k, c) = jac.B.transpose();
    } else {
      X_.col(k + 1) = model_.step(X_.col(k), uk);
    }
    const Eigen::Vector3d& xk = X_.col(k + 1);
    const Eigen::Vector3d& xd = x_ref_.col(k + 1);
    const double ex = xk(0) - xd(0), ey = xk(1) - xd(1), epsi = xk(2) - xd(2);
    const double sh = std::sin(0.5 * epsi);
    state_cost += p_.w_x * ex * ex + p_.w_y * ey * ey + 4.0 * p_.w_psi * sh * sh;
    if (derivatives) {
      // gradient factors: dJ/dx_k = 2 [w_x ex, w_y ey, w_psi sin(epsi)]
      res_(3 * k) = 2.0 * p_.w_x * ex;
      res_(3 * k + 1) = 2.0 * p_.w_y * ey;
      res_(3 * k + 2) = 2.0 * p_.w_psi * std::sin(epsi);
    }
  }
  cost_ = state_cost;
  if (derivatives) {
    grad_.noalias() = St_ * res_;
    // Gauss-Newton: 2 sum_k S_k^T W S_k (the chord residual has a unit-norm Jacobian in psi, so its GN weight is
    // w_psi exactly).
    // Rank-one updates of the lower triangle: the columns of stage k+1 are zero beyond input 2k+1, which makes
    // this about 5x cheaper than the dense product S W S^T for N = 15.
    const double w2[3] = {2.0 * p_.w_x, 2.0 * p_.w_y, 2.0 * p_.w_psi};
    for (int c = 0; c < n_; ++c) hess_.col(c).tail(n_ - c) = hess_in_.col(c).tail(n_ - c);
    for (int k = 0; k < N_; ++k) {
      const int len = 2 * k + 2;
      for (int i = 0; i < 3; ++i) {
        const double* v = St_.col(3 * k + i).data();
        for (int c = 0; c < len; ++c) {
          const double f = w2[i] * v[c];
          if (f == 0.0) continue;
          double* hc = hess_.col(c).data();
          for (int r = c; r < len; ++r) hc[r] += f * v[r];
        }
      }
    }
    hess_.triangularView<Eigen::StrictlyUpper>() = hess_.transpose();
  }
}

void CondensedOcp::add_residual_curvature(const Eigen::VectorXd& U) {
  theta_ = 0.0;
  if (p_.hessian != HessianKind::kExact) return;
  // The exact Hessian of J = sum_k l_k(x_k(U)) + input terms is H_GN + C with
  //   C = sum_{k=0..N-1} G_k^T W_k G_k + sum_{k=1..N} 2 w_psi (cos e_psi,k - 1) g_k g_k^T,
  // W_k the curvature of the interval map k in (psi_k, u_k, r_k) weighted by the adjoint of its end position
  // lambda_{k+1} = sum_{j>k} dl_j/dp_j (the positions pass through every later interval with the identity);
  // for the Lagrangian J - mu^T c the rows add -mu_i dc_i/dp_j = -2 mu_i (p_j - o_i) to dl_j/dp_j,
  // G_k = d(psi_k, u_k, r_k)/dU and g_k = d psi_k / dU = T_s on r_0..r_{k-1}; the heading chord 4 w sin^2(e/2)
  // has curvature 2 w cos e where Gauss-Newton takes 2 w. Every row of G_k is a constant pattern, so C is
  // assembled in O(N^2): psi_coef_(k) collects the psi_k psi_k coefficients, and the r_j r_l entries are T_s^2
  // times their sum over k > max(j, l).
  curv_.setZero();
  psi_coef_.setZero();
  const double ts = p_.sample_time;
  Eigen::Vector2d lambda = Eigen::Vector2d::Zero();
  int row = m_obs_ - 1;  // obstacle rows are stage-major (the rate rows are linear: no curvature)
  for (int k = N_ - 1; k >= 0; --k) {
    lambda += res_.segment<2>(3 * k);  // dl_{k+1}/dp_{k+1} = 2 (w_x e_x, w_y e_y)
    for (; row >= 0 && list_[static_cast<std::size_t>(row)].stage == k + 1; --row) {
      lambda -= (2.0 * mu_(row)) * (X_.col(k + 1).head<2>() - obs_.col(row));  // -mu dc/dp_{k+1}
    }
    const double e = X_(2, k + 1) - x_ref_(2, k + 1);
    psi_coef_(k + 1) += 2.0 * p_.w_psi * (std::cos(e) - 1.0);
    const Eigen::Matrix3d W = model_.position_curvature(X_(2, k), U.segment<2>(2 * k), lambda);
    const int iu = 2 * k, ir = 2 * k + 1;
    curv_(iu, ir) += W(1, 2);
    curv_(ir, iu) += W(1, 2);
    curv_(ir, ir) += W(2, 2);
    if (k == 0) continue;  // psi_0 is fixed
    psi_coef_(k) += W(0, 0);
    for (int j = 0; j < k; ++j) {  // d psi_k / d r_j = T_s
      const int rj = 2 * j + 1;
      curv_(rj, iu) += ts * W(0, 1);
      curv_(iu, rj) += ts * W(0, 1);
      curv_(rj, ir) += ts * W(0, 2);
      curv_(ir, rj) += ts * W(0, 2);
    }
  }
  double tail = 0.0;  // sum_{k > m} psi_coef_(k), m = max(j, l)
  for (int m = N_ - 1; m >= 0; --m) {
    tail += psi_coef_(m + 1);
    const int rm = 2 * m + 1;
    for (int j = 0; j <= m; ++j) {
      const int rj = 2 * j + 1;
      curv_(rj, rm) += ts * ts * tail;
      if (j != m) curv_(rm, rj) += ts * ts * tail;
    }
  }
  // An input held at its bound by the gradient (at the bound, the descent direction -g pointing out) keeps its
  // Gauss-Newton rows: it does not move in the QP, so its curvature is immaterial there, while its part of C can
  // make the Hessian indefinite on directions the bounds exclude anyway (seen on the approach from far off, where
  // u and r sit at their bounds over most of the horizon). "At the bound" allows 1e-6 of it: the interior-point
  // QP leaves its steps that far inside.
  for (int i = 0; i < n_; ++i) {
    const double bound = (i % 2 == 0) ? p_.u_max : p_.r_max;
    if (std::abs(U(i)) >= (1.0 - 1e-6) * bound && grad_(i) * U(i) < 0.0) {
      curv_.row(i).setZero();
      curv_.col(i).setZero();
    }
  }
  // Largest theta that keeps the QP convex with a margin: (1 - margin) H_GN + theta C positive definite.
  for (double theta = 1.0; theta >= 0.1; theta *= 0.5) {
    trial_ = (1.0 - kHessianMargin) * hess_ + theta * curv_;
    llt_.compute(trial_);
    if (llt_.info() == Eigen::Success) {
      theta_ = theta;
      hess_ += theta * curv_;
      return;
    }
  }
}

void CondensedOcp::input_terms(const Eigen::VectorXd& U, bool derivatives) {
  double input_cost = 0.0;
  for (int k = 0; k < N_; ++k) {
    const Eigen::Vector2d uk = U.segment<2>(2 * k);
    const Eigen::Vector2d prev = (k == 0) ? u_prev_ : Eigen::Vector2d(U.segment<2>(2 * k - 2));
    const Eigen::Vector2d ev = uk - u_ref_.col(k);
    const Eigen::Vector2d es = uk - prev;
    input_cost += p_.w_u * ev(0) * ev(0) + p_.w_r * ev(1) * ev(1) + p_.w_s * es.squaredNorm();
    if (derivatives) {
      grad_(2 * k) += 2.0 * p_.w_u * ev(0) + 2.0 * p_.w_s * es(0);
      grad_(2 * k + 1) += 2.0 * p_.w_r * ev(1) + 2.0 * p_.w_s * es(1);
      if (k > 0) grad_.segment<2>(2 * k - 2) -= 2.0 * p_.w_s * es;
    }
  }
  cost_ += input_cost;
}

void CondensedOcp::constraint_terms(bool derivatives) {
  const double r2 = p_.r_safe * p_.r_safe;
  double viol_sum = 0.0;
  double max_def = 0.0;
  for (int i = 0; i < m_obs_; ++i) {
    const int k = list_[static_cast<std::size_t>(i)].stage;
    const Eigen::Vector2d d = X_.col(k).head<2>() - obs_.col(i);
    const double d2 = d.squaredNorm();
    c_(i) = d2 - r2;
    if (c_(i) < 0.0) viol_sum -= c_(i);
    max_def = std::max(max_def, p_.r_safe - std::sqrt(d2));
    if (derivatives) {
      const int col = 3 * (k - 1);
      // Only inputs 0..2k-1 influence p_k.
      jac_.row(i).head(2 * k) =
          (2.0 * d(0)) * St_.col(col).head(2 * k).transpose() + (2.0 * d(1)) * St_.col(col + 1).head(2 * k).transpose();
      jac_.row(i).tail(n_ - 2 * k).setZero();
    }
  }
  penalty_term_ = p_.obstacle_penalty * viol_sum;
  max_violation_ = max_def;
}

void CondensedOcp::rate_terms(const Eigen::VectorXd& U, bool derivatives) {
  const double limits[2] = {p_.max_du * p_.sample_time, p_.max_dr * p_.sample_time};
  double viol_sum = 0.0;
  int i = m_obs_;
  for (int a = 0; a < 2; ++a) {
    if (rate_axes_[a] == 0) continue;
    for (int k = 0; k < N_; ++k) {
      const double prev = (k == 0) ? u_prev_(a) : U(2 * (k - 1) + a);
      const double change = U(2 * k + a) - prev;
      for (const double side : {-1.0, 1.0}) {  // limit - change >= 0, limit + change >= 0
        c_(i) = limits[a] + side * change;
        if (c_(i) < 0.0) viol_sum -= c_(i);
        if (derivatives) {
          jac_.row(i).setZero();
          jac_(i, 2 * k + a) = side;
          if (k > 0) jac_(i, 2 * (k - 1) + a) = -side;
        }
        ++i;
      }
    }
  }
  penalty_term_ += p_.obstacle_penalty * viol_sum;
}

double CondensedOcp::evaluate(const Eigen::VectorXd& U) {
  rollout_cost(U, false);
  input_terms(U, false);
  constraint_terms(false);
  rate_terms(U, false);
  return merit();
}

double CondensedOcp::linearize(const Eigen::VectorXd& U) {
  rollout_cost(U, true);
  input_terms(U, true);
  constraint_terms(true);
  rate_terms(U, true);
  add_residual_curvature(U);  // after the gradient is complete: it tells which bounds hold
  return merit();
}

}  // namespace trellis::nmpc
