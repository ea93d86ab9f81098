#include "blocks/controller/tracking/lambda_scaling.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace trellis::laws {

namespace {
// 1 - cos(psi), exact to full precision for small psi.
double one_minus_cos(double psi) {
  const double s = std::sin(0.5 * psi);
  return 2.0 * s * s;
}
}  // namespace

const ParamTable<LambdaScalingParams>& LambdaScalingParams::param_table() {
  static const ParamTable<LambdaScalingParams> table{
      real_field(&LambdaScalingParams::c, "c", "", Interval::above(0), "level set V_lambda = c of Eqs. (16), (19)"),
  };
  return table;
}

// Eq. (17), written as lambda = (w + sqrt(w^2 + 2 c rho^2)) / (2c) with w = 1 - cos(psi~), rho^2 = x~^2 + y~^2,
// which is (17) with numerator and denominator divided by 2. No cancellation: w >= 0.
double lambda_on_level_set(const BodyError& e, double c) {
  const double w = one_minus_cos(e.psi);
  const double rho2 = e.x * e.x + e.y * e.y;
  return (w + std::sqrt(w * w + 2.0 * c * rho2)) / (2.0 * c);
}

// Eq. (15)
double scaled_lyapunov(const BodyError& e, double lambda) {
  const double rho2 = e.x * e.x + e.y * e.y;
  return rho2 / (2.0 * lambda * lambda) + one_minus_cos(e.psi) / lambda;
}

// Eq. (19), (20)
LambdaScaling lambda_scaling(const BodyError& e, const LambdaScalingParams& params) {
  LambdaScaling out;
  out.V = tracking_lyapunov(e);
  if (out.V <= params.c) {
    out.lambda = 1.0;
    out.V_lambda = out.V;
    out.active = false;
    return out;
  }
  // Mathematically > 1 for V > c; max() only absorbs rounding right at the level set.
  out.lambda = std::max(1.0, lambda_on_level_set(e, params.c));
  out.V_lambda = scaled_lyapunov(e, out.lambda);
  out.active = true;
  return out;
}

// Eq. (18), erratum 1 (y~_b u_d / lambda as the third yaw term).
VelocityCommand scaled_tracking_law(const BodyError& e, const ReferenceRates& ref, const TrackingGains& gains,
                                    double lambda) {
  const double inv = 1.0 / lambda;
  return VelocityCommand{ref.u_d * std::cos(e.psi) + gains.k_x * e.x * inv,
                         ref.r_d + gains.k_psi * std::sin(e.psi) * inv * inv + e.y * ref.u_d * inv};
}

// Derivation in docs/paper.md ("Command bounds of (18)"): rho / lambda <= sqrt(2c) and
// (y~/lambda)^2 + sin^2(psi~)/lambda <= 2c on and inside the level set; Cauchy-Schwarz on the two yaw terms.
CommandBounds scaled_command_bounds(const ReferenceRates& ref, const TrackingGains& gains, double c) {
  const double root = std::sqrt(2.0 * c);
  return CommandBounds{std::abs(ref.u_d) + gains.k_x * root,
                       std::abs(ref.r_d) + root * std::hypot(gains.k_psi, ref.u_d)};
}

// Derived from d/dt of c lambda^2 - w lambda - rho^2 / 2 = 0 along (8) with (18).
double lambda_rate_closed_loop(const BodyError& e, const TrackingGains& gains, double lambda, double c) {
  const double w = one_minus_cos(e.psi);
  const double rho2 = e.x * e.x + e.y * e.y;
  const double s = std::sin(e.psi);
  return -(gains.k_x * e.x * e.x + gains.k_psi * s * s) / (lambda * std::sqrt(w * w + 2.0 * c * rho2));
}

GainGuaranteeReport check_gain_guarantees(const TrackingGains& gains, const LambdaScalingParams& scaling,
                                          const BodyError& worst_error) {
  GainGuaranteeReport rep;
  rep.theorem1 = gains.k_x > 0.5 && gains.k_psi > 0.5;
  const LambdaScaling worst = lambda_scaling(worst_error, scaling);
  rep.lambda_max = worst.lambda;
  const double lx = gains.k_x > 0.5 ? std::cbrt(1.0 / (2.0 * gains.k_x - 1.0)) : kInf;
  const double lpsi = gains.k_psi > 0.0 ? 1.0 / (2.0 * gains.k_psi) : kInf;
  rep.lambda_star = std::max(lx, lpsi);
  if (!worst.active) {
    rep.theorem2 = Theorem2Status::not_needed;
  } else if (rep.lambda_star <= 1.0) {
    rep.theorem2 = Theorem2Status::holds;
  } else if (rep.lambda_star < rep.lambda_max) {
    rep.theorem2 = Theorem2Status::holds_partly;
  } else {
    rep.theorem2 = Theorem2Status::given_up;
  }

  std::ostringstream os;
  os.precision(3);
  os << "Theorem 1 (law (6), needs k_x > 1/2 and k_psi > 1/2): "
     << (rep.theorem1 ? "holds" : "GIVEN UP") << " with k_x = " << gains.k_x << " 1/s, k_psi = " << gains.k_psi
     << " rad/s.\n";
  os << "Theorem 2 (law (18), needs k_x > 1/2 + 1/(2 lambda^3) and k_psi > 1/(2 lambda)): ";
  switch (rep.theorem2) {
    case Theorem2Status::not_needed:
      os << "not needed: the worst error of interest has V = " << worst.V << " <= c = " << scaling.c
         << ", so lambda stays 1.";
      break;
    case Theorem2Status::holds:
      os << "holds for every lambda in (1, " << rep.lambda_max << "] (worst error, c = " << scaling.c << ").";
      break;
    case Theorem2Status::holds_partly:
      os << "GIVEN UP for 1 < lambda <= " << rep.lambda_star << ", holds for lambda in (" << rep.lambda_star
         << ", " << rep.lambda_max << "] (worst error, c = " << scaling.c << ").";
      break;
    case Theorem2Status::given_up:
      os << "GIVEN UP for every lambda in (1, " << rep.lambda_max << "] (";
      if (std::isinf(rep.lambda_star)) {
        os << "k_x <= 1/2: no lambda satisfies them";
      } else {
        os << "they need lambda > " << rep.lambda_star;
      }
      os << "; c = " << scaling.c << ").";
      break;
  }
  if (rep.theorem2 != Theorem2Status::not_needed) {
    os << "\nRe-derived (docs/paper.md, Theorem 2): k_x > 1/2 and k_psi > 1/2 already make lambda decrease up to "
          "the disturbance term: "
       << (rep.theorem1 ? "holds." : "GIVEN UP.");
  }
  rep.text = os.str();
  return rep;
}

}  // namespace trellis::laws
