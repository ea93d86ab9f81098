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
      real_field(&CbfParams::surge_limit, "surge_limit", "m/s", Interval::above(0),
                 "the surge of u_c + u_o is kept within +-surge_limit, or within u_c's own surge where that is larger "
                 "(the robot base's max_u, D23; a huge value gives the unbounded law of D8; D26)"),
      real_field(&CbfParams::rate_fraction, "rate_fraction", "", Interval::closed(0, 1),
                 "B_dot = rate_fraction * J while active (0: the printed B_dot = 0)"),
      real_field(&CbfParams::dead_ahead_angle, "dead_ahead_angle", "rad", Interval::closed(0, 1.5707963267948966),
                 "stall_repair: obstacles within this angle of the heading keep the preferred turning side; beyond "
                 "it a turn that would point the robot further into the barrier, against a tracker turning the other "
                 "way, joins the tracker (D25)"),
      real_field(&CbfParams::recovery_gain, "recovery_gain", "1/s", Interval::at_least(0),
                 "stall_repair: inside a safe circle, outward speed per metre of depth (D25)"),
      real_field(&CbfParams::recovery_speed, "recovery_speed", "m/s", Interval::at_least(0),
                 "stall_repair: cap of the outward speed inside a safe circle (D25)"),
      real_field(&CbfParams::precedence_band, "precedence_band", "", Interval::above(0),
                 "yaw_precedence: the opposing tracker yaw is taken out in full once I >= (1 + band) J, in part "
                 "between J and that (continuity at activation, D24)"),
      real_field(&CbfParams::precedence_speed, "precedence_speed", "m/s", Interval::above(0),
                 "yaw_precedence: in full while the surge of u_c + u_o is at most this speed, none from twice it "
                 "(a robot that moves is not held by the cancellation, D24)"),
      real_field(&CbfParams::cancel_ratio, "cancel_ratio", "", Interval{0, 1, true, true},
                 "'cancelling' when the yaw of u_c + u_o is below this fraction of the turning term (D24)"),
      real_field(&CbfParams::creep_speed, "creep_speed", "m/s", Interval::above(0),
                 "'cancelling' only while the surge of u_c + u_o is below this speed (D24)"),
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
  b.dLgB0_dpsi = -b.dB_dx * std::sin(pose.psi) + b.dB_dy * std::cos(pose.psi);
  return b;
}

// Eq. (27)
double barrier_rate(const BarrierState& b, const VelocityCommand& u) { return b.LgB0 * u.u + b.obstacle_rate; }

// Eq. (30)
double cbf_term_I(const BarrierState& b, const VelocityCommand& u_c) { return barrier_rate(b, u_c); }

// Eq. (31)
double cbf_term_J(const BarrierState& b, const CbfParams& params) { return params.K * b.B + params.C; }

namespace {

// D25: the turning side. The preferred turn is kept while it does not point the robot further into the barrier
// (sigma dL0/dpsi <= 0), while the obstacles are ahead (|dL0/dpsi| <= tan(dead_ahead_angle) L0: for one obstacle,
// dL0/dpsi / L0 = tan of its bearing off the heading), and while the tracker turns the same way (the robot then
// sweeps across the obstacle's front, as the printed law does in a headland turn). Otherwise the preferred turn
// would swing the heading through the obstacle against a tracker that already turns towards the nearer tangent:
// the two cancel and the robot stands on the safe circle (the stall). The turn then joins the tracker's.
bool turns_away(const BarrierState& b, double sigma, double r_c, const CbfParams& p) {
  return p.stall_repair && b.LgB0 > 0.0 && sigma * b.dLgB0_dpsi > std::tan(p.dead_ahead_angle) * b.LgB0 &&
         sigma * r_c < 0.0;
}

// D25: surge on or inside a safe circle (nearest obstacle's q <= 0): the part of (32) that holds B (beta = 0)
// plus a recovery along the nearest obstacle's outward normal, v_out (h . n_out), which moves the robot out at
// v_out (h . n_out)^2 >= 0 forward or backward, whichever way it faces, and vanishes on the circle itself.
double recovery_surge(const Pose2& pose, const ObstacleSet& obstacles, const BarrierState& b, const CbfParams& p) {
  const Obstacle& o = obstacles.items[static_cast<std::size_t>(b.nearest)];
  const double dx = pose.x - o.x;
  const double dy = pose.y - o.y;
  const double d = std::sqrt(dx * dx + dy * dy);
  if (d == 0.0) return 0.0;  // at the centre every direction is out; the turning term picks one
  const double depth = o.r_safe - d;
  const double v_out = std::min(p.recovery_speed, p.recovery_gain * std::max(depth, 0.0));
  return v_out * (dx * std::cos(pose.psi) + dy * std::sin(pose.psi)) / d;
}

// D26: the surge of u_c + u_o clamped to what the base executes, [-limit, limit], widened to include u_c's own surge
// so that the clamp never takes away from u_c what the barrier did not ask for. B_dot = L0 u + obstacle_rate is
// linear in the surge u, so when the clamp acts the target lies beyond the interval, no surge in it reaches the
// target B_dot, and the endpoint towards the target is the surge in it with the least B_dot (<= I, as u_c is in it).
double bounded_surge_correction(double u_c, double u_o, double limit) {
  const double lo = std::min(-limit, u_c), hi = std::max(limit, u_c);
  const double u = u_c + u_o;
  if (u > hi) return hi - u_c;
  if (u < lo) return lo - u_c;
  return u_o;  // unchanged, bit for bit, where the law stays within the interval
}

}  // namespace

// Eq. (32), erratum 3; surge part drives B_dot to rate_fraction * J (D7) within the base's surge (D26); D24 and D25
// (docs/paper.md)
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
  out.turned_away = turns_away(b, sigma, u_c.r, params);
  const double side = out.turned_away ? -sigma : sigma;
  out.r_turn = side * params.k_cbf * params.r_max * std::tanh(out.H / params.r_max);
  if (!params.stall_repair) {
    // On or inside a safe circle no approach is allowed at all: B_dot is driven to 0 (beta = 0, D9).
    const double beta = b.violations > 0 ? 0.0 : params.rate_fraction;
    out.u_o.u = -(out.I - beta * out.J) * inv;
  } else if (b.nearest_q > 0.0) {
    // beta fades to 0 over the last q_floor before the circle, where the floored barrier no longer shrinks the
    // creep beta J / L0 with q: the surge then meets the recovery below continuously at q = 0.
    const double beta = params.rate_fraction * std::min(1.0, b.nearest_q / params.q_floor);
    out.u_o.u = -(out.I - beta * out.J) * inv;
  } else {
    out.u_o.u = -out.I * inv + recovery_surge(pose, obstacles, b, params);
  }
  out.u_o.u = bounded_surge_correction(u_c.u, out.u_o.u, params.surge_limit);  // D26
  // D24: while active the turning term takes precedence over a tracker yaw that opposes it, where the sum of the
  // two would leave the robot creeping. The share of that yaw taken out grows from 0 at activation (I = J, where
  // r_turn = 0 too, so the yaw stays continuous there) to all of it once I >= (1 + precedence_band) J, and from 0
  // at a surge of 2 precedence_speed to all of it at precedence_speed and below (faster, the printed sum is kept).
  const double u_a = u_c.u + out.u_o.u;
  const bool opposed = u_c.r * out.r_turn < 0.0;
  const double band = params.precedence_band * out.J;
  const double past_activation = band > 0.0 ? std::min(1.0, (out.I - out.J) / band) : 1.0;
  const double creeping = std::clamp(2.0 - std::abs(u_a) / params.precedence_speed, 0.0, 1.0);
  const double share = params.yaw_precedence && opposed ? past_activation * creeping : 0.0;
  out.u_o.r = share > 0.0 ? out.r_turn - share * u_c.r : out.r_turn;
  const double r_a = u_c.r + out.u_o.r;
  out.cancelling = opposed && std::abs(r_a) < params.cancel_ratio * std::abs(out.r_turn) &&
                   std::abs(u_a) < params.creep_speed;
  return out;
}

}  // namespace trellis::laws
