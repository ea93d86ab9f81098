// Geometric lambda-scaling of the tracking law, Eqs. (15)-(20), its command bounds, and the gain checks of
// Theorems 1 and 2 (PAPER-NOTES open point 7).
#pragma once

#include <string>

#include "runtime/param_table.h"
#include "blocks/library/types.h"
#include "blocks/controller/tracking/body_error.h"
#include "blocks/controller/tracking/lyapunov.h"

namespace trellis::laws {

struct LambdaScalingParams {
  double c = 0.8;  // level of V above which the law is scaled, Eqs. (16), (19) [same unit as V].
                   // Table III (field): 0.8; simulation Exp 1: 0.7.
  static const ParamTable<LambdaScalingParams>& param_table();  // every field's declaration (runtime/param_table.h)
};

struct LambdaScaling {
  double lambda = 1.0;    // Eq. (19), >= 1
  double V = 0.0;         // Eq. (20), unscaled
  double V_lambda = 0.0;  // Eq. (15) at this lambda: = V when V <= c, = c when V > c
  bool active = false;    // V > c
};

// Eq. (17): the positive root of V_lambda = c (16), lambda = (2(1 - cos psi~) + sqrt(Delta)) / (4c),
// Delta = 4(1 - cos psi~)^2 + 8c(x~^2 + y~^2). Defined for every error; equals 1 exactly when V = c.
double lambda_on_level_set(const BodyError& e, double c);

// Eq. (15): V_lambda = (x~^2 + y~^2) / (2 lambda^2) + (1 - cos psi~) / lambda.
double scaled_lyapunov(const BodyError& e, double lambda);

// Eq. (19), (20): lambda = 1 for V <= c, Eq. (17) for V > c; also reports V and V_lambda.
LambdaScaling lambda_scaling(const BodyError& e, const LambdaScalingParams& params);

// Eq. (18), erratum 1 carried over (third yaw term y~_b u_d / lambda):
//   u_lambda = u_d cos(psi~) + k_x x~ / lambda
//   r_lambda = r_d + k_psi sin(psi~) / lambda^2 + y~ u_d / lambda
// With lambda = 1 this is Eq. (6) exactly.
VelocityCommand scaled_tracking_law(const BodyError& e, const ReferenceRates& ref, const TrackingGains& gains,
                                    double lambda);

// Derived (docs/paper.md, "Command bounds of (18)"): for every error, with lambda from Eq. (19),
//   |u_lambda| <= |u_d| + k_x sqrt(2c)
//   |r_lambda| <= |r_d| + sqrt(2c (k_psi^2 + u_d^2))   (<= |r_d| + (k_psi + |u_d|) sqrt(2c))
struct CommandBounds {
  double u_abs_max = 0.0;  // [m/s]
  double r_abs_max = 0.0;  // [rad/s]
};
CommandBounds scaled_command_bounds(const ReferenceRates& ref, const TrackingGains& gains, double c);

// Derived (replaces Eqs. (21), (22), (25), which print lambda where lambda_dot is meant): time derivative of
// lambda (17) along the undisturbed closed loop (8) with (18), while V > c:
//   lambda_dot = -(k_x x~^2 + k_psi sin^2 psi~) / (lambda sqrt((1 - cos psi~)^2 + 2c(x~^2 + y~^2))) <= 0.
double lambda_rate_closed_loop(const BodyError& e, const TrackingGains& gains, double lambda, double c);

// Which stability guarantee a gain set keeps (open point 7), for a worst error of interest: Eq. (14) for
// Theorem 1, Eqs. (24), (25) for Theorem 2.
//   Theorem 1 (law (6), V <= c):              k_x > 1/2 and k_psi > 1/2.
//   Theorem 2 (law (18), V > c, lambda > 1):  k_x > 1/2 + 1/(2 lambda^3) and k_psi > 1/(2 lambda),
//   which holds exactly for lambda > lambda_star = max((2 k_x - 1)^(-1/3), 1/(2 k_psi)) (inf if k_x <= 1/2).
// The report checks the printed conditions and adds the re-derived one (docs/paper.md): Theorem 1's gains
// suffice for Theorem 2 as well.
enum class Theorem2Status {
  not_needed,    // the worst error has V <= c: the scaling never activates
  holds,         // conditions hold for every lambda in (1, lambda_max]
  holds_partly,  // they hold only for lambda in (lambda_star, lambda_max]
  given_up,      // they hold for no lambda in (1, lambda_max]
};

struct GainGuaranteeReport {
  bool theorem1 = false;
  Theorem2Status theorem2 = Theorem2Status::not_needed;
  double lambda_max = 1.0;   // lambda (19) of the worst error
  double lambda_star = 1.0;  // Theorem 2 holds for lambda > lambda_star (inf: never)
  std::string text;          // one line per finding, printable as a loader warning
  bool all_hold() const { return theorem1 && (theorem2 == Theorem2Status::not_needed || theorem2 == Theorem2Status::holds); }
};

GainGuaranteeReport check_gain_guarantees(const TrackingGains& gains, const LambdaScalingParams& scaling,
                                          const BodyError& worst_error);

}  // namespace trellis::laws
