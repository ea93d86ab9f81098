// Angle conventions shared by every law of the library.
//
// Frames follow the paper's Fig. 2: world X forward, Y left, Z up; the heading psi is measured about Z,
// counter-clockwise positive. Every angle that leaves a law is wrapped with wrap_angle() to (-pi, pi].
#pragma once

#include <cmath>
#include <numbers>

namespace trellis::laws {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Wraps an angle [rad] to the half-open interval (-pi, pi]. wrap_angle(pi) == pi, wrap_angle(-pi) == pi.
// Non-finite input gives NaN (never loops). Exact for inputs already in (-pi, pi].
inline double wrap_angle(double angle) {
  if (angle > -kPi && angle <= kPi) {
    return angle;
  }
  // m in [0, 2pi): pi - m lies in (-pi, pi].
  double m = std::fmod(kPi - angle, kTwoPi);
  if (m < 0.0) {
    m += kTwoPi;
  }
  return kPi - m;
}

// Signed smallest rotation from `from` to `to` [rad], in (-pi, pi].
inline double angle_difference(double to, double from) { return wrap_angle(to - from); }

}  // namespace trellis::laws
