#include "blocks/controller/nmpc/qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trellis::nmpc {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kTimeout: return "timeout";
    case QpStatus::kNumericalFailure: return "numerical_failure";
  }
  return "?";
}

namespace {

// Largest alpha in (0, 1] with x + alpha dx >= 0 (x > 0).
double step_to_boundary(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& dx,
                        double alpha) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (dx(i) < 0.0) alpha = std::min(alpha, -x(i) / dx(i));
  }
  return alpha;
}

double complementarity(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& l,
                       const Eigen::Ref<const Eigen::VectorXd>& dt, const Eigen::Ref<const Eigen::VectorXd>& dl,
                       double alpha) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) sum += (t(i) + alpha * dt(i)) * (l(i) + alpha * dl(i));
  return sum;
}

}  // namespace

QpSolver::QpSolver(int n, int m_max) : n_(n), m_max_(m_max), llt_(n) {
  const int m = std::max(m_max, 1);
  for (Eigen::VectorXd* v : {&d_, &tl_, &tu_, &ll_, &lu_, &rd_, &rl_, &ru_, &cl_, &cu_, &dd_, &bak_dd_, &dtl_, &dtu_, &dll_,
                             &dlu_, &add_tl_, &add_tu_, &add_ll_, &add_lu_, &Dl_, &Du_, &rhs_, &wrk_n_}) {
    v->setZero(n);
  }
  for (Eigen::VectorXd* v : {&s_, &ta_, &la_, &ls_, &rs_, &ra_, &ca_, &cs_, &ds_, &dta_, &dla_, &dls_, &add_s_,
                             &add_ta_, &add_la_, &add_ls_, &Da_, &Ds_, &Dt_, &q_, &pa_, &wrk_m_}) {
    v->setZero(m);
  }
  At_.setZero(n, m);
  support_.assign(static_cast<std::size_t>(m), 0);
  M_.setZero(n, n);
}

void QpSolver::residuals(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b, double penalty) {
  rd_.noalias() = H * d_;
  rd_ += g - ll_ + lu_;
  rl_ = d_ - lower - tl_;
  ru_ = upper - d_ - tu_;
  if (m_ > 0) {
    rd_.noalias() -= A.transpose() * la_.head(m_);
    rs_.head(m_) = (penalty - la_.head(m_).array() - ls_.head(m_).array()).matrix();
    ra_.head(m_).noalias() = A * d_;
    ra_.head(m_) += s_.head(m_) - b - ta_.head(m_);
  }
}

bool QpSolver::factor(const Eigen::MatrixXd& H, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  Dl_ = ll_.cwiseQuotient(tl_);
  Du_ = lu_.cwiseQuotient(tu_);
  (void)A;  // its rows are in At_ (contiguous, with their supports)
  // Lower triangle of M = H + D_box + sum_i Dt_i a_i a_i^T; a_i is zero beyond support_[i] (rows of early stages
  // touch early inputs only), which the rank-one updates exploit.
  for (int c = 0; c < n_; ++c) {
    M_.col(c).tail(n_ - c) = H.col(c).tail(n_ - c);
    M_(c, c) += Dl_(c) + Du_(c);
  }
  if (m_ > 0) {
    auto Da = Da_.head(m_);
    auto Ds = Ds_.head(m_);
    auto Dt = Dt_.head(m_);
    Da = la_.head(m_).cwiseQuotient(ta_.head(m_));
    Ds = ls_.head(m_).cwiseQuotient(s_.head(m_));
    Dt = (Da.array() * Ds.array() / (Da.array() + Ds.array())).matrix();
    for (int i = 0; i < m_; ++i) {
      const int len = support_[static_cast<std::size_t>(i)];
      const double* a = At_.col(i).data();
      for (int c = 0; c < len; ++c) {
        const double f = Dt(i) * a[c];
        if (f == 0.0) continue;
        double* mc = M_.col(c).data();
        for (int r = c; r < len; ++r) mc[r] += f * a[r];
      }
    }
  }
  llt_.compute(M_);  // reads the lower triangle only
  return llt_.info() == Eigen::Success;
}

void QpSolver::direction(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  // p_l = (c_l + ll r_l) / tl, p_u = (c_u + lu r_u) / tu  (stored in dll_/dlu_ temporarily as -p).
  wrk_n_ = (cl_.array() + ll_.array() * rl_.array()) / tl_.array();  // p_l
  rhs_ = -rd_ - wrk_n_;
  dll_ = -wrk_n_;                                                     // -p_l (completed below)
  wrk_n_ = (cu_.array() + lu_.array() * ru_.array()) / tu_.array();  // p_u
  rhs_ += wrk_n_;
  dlu_ = -wrk_n_;
  if (m_ > 0) {
    auto pa = pa_.head(m_);
    auto q = q_.head(m_);
    auto Da = Da_.head(m_);
    auto Ds = Ds_.head(m_);
    pa = ((ca_.head(m_).array() + la_.head(m_).array() * ra_.head(m_).array()) / ta_.head(m_).array()).matrix();
    const auto ps = cs_.head(m_).array() / s_.head(m_).array();
    q = ((-rs_.head(m_).array() - pa.array() - ps) / (Da.array() + Ds.array())).matrix();
    wrk_m_.head(m_) = pa + Da.cwiseProduct(q);
    rhs_.noalias() -= A.transpose() * wrk_m_.head(m_);
  }
  dd_ = llt_.solve(rhs_);
  dtl_ = dd_ + rl_;
  dtu_ = ru_ - dd_;
  dll_ -= Dl_.cwiseProduct(dd_);
  dlu_ += Du_.cwiseProduct(dd_);
  if (m_ > 0) {
    auto Da = Da_.head(m_);
    auto Ds = Ds_.head(m_);
    auto Ad = wrk_m_.head(m_);
    Ad.noalias() = A * dd_;
    ds_.head(m_) = q_.head(m_) - (Da.array() / (Da.array() + Ds.array()) * Ad.array()).matrix();
    dta_.head(m_) = Ad + ds_.head(m_) + ra_.head(m_);
    dla_.head(m_) = -pa_.head(m_) - Da.cwiseProduct(Ad + ds_.head(m_));
    dls_.head(m_) = (-(cs_.head(m_).array() / s_.head(m_).array()) - Ds.array() * ds_.head(m_).array()).matrix();
  }
}

void QpSolver::centrality(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& l,
                          const Eigen::Ref<const Eigen::VectorXd>& dt, const Eigen::Ref<const Eigen::VectorXd>& dl,
                          Eigen::Ref<Eigen::VectorXd> c, double alpha, double lo, double hi) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double v = (t(i) + alpha * dt(i)) * (l(i) + alpha * dl(i));
    double corr = 0.0;
    if (v < lo) {
      corr = lo - v;
    } else if (v > hi) {
      corr = std::max(hi - v, -hi);
    }
    c(i) -= corr;
  }
}

void QpSolver::save_direction() {
  bak_dd_ = dd_;
  add_tl_ = dtl_;
  add_tu_ = dtu_;
  add_ll_ = dll_;
  add_lu_ = dlu_;
  if (m_ > 0) {
    add_s_.head(m_) = ds_.head(m_);
    add_ta_.head(m_) = dta_.head(m_);
    add_la_.head(m_) = dla_.head(m_);
    add_ls_.head(m_) = dls_.head(m_);
  }
}

void QpSolver::restore_direction() {
  dd_ = bak_dd_;
  dtl_ = add_tl_;
  dtu_ = add_tu_;
  dll_ = add_ll_;
  dlu_ = add_lu_;
  if (m_ > 0) {
    ds_.head(m_) = add_s_.head(m_);
    dta_.head(m_) = add_ta_.head(m_);
    dla_.head(m_) = add_la_.head(m_);
    dls_.head(m_) = add_ls_.head(m_);
  }
}

bool QpSolver::centred(double alpha, double gamma) const {
  auto minmax = [alpha](const auto& t, const auto& l, const auto& dt, const auto& dl, double& lo, double& sum) {
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      const double v = (t(i) + alpha * dt(i)) * (l(i) + alpha * dl(i));
      lo = std::min(lo, v);
      sum += v;
    }
  };
  double lo = std::numeric_limits<double>::infinity(), sum = 0.0;
  minmax(tl_, ll_, dtl_, dll_, lo, sum);
  minmax(tu_, lu_, dtu_, dlu_, lo, sum);
  if (m_ > 0) {
    minmax(ta_.head(m_), la_.head(m_), dta_.head(m_), dla_.head(m_), lo, sum);
    minmax(s_.head(m_), ls_.head(m_), ds_.head(m_), dls_.head(m_), lo, sum);
  }
  return lo >= gamma * sum / (2.0 * n_ + 2.0 * m_);
}

double QpSolver::max_step() const {
  double a = 1.0;
  a = step_to_boundary(tl_, dtl_, a);
  a = step_to_boundary(tu_, dtu_, a);
  a = step_to_boundary(ll_, dll_, a);
  a = step_to_boundary(lu_, dlu_, a);
  if (m_ > 0) {
    a = step_to_boundary(s_.head(m_), ds_.head(m_), a);
    a = step_to_boundary(ta_.head(m_), dta_.head(m_), a);
    a = step_to_boundary(la_.head(m_), dla_.head(m_), a);
    a = step_to_boundary(ls_.head(m_), dls_.head(m_), a);
  }
  return a;
}

QpStatus QpSolver::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b, double penalty, const QpSettings& settings) {
  m_ = static_cast<int>(A.rows());
  iterations_ = 0;
  if (m_ > m_max_ || A.cols() != n_ || b.size() != m_ || H.rows() != n_ || g.size() != n_ ||
      !((upper - lower).minCoeff() > 0.0)) {
    m_ = 0;
    return QpStatus::kNumericalFailure;
  }
  // Rows, transposed into contiguous columns, and how many leading entries of each can be non-zero.
  for (int i = 0; i < m_; ++i) {
    At_.col(i) = A.row(i).transpose();
    int len = n_;
    while (len > 0 && At_(len - 1, i) == 0.0) --len;
    support_[static_cast<std::size_t>(i)] = len;
  }
  const double pairs = 2.0 * n_ + 2.0 * m_;

  // Starting point. First a centred point: d inside the box, box slacks exact, and per row s, ta with all products
  // equal to mu0 and no dual residual in la + ls = penalty.
  for (int i = 0; i < n_; ++i) {
    const double margin = 0.05 * (upper(i) - lower(i));
    d_(i) = std::clamp(0.0, lower(i) + margin, upper(i) - margin);
  }
  tl_ = d_ - lower;
  tu_ = upper - d_;
  double mu0 = settings.initial_mu;
  if (!(mu0 > 0.0)) {
    // Scale of the products t * lambda at the solution: gradient size times box half-width.
    mu0 = std::max(1.0, g.lpNorm<Eigen::Infinity>() * 0.5 * (upper - lower).mean());
  }
  ll_ = mu0 * tl_.cwiseInverse();
  lu_ = mu0 * tu_.cwiseInverse();
  if (m_ > 0) {
    auto v = wrk_m_.head(m_);
    v.noalias() = A * d_;
    v -= b;
    // Per row, s and ta = v + s with la = penalty s / (s + ta), ls = penalty ta / (s + ta): then la + ls = penalty
    // (no dual residual) and la ta = ls s = mu0, which fixes s as the positive root of
    // penalty s^2 + (penalty v - 2 mu0) s - mu0 v = 0.
    for (int i = 0; i < m_; ++i) {
      const double pv = penalty * v(i);
      s_(i) = (2.0 * mu0 - pv + std::sqrt(pv * pv + 4.0 * mu0 * mu0)) / (2.0 * penalty);
      ta_(i) = std::max(v(i) + s_(i), 1e-300);
      la_(i) = penalty * s_(i) / (s_(i) + ta_(i));
      ls_(i) = penalty * ta_(i) / (s_(i) + ta_(i));
    }
  }

  {
    // Mehrotra's starting point: take the affine-scaling step from the centred point above, then shift all slacks
    // and all multipliers up uniformly so that they are positive and the products balanced.
    residuals(H, g, lower, upper, A, b, penalty);
    if (!factor(H, A)) return QpStatus::kNumericalFailure;
    cl_ = tl_.cwiseProduct(ll_);
    cu_ = tu_.cwiseProduct(lu_);
    if (m_ > 0) {
      ca_.head(m_) = ta_.head(m_).cwiseProduct(la_.head(m_));
      cs_.head(m_) = s_.head(m_).cwiseProduct(ls_.head(m_));
    }
    direction(A);
    d_ += dd_;
    tl_ += dtl_;
    tu_ += dtu_;
    ll_ += dll_;
    lu_ += dlu_;
    if (m_ > 0) {
      s_.head(m_) += ds_.head(m_);
      ta_.head(m_) += dta_.head(m_);
      la_.head(m_) += dla_.head(m_);
      ls_.head(m_) += dls_.head(m_);
    }
    double pmin = std::min(tl_.minCoeff(), tu_.minCoeff());
    double dmin = std::min(ll_.minCoeff(), lu_.minCoeff());
    if (m_ > 0) {
      pmin = std::min({pmin, s_.head(m_).minCoeff(), ta_.head(m_).minCoeff()});
      dmin = std::min({dmin, la_.head(m_).minCoeff(), ls_.head(m_).minCoeff()});
    }
    const double dp = std::max(-1.5 * pmin, 0.0), dl = std::max(-1.5 * dmin, 0.0);
    tl_.array() += dp;
    tu_.array() += dp;
    ll_.array() += dl;
    lu_.array() += dl;
    if (m_ > 0) {
      s_.head(m_).array() += dp;
      ta_.head(m_).array() += dp;
      la_.head(m_).array() += dl;
      ls_.head(m_).array() += dl;
    }
    double prod = tl_.dot(ll_) + tu_.dot(lu_);
    double sum_p = tl_.sum() + tu_.sum(), sum_d = ll_.sum() + lu_.sum();
    if (m_ > 0) {
      prod += ta_.head(m_).dot(la_.head(m_)) + s_.head(m_).dot(ls_.head(m_));
      sum_p += ta_.head(m_).sum() + s_.head(m_).sum();
      sum_d += la_.head(m_).sum() + ls_.head(m_).sum();
    }
    const double ep = 0.5 * prod / sum_d + 1e-12, ed = 0.5 * prod / sum_p + 1e-12;
    tl_.array() += ep;
    tu_.array() += ep;
    ll_.array() += ed;
    lu_.array() += ed;
    if (m_ > 0) {
      s_.head(m_).array() += ep;
      ta_.head(m_).array() += ep;
      la_.head(m_).array() += ed;
      ls_.head(m_).array() += ed;
    }
  }
  // Neighbourhood of the central path kept by the step-length rule: at most the start's own spread.
  double gamma = 1e-2;
  {
    double lo = std::min(tl_.cwiseProduct(ll_).minCoeff(), tu_.cwiseProduct(lu_).minCoeff());
    double sum = tl_.dot(ll_) + tu_.dot(lu_);
    if (m_ > 0) {
      lo = std::min({lo, ta_.head(m_).cwiseProduct(la_.head(m_)).minCoeff(),
                     s_.head(m_).cwiseProduct(ls_.head(m_)).minCoeff()});
      sum += ta_.head(m_).dot(la_.head(m_)) + s_.head(m_).dot(ls_.head(m_));
    }
    gamma = std::min(gamma, 0.5 * lo / (sum / pairs));
  }

  const double tol = settings.tolerance;
  const double scale_s = 1.0 + penalty;
  const double scale_box = 1.0 + std::max(lower.lpNorm<Eigen::Infinity>(), upper.lpNorm<Eigen::Infinity>());
  const double scale_a = 1.0 + (m_ > 0 ? b.lpNorm<Eigen::Infinity>() : 0.0);
  const double g_norm = g.lpNorm<Eigen::Infinity>();

  QpStatus status = QpStatus::kMaxIterations;
  double mu_floor = 0.0;
  for (;;) {
    residuals(H, g, lower, upper, A, b, penalty);
    double mu = tl_.dot(ll_) + tu_.dot(lu_);
    if (m_ > 0) mu += ta_.head(m_).dot(la_.head(m_)) + s_.head(m_).dot(ls_.head(m_));
    mu /= pairs;
    // Dual residual relative to the size of the terms that make it (as Ipopt scales by the multipliers).
    wrk_n_.noalias() = H * d_;
    objective_ = 0.5 * d_.dot(wrk_n_) + g.dot(d_) + (m_ > 0 ? penalty * s_.head(m_).sum() : 0.0);
    double scale_d = std::max({g_norm, wrk_n_.lpNorm<Eigen::Infinity>(), ll_.lpNorm<Eigen::Infinity>(),
                               lu_.lpNorm<Eigen::Infinity>()});
    if (m_ > 0) {
      wrk_n_.noalias() = A.transpose() * la_.head(m_);
      scale_d = std::max(scale_d, wrk_n_.lpNorm<Eigen::Infinity>());
    }
    scale_d += 1.0;
    // Average complementarity (the duality gap over the pairs).
    const double mu_tol = tol;
    mu_floor = 0.1 * mu_tol;
    const double res_d = rd_.lpNorm<Eigen::Infinity>() / scale_d;
    const double res_box = std::max(rl_.lpNorm<Eigen::Infinity>(), ru_.lpNorm<Eigen::Infinity>()) / scale_box;
    const double res_s = m_ > 0 ? rs_.head(m_).lpNorm<Eigen::Infinity>() / scale_s : 0.0;
    const double res_a = m_ > 0 ? ra_.head(m_).lpNorm<Eigen::Infinity>() / scale_a : 0.0;
    if (!std::isfinite(mu + res_d + res_box + res_s + res_a)) {
      status = QpStatus::kNumericalFailure;
      break;
    }
    if (res_d <= tol && res_box <= tol && res_s <= tol && res_a <= tol && mu <= mu_tol) {
      status = QpStatus::kSolved;
      break;
    }
    if (iterations_ >= settings.max_iterations) {
      status = QpStatus::kMaxIterations;
      break;
    }
    if (std::chrono::steady_clock::now() >= settings.deadline) {
      status = QpStatus::kTimeout;
      break;
    }
    ++iterations_;
    if (!factor(H, A)) {
      status = QpStatus::kNumericalFailure;
      break;
    }

    // Predictor (affine scaling): complementarity target 0.
    cl_ = tl_.cwiseProduct(ll_);
    cu_ = tu_.cwiseProduct(lu_);
    if (m_ > 0) {
      ca_.head(m_) = ta_.head(m_).cwiseProduct(la_.head(m_));
      cs_.head(m_) = s_.head(m_).cwiseProduct(ls_.head(m_));
    }
    direction(A);
    const double alpha_aff = max_step();
    double mu_aff = complementarity(tl_, ll_, dtl_, dll_, alpha_aff) + complementarity(tu_, lu_, dtu_, dlu_, alpha_aff);
    if (m_ > 0) {
      mu_aff += complementarity(ta_.head(m_), la_.head(m_), dta_.head(m_), dla_.head(m_), alpha_aff) +
                complementarity(s_.head(m_), ls_.head(m_), ds_.head(m_), dls_.head(m_), alpha_aff);
    }
    mu_aff /= pairs;
    const double ratio = mu_aff / mu;
    // Never aim below a tenth of the termination level: pushing complementarity further only ill-conditions M.
    const double sigma_mu = std::max(ratio * ratio * ratio * mu, mu_floor);
    add_tl_ = dtl_;
    add_tu_ = dtu_;
    add_ll_ = dll_;
    add_lu_ = dlu_;
    if (m_ > 0) {
      add_s_.head(m_) = ds_.head(m_);
      add_ta_.head(m_) = dta_.head(m_);
      add_la_.head(m_) = dla_.head(m_);
      add_ls_.head(m_) = dls_.head(m_);
    }

    // Corrector: target sigma mu, with the second-order term of the affine step.
    cl_.array() += add_tl_.array() * add_ll_.array() - sigma_mu;
    cu_.array() += add_tu_.array() * add_lu_.array() - sigma_mu;
    if (m_ > 0) {
      ca_.head(m_).array() += add_ta_.head(m_).array() * add_la_.head(m_).array() - sigma_mu;
      cs_.head(m_).array() += add_s_.head(m_).array() * add_ls_.head(m_).array() - sigma_mu;
    }
    direction(A);
    double alpha = max_step();
    // Gondzio's centrality correctors: when the step is short, aim at a longer step and push the complementarity
    // products of the trial point back into [0.1, 10] sigma mu (same factorisation, one more solve each).
    // Without them, a pair that is far below mu can stall Mehrotra's method in a two-cycle.
    for (int k = 0; k < 2 && alpha < 0.9; ++k) {
      const double target = std::min(1.0, alpha + 0.2);
      save_direction();
      const double lo = 0.1 * sigma_mu, hi = 10.0 * sigma_mu;
      centrality(tl_, ll_, dtl_, dll_, cl_, target, lo, hi);
      centrality(tu_, lu_, dtu_, dlu_, cu_, target, lo, hi);
      if (m_ > 0) {
        centrality(ta_.head(m_), la_.head(m_), dta_.head(m_), dla_.head(m_), ca_.head(m_), target, lo, hi);
        centrality(s_.head(m_), ls_.head(m_), ds_.head(m_), dls_.head(m_), cs_.head(m_), target, lo, hi);
      }
      direction(A);
      const double corrected = max_step();
      if (corrected >= alpha + 0.02) {
        alpha = corrected;
      } else {
        restore_direction();
        break;
      }
    }
    alpha = std::min(1.0, 0.995 * alpha);
    // Stay in the wide neighbourhood of the central path, t_i l_i >= gamma mu: backtrack until the new point is
    // there. Mehrotra's method without such a safeguard can cycle on some QPs (observed on SQP-generated ones).
    for (int k = 0; k < 30 && !centred(alpha, gamma); ++k) alpha *= 0.8;
    if (!(alpha > 0.0) || !std::isfinite(dd_.squaredNorm())) {
      status = QpStatus::kNumericalFailure;
      break;
    }
    d_ += alpha * dd_;
    tl_ += alpha * dtl_;
    tu_ += alpha * dtu_;
    ll_ += alpha * dll_;
    lu_ += alpha * dlu_;
    if (m_ > 0) {
      s_.head(m_) += alpha * ds_.head(m_);
      ta_.head(m_) += alpha * dta_.head(m_);
      la_.head(m_) += alpha * dla_.head(m_);
      ls_.head(m_) += alpha * dls_.head(m_);
    }
  }
  wrk_n_.noalias() = H * d_;
  objective_ = 0.5 * d_.dot(wrk_n_) + g.dot(d_) + (m_ > 0 ? penalty * s_.head(m_).sum() : 0.0);
  return status;
}

}  // namespace trellis::nmpc
