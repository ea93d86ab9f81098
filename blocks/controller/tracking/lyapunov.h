// Lyapunov trajectory-tracking law, Eq. (6) (with erratum 1), and its Lyapunov function, Eq. (12)/(20).
#pragma once

#include "runtime/param_table.h"
#include "blocks/library/types.h"
#include "blocks/controller/tracking/body_error.h"

namespace trellis::laws {

// Feed-forward of the desired trajectory: desired surge speed u_d [m/s] and yaw rate r_d [rad/s].
struct ReferenceRates {
  double u_d = 0.0;
  double r_d = 0.0;
};

// Gains of Eqs. (6) and (18). Defaults: Table III (field values).
struct TrackingGains {
  double k_x = 0.6;    // surge gain [1/s]; Theorem 1 asks > 1/2
  double k_psi = 1.7;  // yaw gain [rad/s]; Theorem 1 asks > 1/2

  static const ParamTable<TrackingGains>& param_table();  // every field's declaration (runtime/param_table.h)
};

// Eq. (6), erratum 1 applied (third yaw term y~_b u_d, not the printed ydot_b u_d):
//   u_c = u_d cos(psi~_b) + k_x x~_b
//   r_c = r_d + k_psi sin(psi~_b) + y~_b u_d
// With the error model (8) this gives Vdot = -k_x x~_b^2 - k_psi sin^2(psi~_b), Eq. (13) without disturbance.
VelocityCommand lyapunov_tracking_law(const BodyError& e, const ReferenceRates& ref, const TrackingGains& gains);

// Eq. (12) = Eq. (20): V = x~_b^2 / 2 + y~_b^2 / 2 + 1 - cos(psi~_b)  [m^2 mixed with dimensionless, as printed]
double tracking_lyapunov(const BodyError& e);

// Eq. (8): body-frame error dynamics of the undisturbed unicycle (1) tracking a reference moving with (u_d, r_d)
// and driven by the command (u, r). Returns d/dt [x~_b, y~_b, psi~_b]. Used by tests and by analysis tools.
BodyError body_error_rate(const BodyError& e, const ReferenceRates& ref, const VelocityCommand& cmd);

}  // namespace trellis::laws
