#include "blocks/controller/reference/waypoint_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/library/angles.h"

namespace trellis::laws {

const ParamTable<ReferencePathParams>& ReferencePathParams::param_table() {
  static const ParamTable<ReferencePathParams> table{
      real_field(&ReferencePathParams::u_d, "u_d", "m/s", Interval::above(0), "desired surge speed along the path"),
  };
  return table;
}

namespace {

// Second derivatives of the natural cubic spline through (tau_i, v_i): M_0 = M_{n-1} = 0 and, for 0 < i < n-1,
// h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 ((v_{i+1} - v_i) / h_i - (v_i - v_{i-1}) / h_{i-1}).
// Solved with the Thomas algorithm (the system is strictly diagonally dominant).
std::vector<double> natural_spline_second_derivatives(const std::vector<double>& tau, const std::vector<double>& v) {
  const std::size_t n = tau.size();
  std::vector<double> m(n, 0.0);
  if (n < 3) {
    return m;
  }
  const std::size_t k = n - 2;  // unknowns M_1 .. M_{n-2}
  std::vector<double> diag(k), upper(k), rhs(k);
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t i = j + 1;
    const double h0 = tau[i] - tau[i - 1];
    const double h1 = tau[i + 1] - tau[i];
    diag[j] = 2.0 * (h0 + h1);
    upper[j] = h1;  // coefficient of M_{i+1}; the lower one of row j+1 is h_i = upper[j] as well
    rhs[j] = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
  }
  for (std::size_t j = 1; j < k; ++j) {
    const double lower = tau[j + 1] - tau[j];  // h_{i-1} for row j (i = j + 1)
    const double w = lower / diag[j - 1];
    diag[j] -= w * upper[j - 1];
    rhs[j] -= w * rhs[j - 1];
  }
  m[k] = rhs[k - 1] / diag[k - 1];
  for (std::size_t j = k - 1; j-- > 0;) {
    m[j + 1] = (rhs[j] - upper[j] * m[j + 2]) / diag[j];
  }
  return m;
}

// 5-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 5> kGlNodes{0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                         0.9061798459386640};
constexpr std::array<double, 5> kGlWeights{0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                           0.2369268850561891, 0.2369268850561891};

}  // namespace

WaypointReference::WaypointReference(std::span<const Waypoint> waypoints, const ReferencePathParams& params)
    : u_d_(params.u_d) {
  if (waypoints.size() < 2) {
    throw std::invalid_argument("reference path: needs at least 2 waypoints, got " +
                                std::to_string(waypoints.size()));
  }
  const std::size_t n = waypoints.size();
  tau_.assign(n, 0.0);
  std::vector<double> xs(n), ys(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(waypoints[i].x) || !std::isfinite(waypoints[i].y)) {
      throw std::invalid_argument("reference path: waypoint " + std::to_string(i) + " is not finite");
    }
    xs[i] = waypoints[i].x;
    ys[i] = waypoints[i].y;
    if (i > 0) {
      const double chord = std::hypot(xs[i] - xs[i - 1], ys[i] - ys[i - 1]);
      if (!(chord > 1e-9)) {
        throw std::invalid_argument("reference path: waypoints " + std::to_string(i - 1) + " and " +
                                    std::to_string(i) + " coincide");
      }
      tau_[i] = tau_[i - 1] + chord;
    }
  }
  const std::vector<double> mx = natural_spline_second_derivatives(tau_, xs);
  const std::vector<double> my = natural_spline_second_derivatives(tau_, ys);
  cx_.resize(n - 1);
  cy_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = tau_[i + 1] - tau_[i];
    cx_[i] = Cubic{xs[i], (xs[i + 1] - xs[i]) / h - h * (2.0 * mx[i] + mx[i + 1]) / 6.0, 0.5 * mx[i],
                   (mx[i + 1] - mx[i]) / (6.0 * h)};
    cy_[i] = Cubic{ys[i], (ys[i + 1] - ys[i]) / h - h * (2.0 * my[i] + my[i + 1]) / 6.0, 0.5 * my[i],
                   (my[i + 1] - my[i]) / (6.0 * h)};
  }
  table_s_.assign((n - 1) * kSub + 1, 0.0);
  for (std::size_t seg = 0; seg + 1 < n; ++seg) {
    const double h = tau_[seg + 1] - tau_[seg];
    for (std::size_t k = 0; k < kSub; ++k) {
      const double t0 = h * static_cast<double>(k) / kSub;
      const double t1 = h * static_cast<double>(k + 1) / kSub;
      const std::size_t j = seg * kSub + k;
      table_s_[j + 1] = table_s_[j] + arc_between(seg, t0, t1);
    }
  }
}

WaypointReference::Point WaypointReference::eval(std::size_t seg, double t) const noexcept {
  const Cubic& X = cx_[seg];
  const Cubic& Y = cy_[seg];
  return Point{X.a + t * (X.b + t * (X.c + t * X.d)),
               Y.a + t * (Y.b + t * (Y.c + t * Y.d)),
               X.b + t * (2.0 * X.c + 3.0 * t * X.d),
               Y.b + t * (2.0 * Y.c + 3.0 * t * Y.d),
               2.0 * X.c + 6.0 * t * X.d,
               2.0 * Y.c + 6.0 * t * Y.d};
}

double WaypointReference::speed(std::size_t seg, double t) const noexcept {
  const Point p = eval(seg, t);
  return std::hypot(p.dx, p.dy);
}

double WaypointReference::arc_between(std::size_t seg, double t0, double t1) const noexcept {
  const double half = 0.5 * (t1 - t0);
  const double mid = 0.5 * (t1 + t0);
  double sum = 0.0;
  for (std::size_t k = 0; k < kGlNodes.size(); ++k) {
    sum += kGlWeights[k] * speed(seg, mid + half * kGlNodes[k]);
  }
  return half * sum;
}

ReferenceSample WaypointReference::make_sample(std::size_t seg, double t, double s, bool moving) const noexcept {
  const Point p = eval(seg, t);
  ReferenceSample out;
  out.pose = Pose2{p.x, p.y, wrap_angle(std::atan2(p.dy, p.dx))};
  const double sp2 = p.dx * p.dx + p.dy * p.dy;
  out.curvature = sp2 > 0.0 ? (p.dx * p.ddy - p.dy * p.ddx) / (sp2 * std::sqrt(sp2)) : 0.0;
  out.s = s;
  out.u_d = moving ? u_d_ : 0.0;
  out.r_d = out.u_d * out.curvature;
  return out;
}

ReferenceSample WaypointReference::sample(double h) const noexcept { return sample_at_arc_length(u_d_ * h); }

ReferenceSample WaypointReference::sample_at_arc_length(double s) const noexcept {
  const double total = length();
  if (!(s >= 0.0)) {  // before the start (or NaN): hold the first point, stationary
    return make_sample(0, 0.0, 0.0, false);
  }
  if (s >= total) {  // beyond the end: hold the last point, stationary
    const std::size_t last = cx_.size() - 1;
    ReferenceSample out = make_sample(last, tau_[last + 1] - tau_[last], total, false);
    out.finished = true;
    return out;
  }
  // Sub-interval j with table_s_[j] <= s < table_s_[j + 1].
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const std::size_t j = static_cast<std::size_t>(std::distance(table_s_.begin(), it)) - 1;
  const std::size_t seg = j / kSub;
  const double h = tau_[seg + 1] - tau_[seg];
  double lo = h * static_cast<double>(j % kSub) / kSub;
  double hi = h * static_cast<double>(j % kSub + 1) / kSub;
  const double t_start = lo;
  const double target = s - table_s_[j];
  const double span_s = table_s_[j + 1] - table_s_[j];
  double t = span_s > 0.0 ? lo + (hi - lo) * (target / span_s) : lo;
  // Safeguarded Newton on F(t) = arc(t_start, t) - target, F' = |p'(t)| (bisection when a step leaves [lo, hi]).
  const double tol = 1e-13 * (1.0 + total);
  for (int iter = 0; iter < 30; ++iter) {
    const double f = arc_between(seg, t_start, t) - target;
    if (std::abs(f) <= tol) {
      break;
    }
    if (f > 0.0) {
      hi = t;
    } else {
      lo = t;
    }
    const double df = speed(seg, t);
    double next = df > 0.0 ? t - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    t = next;
  }
  return make_sample(seg, t, s, true);
}

}  // namespace trellis::laws
