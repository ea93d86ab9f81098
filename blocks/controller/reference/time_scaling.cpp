#include "blocks/controller/reference/time_scaling.h"

#include <cmath>

namespace trellis::laws {

const ParamTable<TimeScalingParams>& TimeScalingParams::param_table() {
  static const ParamTable<TimeScalingParams> table{
      real_field(&TimeScalingParams::a, "a", "m", Interval::at_least(0), "activation error a of Eq. (43)"),
      real_field(&TimeScalingParams::e_max, "e_max", "m", Interval::above(0),
                 "error ||e||_max at which the reference stops; > a"),
      real_field(&TimeScalingParams::eps_max, "eps_max", "", Interval::at_least(1), "largest speed-up factor"),
  };
  return table;
}

ParamErrors TimeScalingParams::validate() const {
  ParamErrors errors;
  if (!(e_max > a)) {
    errors.emplace_back("e_max", "e_max must be greater than a (e_max = " + with_unit(e_max, "m") + ", a = " +
                                     with_unit(a, "m") + ")");
  }
  if (mode != SpeedUpMode::printed && mode != SpeedUpMode::lead_aware) {
    errors.emplace_back("mode", "mode must be printed or lead_aware");
  }
  return errors;
}

// Eq. (43)
double time_scale_slowdown(double error_norm, const TimeScalingParams& params) {
  const double rho = params.a + 0.5 * (params.e_max - params.a);
  const double s = 3.0 / (rho - params.a);
  return 0.5 + 0.5 * std::tanh(s * (rho - error_norm));
}

// Open point 5 (derived, docs/paper.md)
double time_scale_speedup(double lead, const TimeScalingParams& params) {
  const double e0 = time_scale_slowdown(0.0, params);
  const double g = (e0 - time_scale_slowdown(std::abs(lead), params)) / e0;
  return 1.0 + (params.eps_max - 1.0) * g;
}

// Eqs. (42)-(43) with open point 5
double time_scale_factor(const BodyError& e, const TimeScalingParams& params) {
  if (params.mode == SpeedUpMode::printed || e.x >= 0.0) {
    return time_scale_slowdown(planar_error_norm(e), params);
  }
  return time_scale_slowdown(std::abs(e.y), params) * time_scale_speedup(-e.x, params);
}

// Eq. (42), discrete
double advance_time_parameter(double h, double epsilon, double T_s) {
  if (!(epsilon > 0.0)) {
    return h;
  }
  return h + epsilon * T_s;
}

// Eq. (42), chain rule
ReferenceRates time_scaled_rates(const ReferenceRates& per_unit_h, double epsilon) {
  return ReferenceRates{epsilon * per_unit_h.u_d, epsilon * per_unit_h.r_d};
}

}  // namespace trellis::laws
