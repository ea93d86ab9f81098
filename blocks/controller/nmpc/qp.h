#pragma once
// Dense convex QP with box bounds and L1-softened general inequalities:
//
//   min_{d, s}  1/2 d^T H d + g^T d + penalty * 1^T s
//   s.t.        lower <= d <= upper,   A d + s >= b,   s >= 0
//
// H symmetric positive definite (n x n), A (m x n), lower < upper. The problem is always feasible (s absorbs any
// violation) and has a unique d. Solved by a primal-dual interior-point method with Mehrotra's predictor-corrector:
// the slacks s and all bound and inequality multipliers are eliminated, so each iteration factors one n x n matrix
// H + D_box + A^T D A (Cholesky, Eigen::LLT), whatever m is. Workspace is allocated at construction for n and up to
// m_max rows; solve() does not allocate. A^T D A is accumulated by rank-one updates of the lower triangle that
// skip the trailing zeros of each row (a row of stage k touches the first 2k inputs only). Safeguards that the
// SQP's QPs needed (docs/nmpc.md, 3.2): Mehrotra's starting point built from a centred point, up to two Gondzio
// centrality correctors per iteration, and a wide-neighbourhood step rule.

#include <chrono>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace trellis::nmpc {

enum class QpStatus { kSolved, kMaxIterations, kTimeout, kNumericalFailure };
const char* to_string(QpStatus status);

struct QpSettings {
  int max_iterations = 40;
  double tolerance = 1e-9;  // on scaled residuals and on the average complementarity
  double initial_mu = 0.0;  // complementarity of the centred point the start is built from; 0 = from the data
  // Wall-clock deadline, checked every iteration; time_point::max() = none.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

class QpSolver {
 public:
  QpSolver(int n, int m_max);

  int n() const { return n_; }
  int max_rows() const { return m_max_; }

  // A.rows() == b.size() <= m_max, lower < upper. Returns kSolved when the tolerances are met, kNumericalFailure
  // for inconsistent sizes or bounds, a failed factorisation or non-finite values.
  QpStatus solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                 const Eigen::VectorXd& upper, const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b, double penalty, const QpSettings& settings);

  // Solution of the last solve (meaningful when it returned kSolved).
  const Eigen::VectorXd& d() const { return d_; }
  auto s() const { return s_.head(m_); }
  // Multipliers, all >= 0: of d >= lower, of d <= upper, of A d + s >= b, of s >= 0.
  const Eigen::VectorXd& lambda_lower() const { return ll_; }
  const Eigen::VectorXd& lambda_upper() const { return lu_; }
  auto lambda_rows() const { return la_.head(m_); }
  auto lambda_slack() const { return ls_.head(m_); }
  int iterations() const { return iterations_; }
  double objective() const { return objective_; }

 private:
  void residuals(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                 const Eigen::VectorXd& upper, const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b, double penalty);
  bool factor(const Eigen::MatrixXd& H, const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Direction for complementarity targets: rc = t.*lambda - target (per pair). Uses the current factorisation.
  void direction(const Eigen::Ref<const Eigen::MatrixXd>& A);
  double max_step() const;
  // Whether the point at step alpha along the direction has every t_i l_i >= gamma * (its average).
  bool centred(double alpha, double gamma) const;
  // Gondzio correction of the complementarity right-hand side c for the pairs (t, l) at trial step alpha.
  static void centrality(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& l,
                         const Eigen::Ref<const Eigen::VectorXd>& dt, const Eigen::Ref<const Eigen::VectorXd>& dl,
                         Eigen::Ref<Eigen::VectorXd> c, double alpha, double lo, double hi);
  void save_direction();     // into bak_dd_ and the add_* buffers (free after the corrector's right-hand side)
  void restore_direction();

  int n_, m_max_, m_ = 0;
  int iterations_ = 0;
  double objective_ = 0.0;

  // Iterate.
  Eigen::VectorXd d_, tl_, tu_, ll_, lu_;  // n
  Eigen::VectorXd s_, ta_, la_, ls_;       // m_max
  // Residuals.
  Eigen::VectorXd rd_, rl_, ru_;  // n
  Eigen::VectorXd rs_, ra_;       // m_max
  // Complementarity right-hand sides (t.*lambda - target).
  Eigen::VectorXd cl_, cu_;  // n
  Eigen::VectorXd ca_, cs_;  // m_max
  // Direction.
  Eigen::VectorXd dd_, dtl_, dtu_, dll_, dlu_;  // n
  Eigen::VectorXd bak_dd_;                      // n
  Eigen::VectorXd ds_, dta_, dla_, dls_;        // m_max
  // Affine direction, kept for the corrector.
  Eigen::VectorXd add_tl_, add_tu_, add_ll_, add_lu_;  // n
  Eigen::VectorXd add_s_, add_ta_, add_la_, add_ls_;   // m_max
  // Linear algebra.
  Eigen::VectorXd Dl_, Du_;         // n
  Eigen::VectorXd Da_, Ds_, Dt_;    // m_max (Dt = Da Ds / (Da + Ds))
  Eigen::VectorXd q_, pa_, wrk_m_;  // m_max
  Eigen::VectorXd rhs_, wrk_n_;     // n
  Eigen::MatrixXd At_;              // n x m_max: the rows of A as columns
  std::vector<int> support_;        // m_max: row i of A is zero beyond its first support_[i] entries
  Eigen::MatrixXd M_;               // n x n: lower triangle of H + D_box + A^T Dt A
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace trellis::nmpc
