// WGS-84 geodetic -> ECEF -> ENU -> orchard frame, checked against an independent formulation: Vincenty's
// direct and inverse solutions of the geodesic problem on the ellipsoid (T. Vincenty, Survey Review 23(176),
// 1975), which never go through ECEF. Vincenty's method itself is checked first against his published example
// (Flinders Peak -> Buninyong, as Geoscience Australia reproduces it). On the tangent plane, a point at geodesic
// distance s and azimuth alpha from the datum (both on the ellipsoid) lies at e = s sin(alpha), n = s cos(alpha)
// to within s^3 / (6 R^2) (1e-7 m at 300 m), and below the plane by s^2 / (2 R_alpha) with Euler's radius of the
// normal section, 1 / R_alpha = cos^2(alpha) / M + sin^2(alpha) / N.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io/drivers/geodesy.h"
#include "tests/drivers/vincenty.h"

namespace trellis::drivers::geodesy {
namespace {

using namespace vincenty;

TEST(Geodesy, VincentyReproducesItsPublishedExample) {
  // Flinders Peak -> Buninyong (GRS80): s = 54972.271 m, alpha1 = 306 52 05.37.
  constexpr double kGrs80F = 1.0 / 298.257222101;
  const Point flinders{-dms(37, 57, 3.72030), dms(144, 25, 29.52440)};
  const Point buninyong{-dms(37, 39, 10.15610), dms(143, 55, 35.38390)};
  double s = 0, alpha = 0;
  vincenty_inverse(flinders, buninyong, s, alpha, kWgs84A, kGrs80F);
  EXPECT_NEAR(s, 54972.271, 1e-3);
  EXPECT_NEAR(alpha + 360.0, dms(306, 52, 5.37), 0.01 / 3600.0);
  const Point p = vincenty_direct(flinders, dms(306, 52, 5.37), 54972.271, kWgs84A, kGrs80F);
  EXPECT_NEAR(p.lat_deg, buninyong.lat_deg, 1e-4 / 3600.0);  // 1e-4 arcsec = 3 mm
  EXPECT_NEAR(p.lon_deg, buninyong.lon_deg, 1e-4 / 3600.0);
}

TEST(Geodesy, EcefOfExactPointsAndTheRoundTrip) {
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-9; };
  EXPECT_TRUE(near(geodetic_to_ecef({0, 0, 0}), {kWgs84A, 0, 0}));
  EXPECT_TRUE(near(geodetic_to_ecef({0, 90, 0}), {0, kWgs84A, 0}));
  EXPECT_TRUE(near(geodetic_to_ecef({0, 180, 100}), {-(kWgs84A + 100), 0, 0}));
  EXPECT_TRUE(near(geodetic_to_ecef({90, 0, 0}), {0, 0, kWgs84B}));
  EXPECT_TRUE(near(geodetic_to_ecef({-90, 0, 10}), {0, 0, -(kWgs84B + 10)}));
  EXPECT_NEAR(kWgs84B, 6356752.314245, 1e-6);  // the published semi-minor axis
  // ECEF -> geodetic (Bowring) inverts it to well below a millimetre, everywhere the robot could be.
  for (double lat = -89.5; lat <= 89.5; lat += 7.3)
    for (double lon = -179.0; lon <= 180.0; lon += 23.7)
      for (double h : {-100.0, 0.0, 250.0, 3000.0}) {
        const Geodetic g = ecef_to_geodetic(geodetic_to_ecef({lat, lon, h}));
        EXPECT_NEAR(g.lat_deg, lat, 1e-11) << lat << " " << lon << " " << h;
        EXPECT_NEAR(g.lon_deg, lon, 1e-11);
        EXPECT_NEAR(g.h, h, 1e-6);
      }
}

// The LIDO site (Laimburg, Ora, Italy): an approximate position, used only as a realistic latitude. Vincenty's
// points lie on the ellipsoid, so the comparisons put the datum there too (height 0); heights are checked apart.
const Geodetic kDatum{46.3821, 11.2883, 0.0};

TEST(Geodesy, TangentPlaneMatchesVincentyToMillimetres) {
  const LocalFrame frame(kDatum, 90.0);  // rows toward east: x = e, y = n
  double worst_horizontal = 0.0, worst_up = 0.0;
  for (double s : {1.0, 25.0, 100.0, 300.0, 500.0}) {
    for (double alpha = 0.0; alpha < 360.0; alpha += 22.5) {
      const Point p = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, alpha, s);
      const Eigen::Vector3d enu = frame.enu({p.lat_deg, p.lon_deg, kDatum.h});
      const double a = alpha * kDeg;
      worst_horizontal =
          std::max(worst_horizontal, std::hypot(enu.x() - s * std::sin(a), enu.y() - s * std::cos(a)));
      // Below the plane by s^2 / (2 R_alpha), Euler's normal-section radius at the datum.
      const double sl = std::sin(kDatum.lat_deg * kDeg);
      const double w = std::sqrt(1 - kWgs84E2 * sl * sl);
      const double M = kWgs84A * (1 - kWgs84E2) / (w * w * w), N = kWgs84A / w;
      const double r_alpha = 1.0 / (std::cos(a) * std::cos(a) / M + std::sin(a) * std::sin(a) / N);
      worst_up = std::max(worst_up, std::abs(enu.z() + s * s / (2 * r_alpha)));
      // And the inverse problem agrees on the distance of the chord's horizontal projection.
      double s_back = 0, alpha_back = 0;
      vincenty_inverse({kDatum.lat_deg, kDatum.lon_deg}, p, s_back, alpha_back);
      EXPECT_NEAR(s_back, s, 1e-6);
    }
  }
  EXPECT_LT(worst_horizontal, 1e-4) << "m: horizontal ENU against s (sin, cos) of the geodesic";
  EXPECT_LT(worst_up, 5e-5) << "m: the drop below the tangent plane against s^2 / (2 R_alpha)";
  // The curvature is real: 7 mm below the plane at 300 m, which a flat-earth shortcut would put on the plane.
  const Point p = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, 0.0, 300.0);
  EXPECT_NEAR(frame.enu({p.lat_deg, p.lon_deg, kDatum.h}).z(), -0.00708, 0.0001);
}

TEST(Geodesy, AtTheOrchardsHeightDistancesGrowByHOverR) {
  // Datum and points 262 m above the ellipsoid (the LIDO site): the frame measures distances at that height,
  // longer than on the ellipsoid by the factor 1 + h / R_alpha (4.1e-5: 12 mm over 300 m).
  const double h = 262.0;
  const LocalFrame frame({kDatum.lat_deg, kDatum.lon_deg, h}, 90.0);
  const double sl = std::sin(kDatum.lat_deg * kDeg);
  const double w = std::sqrt(1 - kWgs84E2 * sl * sl);
  const double M = kWgs84A * (1 - kWgs84E2) / (w * w * w), N = kWgs84A / w;
  for (double alpha = 0.0; alpha < 360.0; alpha += 30.0) {
    const Point p = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, alpha, 300.0);
    const Eigen::Vector3d enu = frame.enu({p.lat_deg, p.lon_deg, h});
    const double a = alpha * kDeg;
    const double r_alpha = 1.0 / (std::cos(a) * std::cos(a) / M + std::sin(a) * std::sin(a) / N);
    const double scale = 1.0 + h / r_alpha;
    EXPECT_NEAR(enu.x(), 300.0 * scale * std::sin(a), 1e-4) << alpha;
    EXPECT_NEAR(enu.y(), 300.0 * scale * std::cos(a), 1e-4) << alpha;
  }
}

TEST(Geodesy, HeightsAndTheDatumItself) {
  const LocalFrame frame(kDatum, 37.0);
  EXPECT_LT(frame.local(kDatum).norm(), 1e-9);
  const Eigen::Vector3d up = frame.local({kDatum.lat_deg, kDatum.lon_deg, kDatum.h + 12.5});
  EXPECT_NEAR(up.z(), 12.5, 1e-9);
  EXPECT_LT(std::hypot(up.x(), up.y()), 1e-9);
  // A height offset moves a point along its own normal: the distance between the two is the offset exactly.
  const Point p = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, 123.0, 400.0);
  const Eigen::Vector3d a = frame.local({p.lat_deg, p.lon_deg, kDatum.h}),
                        b = frame.local({p.lat_deg, p.lon_deg, kDatum.h + 2.0});
  EXPECT_NEAR((b - a).norm(), 2.0, 1e-9);
  EXPECT_NEAR(std::hypot(b.x() - a.x(), b.y() - a.y()), 2.0 * 400.0 / 6.37e6, 2e-6);  // tilted by s / R
}

TEST(Geodesy, RowBearingRotatesIntoTheOrchardFrame) {
  // A point 100 m along the rows is (100, 0); 3 m to the left of the rows' direction is (0, 3).
  for (double bearing : {0.0, 37.0, 90.0, 180.0, 271.5, -45.0}) {
    const LocalFrame frame(kDatum, bearing);
    const Point ahead = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, bearing, 100.0);
    const Point left = vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, bearing - 90.0, 3.0);
    const Eigen::Vector3d x = frame.local({ahead.lat_deg, ahead.lon_deg, kDatum.h});
    const Eigen::Vector3d y = frame.local({left.lat_deg, left.lon_deg, kDatum.h});
    EXPECT_NEAR(x.x(), 100.0, 1e-4) << bearing;
    EXPECT_NEAR(x.y(), 0.0, 1e-4) << bearing;
    EXPECT_NEAR(y.x(), 0.0, 1e-6) << bearing;
    EXPECT_NEAR(y.y(), 3.0, 1e-6) << bearing;
    // Headings: along the rows is 0, a bearing 90 degrees clockwise of them is -pi/2 (to the right).
    EXPECT_NEAR(frame.heading_of_bearing(bearing), 0.0, 1e-12);
    EXPECT_NEAR(frame.heading_of_bearing(bearing + 90.0), -kPi / 2, 1e-12);
    EXPECT_NEAR(frame.heading_of_enu_yaw((90.0 - bearing) * kDeg), 0.0, 1e-12);
  }
  // Round trip through the orchard frame.
  const LocalFrame frame(kDatum, 17.25);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(26, 8.1, 0.3), Eigen::Vector3d(-250, 400, -3), Eigen::Vector3d(0.001, 0, 0)}) {
    const Eigen::Vector3d back = frame.local(frame.geodetic_of_local(p));
    EXPECT_LT((back - p).norm(), 1e-6);
  }
}

TEST(Geodesy, WrapPi) {
  EXPECT_DOUBLE_EQ(wrap_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-7.0), -7.0 + 2 * kPi, 1e-15);
}

}  // namespace
}  // namespace trellis::drivers::geodesy
