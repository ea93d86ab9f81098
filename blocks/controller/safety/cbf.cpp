#include "blocks/controller/safety/cbf.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {

const ParamTable<CbfParams>& CbfParams::param_table() {
  static const ParamTable<CbfParams> table{
      real_field(&CbfParams::K, "K", "1/s", Interval::at_least(0), "barrier growth constant of J = K B + C, Eq. (31)"),
      real_field(&CbfParams::C, "C", "1/(m^2 s)", Interval::at_least(0),
                 "relaxation constant of J = K B + C, Eq. (31)"),
      real_field(&CbfParams::k_cbf, "k_cbf", "", Interval::at_least(0), "turning gain of Eq. (32)"),
      real_field(&CbfParams::r_max, "r_max", "rad/s", Interval::above(0),
                 "yaw-rate scale of the turning term, Eq. (32)"),
      real_field(&CbfParams::q_floor, "q_floor", "m^2", Interval::above(0), "floor on q_i inside a safe circle"),
      real_field(&CbfParams::lgb_floor, "lgb_floor", "1/m^3", Interval::above(0), "floor on |L_gB_0| in Eq. (32)"),
      real_field(&CbfParams::rate_fraction, "rate_fraction", "", Interval::closed(0, 1),
                 "B_dot = rate_fraction * J while active (0: the printed B_dot = 0)"),
  };
  return table;
}

ParamErrors CbfParams::validate() const {
  ParamErrors errors;
  if (preferred_side != TurnSide::left && preferred_side != TurnSide::right) {
    errors.emplace_back("preferred_side", "preferred_side must be left or right");
  }
  return errors;
}

// Eqs. (26), (28), (29); erratum 2 (plus sign of the obstacle-motion term), erratum 3 (dB/dpsi = 0).
BarrierState barrier_state(const Pose2& pose, const ObstacleSet& obstacles, const CbfParams& params) {
  BarrierState b;
  double best_clearance = kInf;
  const std::size_t n = std::min(obstacles.count, kMaxObstacles);
  for (std::size_t i = 0; i < n; ++i) {
    const Obstacle& o = obstacles.items[i];
    const double dx = pose.x - o.x;
    const double dy = pose.y - o.y;
    const double d2 = dx * dx + dy * dy;
    const double q = d2 - o.r_safe * o.r_safe;
    if (q <= 0.0) {
      ++b.violations;
    }
    const double clearance = std::sqrt(d2) - o.r_safe;
    if (clearance < best_clearance) {
      best_clearance = clearance;
      b.nearest = static_cast<int>(i);
      b.nearest_q = q;
    }
    const double qe = std::max(q, params.q_floor);
    const double inv_q = 1.0 / qe;
    const double inv_q2 = inv_q * inv_q;
    b.B += inv_q;                                              // (26)
    b.dB_dx += -2.0 * dx * inv_q2;                             // d(1/q)/dx = -q_x / q^2
    b.dB_dy += -2.0 * dy * inv_q2;
    b.obstacle_rate += 2.0 * (dx * o.vx + dy * o.vy) * inv_q2;  // (29), corrected sign
  }
  b.LgB0 = b.dB_dx * std::cos(pose.psi) + b.dB_dy * std::sin(pose.psi);  // (28)
  return b;
}

// Eq. (27)
double barrier_rate(const BarrierState& b, const VelocityCommand& u) { return b.LgB0 * u.u + b.obstacle_rate; }

// Eq. (30)
double cbf_term_I(const BarrierState& b, const VelocityCommand& u_c) { return barrier_rate(b, u_c); }

// Eq. (31)
double cbf_term_J(const BarrierState& b, const CbfParams& params) { return params.K * b.B + params.C; }

// Eq. (32), erratum 3; surge part drives B_dot to rate_fraction * J (docs/paper.md)
CbfOutput cbf_avoidance(const Pose2& pose, const VelocityCommand& u_c, const ObstacleSet& obstacles,
                        const CbfParams& params) {
  const BarrierState b = barrier_state(pose, obstacles, params);
  CbfOutput out;
  out.B = b.B;
  out.LgB0 = b.LgB0;
  out.I = cbf_term_I(b, u_c);
  out.J = cbf_term_J(b, params);
  out.violations = b.violations;
  out.nearest = b.nearest;
  out.nearest_q = b.nearest_q;
  out.active = out.I > out.J;
  if (!out.active) {
    return out;
  }
  // Pseudo-inverse of L_gB = [L0, 0] with its singular value floored: exactly 1/L0 for |L0| >= lgb_floor,
  // linear through 0 below it: continuous in L0 and bounded by 1 / lgb_floor.
  const double L0 = b.LgB0;
  const double inv = L0 / std::max(L0 * L0, params.lgb_floor * params.lgb_floor);
  out.H = (out.I - out.J) * inv;
  const double sigma = params.preferred_side == TurnSide::left ? 1.0 : -1.0;
  // On or inside a safe circle no approach is allowed at all: B_dot is driven to 0 (beta = 0).
  const double beta = b.violations > 0 ? 0.0 : params.rate_fraction;
  out.u_o.u = -(out.I - beta * out.J) * inv;
  out.u_o.r = sigma * params.k_cbf * params.r_max * std::tanh(out.H / params.r_max);
  return out;
}

}  // namespace trellis::laws
