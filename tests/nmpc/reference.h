#pragma once
// Test-only reference implementation of the NMPC's OCP, written independently of blocks/control/nmpc:
// a textbook RK4 loop over f(x, u) = [u cos psi, u sin psi, r], the cost written term by term as printed in (45)
// (heading via the residuals cos psi - cos psi_d, sin psi - sin psi_d), every (stage, obstacle) pair constrained
// (no pruning), and forward-mode dual numbers for exact first derivatives.

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "blocks/controller/nmpc/params.h"
#include "blocks/controller/nmpc/problem.h"

namespace trellis::nmpc::testing {

inline constexpr int kMaxDual = 64;

struct Dual {
  double v = 0.0;
  std::array<double, kMaxDual> g{};
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit on purpose (constants)
  static Dual variable(double value, int index) {
    Dual d(value);
    d.g[static_cast<std::size_t>(index)] = 1.0;
    return d;
  }
};

inline Dual operator+(const Dual& a, const Dual& b) {
  Dual r(a.v + b.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = a.g[i] + b.g[i];
  return r;
}
inline Dual operator-(const Dual& a, const Dual& b) {
  Dual r(a.v - b.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = a.g[i] - b.g[i];
  return r;
}
inline Dual operator-(const Dual& a) {
  Dual r(-a.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = -a.g[i];
  return r;
}
inline Dual operator*(const Dual& a, const Dual& b) {
  Dual r(a.v * b.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = a.g[i] * b.v + a.v * b.g[i];
  return r;
}
inline Dual operator/(const Dual& a, const Dual& b) {
  Dual r(a.v / b.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = (a.g[i] * b.v - a.v * b.g[i]) / (b.v * b.v);
  return r;
}
inline Dual sin(const Dual& a) {
  Dual r(std::sin(a.v));
  const double c = std::cos(a.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = c * a.g[i];
  return r;
}
inline Dual cos(const Dual& a) {
  Dual r(std::cos(a.v));
  const double s = -std::sin(a.v);
  for (int i = 0; i < kMaxDual; ++i) r.g[i] = s * a.g[i];
  return r;
}
using std::cos;
using std::sin;

template <class T>
struct State {
  T x, y, psi;
};

template <class T>
State<T> unicycle(const State<T>& s, const T& u, const T& r) {
  return {u * cos(s.psi), u * sin(s.psi), r};
}

// Textbook RK4: nsub steps of h = ts / nsub.
template <class T>
State<T> rk4(State<T> s, const T& u, const T& r, double ts, int nsub) {
  const double h = ts / nsub;
  for (int i = 0; i < nsub; ++i) {
    const State<T> k1 = unicycle(s, u, r);
    const State<T> s2{s.x + (h / 2) * k1.x, s.y + (h / 2) * k1.y, s.psi + (h / 2) * k1.psi};
    const State<T> k2 = unicycle(s2, u, r);
    const State<T> s3{s.x + (h / 2) * k2.x, s.y + (h / 2) * k2.y, s.psi + (h / 2) * k2.psi};
    const State<T> k3 = unicycle(s3, u, r);
    const State<T> s4{s.x + h * k3.x, s.y + h * k3.y, s.psi + h * k3.psi};
    const State<T> k4 = unicycle(s4, u, r);
    s = {s.x + (h / 6) * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
         s.y + (h / 6) * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
         s.psi + (h / 6) * (k1.psi + 2.0 * k2.psi + 2.0 * k3.psi + k4.psi)};
  }
  return s;
}

template <class T>
std::vector<State<T>> rollout(const Params& p, const Problem& pb, const T* U) {
  std::vector<State<T>> xs;
  xs.push_back({T(pb.x0(0)), T(pb.x0(1)), T(pb.x0(2))});
  for (int k = 0; k < p.horizon; ++k) xs.push_back(rk4(xs.back(), U[2 * k], U[2 * k + 1], p.sample_time, p.substeps));
  return xs;
}

// J(U) of docs/nmpc.md: state terms at k = 1..N, input terms at k = 0..N-1.
template <class T>
T cost(const Params& p, const Problem& pb, const T* U) {
  const auto xs = rollout(p, pb, U);
  T J(0.0);
  for (int k = 1; k <= p.horizon; ++k) {
    const Eigen::Vector3d& xd = pb.x_ref[static_cast<std::size_t>(k)];
    const T ex = xs[k].x - xd(0), ey = xs[k].y - xd(1);
    const T ec = cos(xs[k].psi) - std::cos(xd(2)), es = sin(xs[k].psi) - std::sin(xd(2));
    J = J + p.w_x * ex * ex + p.w_y * ey * ey + p.w_psi * (ec * ec + es * es);
  }
  for (int k = 0; k < p.horizon; ++k) {
    const Eigen::Vector2d& ud = pb.u_ref[static_cast<std::size_t>(k)];
    const T eu = U[2 * k] - ud(0), er = U[2 * k + 1] - ud(1);
    const T pu = (k == 0) ? T(pb.u_prev(0)) : U[2 * k - 2];
    const T pr = (k == 0) ? T(pb.u_prev(1)) : U[2 * k - 1];
    const T su = U[2 * k] - pu, sr = U[2 * k + 1] - pr;
    J = J + p.w_u * eu * eu + p.w_r * er * er + p.w_s * (su * su + sr * sr);
  }
  return J;
}

// c[(k-1) * num_obstacles + j] = ||p_k - o_kj||^2 - r_safe^2, k = 1..N, all obstacles.
template <class T>
std::vector<T> constraints(const Params& p, const Problem& pb, const T* U) {
  const auto xs = rollout(p, pb, U);
  std::vector<T> c;
  for (int k = 1; k <= p.horizon; ++k) {
    for (int j = 0; j < pb.num_obstacles; ++j) {
      const Eigen::Vector2d& o = pb.obstacles[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      const T dx = xs[k].x - o(0), dy = xs[k].y - o(1);
      c.push_back(dx * dx + dy * dy - p.r_safe * p.r_safe);
    }
  }
  return c;
}

inline std::vector<Dual> seed(const Eigen::VectorXd& U) {
  std::vector<Dual> d;
  for (int i = 0; i < U.size(); ++i) d.push_back(Dual::variable(U(i), i));
  return d;
}

inline Eigen::VectorXd cost_gradient(const Params& p, const Problem& pb, const Eigen::VectorXd& U) {
  const auto d = seed(U);
  const Dual J = cost(p, pb, d.data());
  Eigen::VectorXd g(U.size());
  for (int i = 0; i < U.size(); ++i) g(i) = J.g[static_cast<std::size_t>(i)];
  return g;
}

inline Eigen::MatrixXd constraint_jacobian(const Params& p, const Problem& pb, const Eigen::VectorXd& U) {
  const auto d = seed(U);
  const auto c = constraints(p, pb, d.data());
  Eigen::MatrixXd A(static_cast<Eigen::Index>(c.size()), U.size());
  for (std::size_t r = 0; r < c.size(); ++r) {
    for (int i = 0; i < U.size(); ++i) A(static_cast<Eigen::Index>(r), i) = c[r].g[static_cast<std::size_t>(i)];
  }
  return A;
}

inline double cost_value(const Params& p, const Problem& pb, const Eigen::VectorXd& U) {
  return cost(p, pb, U.data());
}

inline Eigen::VectorXd constraint_values(const Params& p, const Problem& pb, const Eigen::VectorXd& U) {
  const auto c = constraints(p, pb, U.data());
  return Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
}

}  // namespace trellis::nmpc::testing
