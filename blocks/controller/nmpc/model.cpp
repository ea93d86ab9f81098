#include "blocks/controller/nmpc/model.h"

#include <cmath>

namespace trellis::nmpc {

namespace {

// The weighted sums of Simpson's rule over one interval's 2 n_sub + 1 headings th_i = psi + i a (weights 1, 4, 2,
// ..., 4, 1), of cos th_i and sin th_i times 1, i and i^2: the RK4 step of the unicycle (0th), its input Jacobian
// (1st) and its curvature (2nd), up to the moment asked for (the plain step, in every rollout of the line search,
// needs the 0th only). The angles by rotation: two sincos calls per interval.
struct HeadingSums {
  double c0 = 0.0, s0 = 0.0;  // sum w_i (cos, sin) th_i
  double c1 = 0.0, s1 = 0.0;  // sum w_i i (cos, sin) th_i
  double c2 = 0.0, s2 = 0.0;  // sum w_i i^2 (cos, sin) th_i
};

template <int kMoments>
HeadingSums heading_sums(double psi, double a, int last) {
  const double ca = std::cos(a), sa = std::sin(a);
  double c = std::cos(psi), s = std::sin(psi);
  HeadingSums sum;
  sum.c0 = c, sum.s0 = s;  // i = 0, weight 1
  for (int i = 1; i <= last; ++i) {
    const double cn = c * ca - s * sa;
    s = s * ca + c * sa;
    c = cn;
    const double w = (i == last) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
    sum.c0 += w * c;
    sum.s0 += w * s;
    if constexpr (kMoments >= 1) {
      sum.c1 += w * i * c;
      sum.s1 += w * i * s;
    }
    if constexpr (kMoments >= 2) {
      sum.c2 += w * i * i * c;
      sum.s2 += w * i * i * s;
    }
  }
  return sum;
}

}  // namespace

UnicycleRk4::UnicycleRk4(double sample_time, int substeps)
    : ts_(sample_time), nsub_(substeps), h_(sample_time / substeps) {}

Eigen::Vector3d UnicycleRk4::step(const Eigen::Vector3d& x, const Eigen::Vector2d& u) const {
  const HeadingSums sum = heading_sums<0>(x(2), 0.5 * h_ * u(1), 2 * nsub_);
  const double k = h_ / 6.0;
  return {x(0) + k * u(0) * sum.c0, x(1) + k * u(0) * sum.s0, x(2) + ts_ * u(1)};
}

Eigen::Vector3d UnicycleRk4::step(const Eigen::Vector3d& x, const Eigen::Vector2d& u,
                                  IntervalJacobians& jac) const {
  const HeadingSums sum = heading_sums<1>(x(2), 0.5 * h_ * u(1), 2 * nsub_);
  const double k = h_ / 6.0;
  const double ku = k * u(0);
  // d/dpsi of cos(psi + i a) = -sin(...); d/dr = -sin(...) * i h / 2.
  jac.dp_dpsi << -ku * sum.s0, ku * sum.c0;
  jac.B << k * sum.c0, -ku * 0.5 * h_ * sum.s1,  //
      k * sum.s0, ku * 0.5 * h_ * sum.c1,         //
      0.0, ts_;
  return {x(0) + ku * sum.c0, x(1) + ku * sum.s0, x(2) + ts_ * u(1)};
}

Eigen::Matrix3d UnicycleRk4::position_curvature(double psi, const Eigen::Vector2d& u,
                                               const Eigen::Vector2d& lambda) const {
  // With th_i = psi + i b r (b = h/2) and the sums A = sum w_i (cos, sin) th_i, B = sum w_i i (...), C = sum w_i i^2
  // (...), x+ = x + k u A_c, y+ = y + k u A_s (k = h/6); d th_i/d psi = 1 and d th_i/d r = i b give, e.g.,
  // d^2 x+/d psi d r = -k u b B_c and d^2 x+/d r^2 = -k u b^2 C_c. Contracted with lambda = (l_x, l_y):
  const double b = 0.5 * h_;
  const HeadingSums sum = heading_sums<2>(psi, b * u(1), 2 * nsub_);
  const double ac = sum.c0, as = sum.s0, bc = sum.c1, bs = sum.s1, cc = sum.c2, cs = sum.s2;
  const double k = h_ / 6.0, lx = lambda(0), ly = lambda(1);
  const double pp = -k * u(0) * (lx * ac + ly * as);
  const double pu = k * (-lx * as + ly * ac);
  const double pr = -k * u(0) * b * (lx * bc + ly * bs);
  const double ur = k * b * (-lx * bs + ly * bc);
  const double rr = -k * u(0) * b * b * (lx * cc + ly * cs);
  Eigen::Matrix3d W;
  W << pp, pu, pr,  //
      pu, 0.0, ur,  //
      pr, ur, rr;
  return W;
}

Eigen::Matrix3d UnicycleRk4::state_jacobian(const IntervalJacobians& jac) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 2) = jac.dp_dpsi(0);
  A(1, 2) = jac.dp_dpsi(1);
  return A;
}

// Eqs. (1)-(3) integrated in closed form: psi(t) = psi + r t, x(t) = x + u (sin psi(t) - sin psi) / r,
// y(t) = y - u (cos psi(t) - cos psi) / r; written with sin(r t / 2) / (r / 2) so that r -> 0 is the line.
Eigen::Vector3d UnicycleRk4::held(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double tau) {
  const double half = 0.5 * u(1) * tau;
  const double chord = std::abs(half) < 1e-9 ? tau : tau * std::sin(half) / half;  // |p(t) - p| / u
  const double mid = x(2) + half;                                               // the chord's direction
  return Eigen::Vector3d(x(0) + u(0) * chord * std::cos(mid), x(1) + u(0) * chord * std::sin(mid),
                         x(2) + u(1) * tau);
}

}  // namespace trellis::nmpc
