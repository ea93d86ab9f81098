// Reference time scaling, Eqs. (42)-(43) and Fig. 4, with the speed-up case the paper leaves open
// (PAPER-NOTES open point 5; docs/paper.md).
#pragma once

#include "runtime/param_table.h"
#include "blocks/controller/tracking/body_error.h"
#include "blocks/controller/tracking/lyapunov.h"

namespace trellis::laws {

enum class SpeedUpMode {
  // Eq. (43) of ||e|| everywhere, as printed: the reference also slows down when the robot is ahead of it.
  printed,
  // Default. Eq. (43) of ||e|| when x~_b >= 0 (reference ahead); when x~_b < 0 (robot ahead),
  // Eq. (43) of |y~_b| times a speed-up factor that is 1 at x~_b = 0 and rises to eps_max with |x~_b|.
  lead_aware,
};

struct TimeScalingParams {
  double a = 2.0;         // activation error [m]. Fig. 4 and Exp 8: 2 m.
  double e_max = 4.0;     // ||e||_max, error at which the reference stops [m], > a. Fig. 4: 4 m.
  double eps_max = 1.25;  // largest speed-up factor (lead_aware) [-]; 1 disables speed-up.
  SpeedUpMode mode = SpeedUpMode::lead_aware;

  static const ParamTable<TimeScalingParams>& param_table();  // every field's declaration (runtime/param_table.h)
  ParamErrors validate() const;  // the cross-field checks
};

// Eq. (43): epsilon = 1/2 + 1/2 tanh(s (rho - ||e||)), rho = a + (||e||_max - a) / 2, s = 3 / (rho - a).
// In (0, 1); Fig. 4: epsilon(rho) = 1/2, epsilon(a) = 1/2 + tanh(3)/2, epsilon(e_max) = 1/2 - tanh(3)/2.
double time_scale_slowdown(double error_norm, const TimeScalingParams& params);

// Derived (open point 5): speed-up factor for a robot `lead` metres ahead of the reference (lead = -x~_b >= 0):
//   sigma = 1 + (eps_max - 1) (eps(0) - eps(lead)) / eps(0),  eps = Eq. (43).
// sigma(0) = 1 exactly, non-decreasing, in [1, eps_max); it mirrors (43): flat below a, half-way at rho.
double time_scale_speedup(double lead, const TimeScalingParams& params);

// The time-scale factor epsilon >= 0 of Eq. (42) for a body-frame error (x~_b, y~_b), per params.mode.
// Continuous in (x~_b, y~_b) everywhere (lead_aware: both branches equal Eq. (43) of |y~_b| at x~_b = 0).
double time_scale_factor(const BodyError& e, const TimeScalingParams& params);

// Eq. (42) in discrete time: h_{k+1} = h_k + epsilon T_s, T_s = 1 / F_c [s]. A negative or NaN epsilon does
// not advance h, so h never runs backwards.
double advance_time_parameter(double h, double epsilon, double T_s);

// Chain rule of Eq. (42): the reference moves in controller time t at d x_d / dt = epsilon d x_d / dh, so the
// feed-forward the tracking law (6)/(18) needs is (epsilon u_d, epsilon r_d) when u_d, r_d are given per unit h
// (as WaypointReference gives them). docs/paper.md, "Feed-forward under time scaling".
ReferenceRates time_scaled_rates(const ReferenceRates& per_unit_h, double epsilon);

}  // namespace trellis::laws
