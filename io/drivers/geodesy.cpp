#include "io/drivers/geodesy.h"

#include <cmath>
#include <numbers>

namespace trellis::drivers::geodesy {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

double wrap_pi(double a) noexcept {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& g) noexcept {
  const double lat = g.lat_deg * kDeg, lon = g.lon_deg * kDeg;
  const double s = std::sin(lat), c = std::cos(lat);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * s * s);  // prime vertical radius of curvature
  return {(n + g.h) * c * std::cos(lon), (n + g.h) * c * std::sin(lon), (n * (1.0 - kWgs84E2) + g.h) * s};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& p) noexcept {
  const double ep2 = kWgs84E2 / (1.0 - kWgs84E2);  // second eccentricity squared
  const double r = std::hypot(p.x(), p.y());
  const double lon = std::atan2(p.y(), p.x());
  // Bowring (1976): parametric latitude from the point, then the geodetic latitude; refined twice.
  double beta = std::atan2(p.z() * kWgs84A, r * kWgs84B);
  double lat = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double sb = std::sin(beta), cb = std::cos(beta);
    lat = std::atan2(p.z() + ep2 * kWgs84B * sb * sb * sb, r - kWgs84E2 * kWgs84A * cb * cb * cb);
    beta = std::atan2((1.0 - kWgs84F) * std::sin(lat), std::cos(lat));
  }
  const double s = std::sin(lat), c = std::cos(lat);
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * s * s);
  // Height: the component of p - foot point along the ellipsoid normal (stable at every latitude).
  const double h = r * c + p.z() * s - kWgs84A * kWgs84A / n;
  return {lat / kDeg, lon / kDeg, h};
}

Eigen::Matrix3d ecef_to_enu_rotation(double lat_deg, double lon_deg) noexcept {
  const double lat = lat_deg * kDeg, lon = lon_deg * kDeg;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -so, co, 0.0,           // east
      -sl * co, -sl * so, cl,  // north
      cl * co, cl * so, sl;    // up
  return r;
}

LocalFrame::LocalFrame(const Geodetic& datum, double row_bearing_deg) noexcept
    : datum_(datum),
      origin_ecef_(geodetic_to_ecef(datum)),
      r_enu_(ecef_to_enu_rotation(datum.lat_deg, datum.lon_deg)),
      theta_(wrap_pi((90.0 - row_bearing_deg) * kDeg)),
      cos_theta_(std::cos(theta_)),
      sin_theta_(std::sin(theta_)) {}

Eigen::Vector3d LocalFrame::enu(const Geodetic& g) const noexcept {
  return r_enu_ * (geodetic_to_ecef(g) - origin_ecef_);
}

Eigen::Vector3d LocalFrame::local_of_enu(const Eigen::Vector3d& v) const noexcept {
  return {v.x() * cos_theta_ + v.y() * sin_theta_, -v.x() * sin_theta_ + v.y() * cos_theta_, v.z()};
}

Eigen::Vector3d LocalFrame::local(const Geodetic& g) const noexcept { return local_of_enu(enu(g)); }

Geodetic LocalFrame::geodetic_of_local(const Eigen::Vector3d& xyz) const noexcept {
  const Eigen::Vector3d v(xyz.x() * cos_theta_ - xyz.y() * sin_theta_, xyz.x() * sin_theta_ + xyz.y() * cos_theta_,
                          xyz.z());
  return ecef_to_geodetic(origin_ecef_ + r_enu_.transpose() * v);
}

double LocalFrame::heading_of_enu_yaw(double yaw_enu) const noexcept { return wrap_pi(yaw_enu - theta_); }

double LocalFrame::heading_of_bearing(double bearing_deg) const noexcept {
  return wrap_pi((90.0 - bearing_deg) * kDeg - theta_);
}

}  // namespace trellis::drivers::geodesy
