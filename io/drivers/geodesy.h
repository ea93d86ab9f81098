// Geodetic coordinates (WGS-84) to the orchard's local frame: geodetic -> ECEF -> ENU on the tangent plane at a
// datum -> rotation by the bearing of the rows. Exact transforms, no flat-earth approximation: the ENU
// coordinates are the Cartesian components of the ECEF difference vector in the datum's east/north/up basis.
// Pure, no allocation.
//
// The orchard frame (docs/paper.md, "The orchard"): X forward along the rows, Y to the left, Z up, origin at the
// datum. The rows' direction is given as a bearing (degrees clockwise from true north, as a map or GIS gives it);
// its ENU angle (counter-clockwise from east) is theta = 90 deg - bearing, and
//   x =  e cos(theta) + n sin(theta),   y = -e sin(theta) + n cos(theta),   z = u.
#pragma once

#include <Eigen/Core>

namespace trellis::drivers::geodesy {

// WGS-84 defining constants (NIMA TR8350.2).
inline constexpr double kWgs84A = 6378137.0;                   // semi-major axis [m]
inline constexpr double kWgs84F = 1.0 / 298.257223563;         // flattening
inline constexpr double kWgs84B = kWgs84A * (1.0 - kWgs84F);   // semi-minor axis [m]
inline constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity squared

struct Geodetic {
  double lat_deg = 0.0;  // geodetic latitude, north positive
  double lon_deg = 0.0;  // longitude, east positive
  double h = 0.0;        // height above the ellipsoid [m]
};

// Geodetic -> Earth-centred, Earth-fixed [m].
Eigen::Vector3d geodetic_to_ecef(const Geodetic& g) noexcept;
// ECEF -> geodetic (Bowring's method with two refinements: sub-micrometre for |h| < 10 km).
Geodetic ecef_to_geodetic(const Eigen::Vector3d& p) noexcept;

// Rows of the rotation ECEF -> ENU at (lat, lon): e, n, u unit vectors.
Eigen::Matrix3d ecef_to_enu_rotation(double lat_deg, double lon_deg) noexcept;

// The local frame of an orchard: a datum (origin) and the bearing of its rows.
class LocalFrame {
 public:
  LocalFrame() : LocalFrame(Geodetic{}, 90.0) {}
  LocalFrame(const Geodetic& datum, double row_bearing_deg) noexcept;

  // ENU [e, n, u] of a point about the datum [m].
  Eigen::Vector3d enu(const Geodetic& g) const noexcept;
  // Orchard frame [x (along the rows), y (left), z (up)] [m].
  Eigen::Vector3d local(const Geodetic& g) const noexcept;
  Eigen::Vector3d local_of_enu(const Eigen::Vector3d& enu) const noexcept;
  // The inverse: orchard frame -> geodetic (for tests and tools).
  Geodetic geodetic_of_local(const Eigen::Vector3d& xyz) const noexcept;
  // An ENU yaw (counter-clockwise from east, rad) as a heading in the orchard frame (wrapped to (-pi, pi]).
  double heading_of_enu_yaw(double yaw_enu) const noexcept;
  // A bearing (degrees clockwise from true north) as a heading in the orchard frame, rad in (-pi, pi].
  double heading_of_bearing(double bearing_deg) const noexcept;

  const Geodetic& datum() const noexcept { return datum_; }
  double theta() const noexcept { return theta_; }  // ENU angle of +X [rad]

 private:
  Geodetic datum_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d r_enu_;  // ECEF -> ENU
  double theta_ = 0.0;
  double cos_theta_ = 1.0, sin_theta_ = 0.0;
};

// Wraps an angle to (-pi, pi].
double wrap_pi(double a) noexcept;

}  // namespace trellis::drivers::geodesy
