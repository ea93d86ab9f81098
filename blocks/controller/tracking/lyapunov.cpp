#include "blocks/controller/tracking/lyapunov.h"

#include <cmath>

namespace trellis::laws {

const ParamTable<TrackingGains>& TrackingGains::param_table() {
  static const ParamTable<TrackingGains> table{
      real_field(&TrackingGains::k_x, "k_x", "1/s", Interval::above(0), "surge error gain of Eqs. (6), (18)"),
      real_field(&TrackingGains::k_psi, "k_psi", "rad/s", Interval::above(0), "heading error gain of Eqs. (6), (18)"),
  };
  return table;
}

// Eq. (6), erratum 1: the third term of r_c is y~_b u_d.
VelocityCommand lyapunov_tracking_law(const BodyError& e, const ReferenceRates& ref, const TrackingGains& gains) {
  return VelocityCommand{ref.u_d * std::cos(e.psi) + gains.k_x * e.x,
                         ref.r_d + gains.k_psi * std::sin(e.psi) + e.y * ref.u_d};
}

// Eq. (12), (20)
// 1 - cos(psi) is evaluated as 2 sin^2(psi / 2), which keeps full precision for small heading errors.
double tracking_lyapunov(const BodyError& e) {
  const double half_sin = std::sin(0.5 * e.psi);
  return 0.5 * e.x * e.x + 0.5 * e.y * e.y + 2.0 * half_sin * half_sin;
}

// Eq. (8)
BodyError body_error_rate(const BodyError& e, const ReferenceRates& ref, const VelocityCommand& cmd) {
  return BodyError{ref.u_d * std::cos(e.psi) - cmd.u + cmd.r * e.y, ref.u_d * std::sin(e.psi) - cmd.r * e.x,
                   ref.r_d - cmd.r};
}

}  // namespace trellis::laws
