// Vincenty's direct and inverse solutions of the geodesic problem on the ellipsoid (T. Vincenty, "Direct and
// inverse solutions of geodesics on the ellipsoid with application of nested equations", Survey Review 23(176),
// 1975): an independent reference for the drivers' geodesy, which goes through ECEF instead. Test code only.
#pragma once

#include <cmath>
#include <numbers>

#include "io/drivers/geodesy.h"

namespace trellis::drivers::geodesy::vincenty {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

inline double dms(double d, double m, double s) { return d + m / 60.0 + s / 3600.0; }

struct Point {
  double lat_deg, lon_deg;
};

// Vincenty's direct problem: from p1 along azimuth alpha1 (degrees clockwise from north) for s metres.
inline Point vincenty_direct(Point p1, double alpha1_deg, double s, double a = kWgs84A, double f = kWgs84F) {
  const double b = a * (1 - f);
  const double alpha1 = alpha1_deg * kDeg;
  const double tanU1 = (1 - f) * std::tan(p1.lat_deg * kDeg);
  const double cosU1 = 1 / std::sqrt(1 + tanU1 * tanU1), sinU1 = tanU1 * cosU1;
  const double sigma1 = std::atan2(tanU1, std::cos(alpha1));
  const double sinAlpha = cosU1 * std::sin(alpha1);
  const double cos2Alpha = 1 - sinAlpha * sinAlpha;
  const double u2 = cos2Alpha * (a * a - b * b) / (b * b);
  const double A = 1 + u2 / 16384 * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
  const double B = u2 / 1024 * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
  double sigma = s / (b * A), sigmaP = 0, cos2SigmaM = 0, sinSigma = 0, cosSigma = 0;
  for (int i = 0; i < 200 && (i == 0 || std::abs(sigma - sigmaP) > 1e-14); ++i) {
    cos2SigmaM = std::cos(2 * sigma1 + sigma);
    sinSigma = std::sin(sigma);
    cosSigma = std::cos(sigma);
    const double dSigma = B * sinSigma *
                          (cos2SigmaM + B / 4 *
                                            (cosSigma * (-1 + 2 * cos2SigmaM * cos2SigmaM) -
                                             B / 6 * cos2SigmaM * (-3 + 4 * sinSigma * sinSigma) *
                                                 (-3 + 4 * cos2SigmaM * cos2SigmaM)));
    sigmaP = sigma;
    sigma = s / (b * A) + dSigma;
  }
  cos2SigmaM = std::cos(2 * sigma1 + sigma);
  sinSigma = std::sin(sigma);
  cosSigma = std::cos(sigma);
  const double tmp = sinU1 * sinSigma - cosU1 * cosSigma * std::cos(alpha1);
  const double lat2 = std::atan2(sinU1 * cosSigma + cosU1 * sinSigma * std::cos(alpha1),
                                 (1 - f) * std::sqrt(sinAlpha * sinAlpha + tmp * tmp));
  const double lambda =
      std::atan2(sinSigma * std::sin(alpha1), cosU1 * cosSigma - sinU1 * sinSigma * std::cos(alpha1));
  const double C = f / 16 * cos2Alpha * (4 + f * (4 - 3 * cos2Alpha));
  const double L =
      lambda - (1 - C) * f * sinAlpha *
                   (sigma + C * sinSigma * (cos2SigmaM + C * cosSigma * (-1 + 2 * cos2SigmaM * cos2SigmaM)));
  return {lat2 / kDeg, p1.lon_deg + L / kDeg};
}

// Vincenty's inverse problem: distance and initial azimuth from p1 to p2.
inline void vincenty_inverse(Point p1, Point p2, double& s, double& alpha1_deg, double a = kWgs84A,
                             double f = kWgs84F) {
  const double b = a * (1 - f);
  const double L = (p2.lon_deg - p1.lon_deg) * kDeg;
  const double U1 = std::atan((1 - f) * std::tan(p1.lat_deg * kDeg)),
               U2 = std::atan((1 - f) * std::tan(p2.lat_deg * kDeg));
  const double sinU1 = std::sin(U1), cosU1 = std::cos(U1), sinU2 = std::sin(U2), cosU2 = std::cos(U2);
  double lambda = L, lambdaP = 0, sinSigma = 0, cosSigma = 0, sigma = 0, cos2Alpha = 0, cos2SigmaM = 0;
  for (int i = 0; i < 200 && (i == 0 || std::abs(lambda - lambdaP) > 1e-14); ++i) {
    const double sinLambda = std::sin(lambda), cosLambda = std::cos(lambda);
    sinSigma = std::sqrt(std::pow(cosU2 * sinLambda, 2) + std::pow(cosU1 * sinU2 - sinU1 * cosU2 * cosLambda, 2));
    cosSigma = sinU1 * sinU2 + cosU1 * cosU2 * cosLambda;
    sigma = std::atan2(sinSigma, cosSigma);
    const double sinAlpha = cosU1 * cosU2 * sinLambda / sinSigma;
    cos2Alpha = 1 - sinAlpha * sinAlpha;
    cos2SigmaM = cosSigma - 2 * sinU1 * sinU2 / cos2Alpha;
    const double C = f / 16 * cos2Alpha * (4 + f * (4 - 3 * cos2Alpha));
    lambdaP = lambda;
    lambda = L + (1 - C) * f * sinAlpha *
                     (sigma + C * sinSigma * (cos2SigmaM + C * cosSigma * (-1 + 2 * cos2SigmaM * cos2SigmaM)));
  }
  const double u2 = cos2Alpha * (a * a - b * b) / (b * b);
  const double A = 1 + u2 / 16384 * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
  const double B = u2 / 1024 * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
  const double dSigma = B * sinSigma *
                        (cos2SigmaM + B / 4 *
                                          (cosSigma * (-1 + 2 * cos2SigmaM * cos2SigmaM) -
                                           B / 6 * cos2SigmaM * (-3 + 4 * sinSigma * sinSigma) *
                                               (-3 + 4 * cos2SigmaM * cos2SigmaM)));
  s = b * A * (sigma - dSigma);
  alpha1_deg = std::atan2(cosU2 * std::sin(lambda), cosU1 * sinU2 - sinU1 * cosU2 * std::cos(lambda)) / kDeg;
}

}  // namespace trellis::drivers::geodesy::vincenty
