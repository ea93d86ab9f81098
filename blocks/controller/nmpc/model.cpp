#include "blocks/controller/nmpc/model.h"

#include <cmath>

namespace trellis::nmpc {

UnicycleRk4::UnicycleRk4(double sample_time, int substeps)
    : ts_(sample_time), nsub_(substeps), h_(sample_time / substeps) {}

Eigen::Vector3d UnicycleRk4::step(const Eigen::Vector3d& x, const Eigen::Vector2d& u) const {
  // Angles psi + i a, a = h r / 2, by rotation: two sincos calls per interval.
  const double a = 0.5 * h_ * u(1);
  const double ca = std::cos(a), sa = std::sin(a);
  double c = std::cos(x(2)), s = std::sin(x(2));
  double sum_c = c, sum_s = s;  // i = 0, weight 1
  const int last = 2 * nsub_;
  for (int i = 1; i <= last; ++i) {
    const double cn = c * ca - s * sa;
    s = s * ca + c * sa;
    c = cn;
    const double w = (i == last) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
    sum_c += w * c;
    sum_s += w * s;
  }
  const double k = h_ / 6.0;
  return {x(0) + k * u(0) * sum_c, x(1) + k * u(0) * sum_s, x(2) + ts_ * u(1)};
}

Eigen::Vector3d UnicycleRk4::step(const Eigen::Vector3d& x, const Eigen::Vector2d& u,
                                  IntervalJacobians& jac) const {
  const double a = 0.5 * h_ * u(1);
  const double ca = std::cos(a), sa = std::sin(a);
  double c = std::cos(x(2)), s = std::sin(x(2));
  double sum_c = c, sum_s = s;  // sum w_i cos, sum w_i sin
  double sum_ic = 0.0, sum_is = 0.0;  // sum w_i i cos, sum w_i i sin
  const int last = 2 * nsub_;
  for (int i = 1; i <= last; ++i) {
    const double cn = c * ca - s * sa;
    s = s * ca + c * sa;
    c = cn;
    const double w = (i == last) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
    sum_c += w * c;
    sum_s += w * s;
    sum_ic += w * i * c;
    sum_is += w * i * s;
  }
  const double k = h_ / 6.0;
  const double ku = k * u(0);
  // d/dpsi of cos(psi + i a) = -sin(...); d/dr = -sin(...) * i h / 2.
  jac.dp_dpsi << -ku * sum_s, ku * sum_c;
  jac.B << k * sum_c, -ku * 0.5 * h_ * sum_is,  //
      k * sum_s, ku * 0.5 * h_ * sum_ic,         //
      0.0, ts_;
  return {x(0) + ku * sum_c, x(1) + ku * sum_s, x(2) + ts_ * u(1)};
}

Eigen::Matrix3d UnicycleRk4::position_curvature(double psi, const Eigen::Vector2d& u,
                                               const Eigen::Vector2d& lambda) const {
  // With th_i = psi + i b r (b = h/2) and the sums A = sum w_i (cos, sin) th_i, B = sum w_i i (...), C = sum w_i i^2
  // (...), x+ = x + k u A_c, y+ = y + k u A_s (k = h/6); d th_i/d psi = 1 and d th_i/d r = i b give, e.g.,
  // d^2 x+/d psi d r = -k u b B_c and d^2 x+/d r^2 = -k u b^2 C_c. Contracted with lambda = (l_x, l_y):
  const double b = 0.5 * h_;
  const double ca = std::cos(b * u(1)), sa = std::sin(b * u(1));
  double c = std::cos(psi), s = std::sin(psi);
  double ac = c, as = s, bc = 0.0, bs = 0.0, cc = 0.0, cs = 0.0;
  const int last = 2 * nsub_;
  for (int i = 1; i <= last; ++i) {
    const double cn = c * ca - s * sa;
    s = s * ca + c * sa;
    c = cn;
    const double w = (i == last) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
    ac += w * c;
    as += w * s;
    bc += w * i * c;
    bs += w * i * s;
    cc += w * i * i * c;
    cs += w * i * i * s;
  }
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

}  // namespace trellis::nmpc
