// Relaxed time-varying control barrier function for n static and moving circular obstacles, Eqs. (26)-(32),
// with errata 2 (sign of the obstacle-motion term (29)) and 3 (L_gB = [L_gB_0, 0], frame-independent turning side),
// and two repairs of the printed law that can each be switched off (docs/paper.md D24, D25).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include "runtime/param_table.h"
#include "blocks/library/types.h"

namespace trellis::laws {

inline constexpr std::size_t kMaxObstacles = 16;

// A circular obstacle, Eq. (5), with its velocity and safe radius; world frame, SI units.
struct Obstacle {
  double x = 0.0;       // [m]
  double y = 0.0;       // [m]
  double vx = 0.0;      // x_dot_oi [m/s]
  double vy = 0.0;      // y_dot_oi [m/s]
  double r_safe = 0.6;  // r_safe,i [m], > 0 (Table III: 0.6)
};

// Fixed-capacity obstacle list (no allocation). Only items[0 .. count) are used.
struct ObstacleSet {
  std::array<Obstacle, kMaxObstacles> items{};
  std::size_t count = 0;

  // Appends; returns false (and changes nothing) when full.
  bool push(const Obstacle& o) {
    if (count >= kMaxObstacles) {
      return false;
    }
    items[count++] = o;
    return true;
  }
};

// The obstacle of one slot of an obstacles signal, [x, y, vx, vy, r_safe] at `fields`; none for an empty slot
// (r_safe <= 0) or a slot with a non-finite field. Shared by the blocks that read world.obstacles' records.
inline std::optional<Obstacle> obstacle_in_slot(const double* fields) {
  const Obstacle o{fields[0], fields[1], fields[2], fields[3], fields[4]};
  const bool finite = std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.vx) && std::isfinite(o.vy) &&
                      std::isfinite(o.r_safe);
  if (!finite || !(o.r_safe > 0.0)) return std::nullopt;
  return o;
}

// The side the avoidance turn prefers while approaching, independent of any frame convention:
// left = counter-clockwise seen from above (r > 0 about Z up, Fig. 2). The paper's default is left.
enum class TurnSide { left, right };

struct CbfParams {
  double K = 0.08;         // CBF boundary constant of J = K B + C, Eq. (31) [1/s]. Table III.
  double C = 0.01;         // CBF relaxation constant, Eq. (31) [1/(m^2 s)]. Table III.
  double k_cbf = 1.0;      // turning gain of Eq. (32) [-]. Not in the paper: docs/paper.md.
  double r_max = 1.0;      // yaw-rate scale and bound of the turning term of Eq. (32) [rad/s].
                           // Not in Table III: docs/paper.md.
  double q_floor = 1e-3;   // floor on q_i = d_i^2 - r_i^2 [m^2]: on or inside a safe circle the
                           // barrier is evaluated at q_floor (no inf/NaN), see docs/paper.md.
  double lgb_floor = 1e-2; // floor on |L_gB_0| [1/m^3]: below it the surge authority of (32)
                           // fades linearly to zero instead of dividing by ~0, see docs/paper.md.
  double surge_limit = 1.0;  // [m/s] D26: the surge of u_c + u_o is kept within +-surge_limit (the base's max_u,
                             // D23) or within u_c's own surge where that is larger; 1e9: the unbounded law of D8
  double rate_fraction = 0.5;  // beta [-]: while active, u_o drives B_dot to beta J. beta = 0 is the
                               // printed (32) (B_dot = 0), which stops the robot dead at static obstacles and
                               // deadlocks against the tracking law; docs/paper.md.
  TurnSide preferred_side = TurnSide::left;
  // D25, no stall on the safe circle. false: the law of D7-D9 (the preferred side always; beta forced to 0 on or
  // inside a safe circle).
  bool stall_repair = true;
  double dead_ahead_angle = 0.785;  // [rad] obstacles within this angle of the heading keep the preferred turn
                                    // even when it points further into the barrier; beyond it, against a tracker
                                    // turning away, the turn goes away with the tracker
  double recovery_gain = 2.0;       // [1/s] on or inside a safe circle: outward speed per metre of depth,
  double recovery_speed = 0.2;      // [m/s] capped at this speed
  // D24, no silent cancellation. false: u_o.r is the turning term alone, whatever the tracker's yaw is.
  bool yaw_precedence = true;
  double precedence_band = 0.1;  // [-] the opposing tracker yaw is taken out in full once I >= (1 + band) J ...
  double precedence_speed = 0.3;  // [m/s] ... and the surge of u_c + u_o is at most this (none at twice this)
  double cancel_ratio = 0.25;  // [-] 'cancelling' when |yaw of u_c + u_o| < cancel_ratio |r_turn| against the
                               // tracker's yaw ...
  double creep_speed = 0.1;    // [m/s] ... while |surge of u_c + u_o| < creep_speed

  static const ParamTable<CbfParams>& param_table();  // every field's declaration (runtime/param_table.h)
  ParamErrors validate() const;  // preferred_side is one of the enum's values
};

// The barrier and its derivatives at one pose and time.
struct BarrierState {
  double B = 0.0;              // Eq. (26) [1/m^2]
  double dB_dx = 0.0;          // dB/dx [1/m^3]
  double dB_dy = 0.0;          // dB/dy [1/m^3]; dB/dpsi = 0
  double LgB0 = 0.0;           // Eq. (28): dB/dx cos(psi) + dB/dy sin(psi) [1/m^3]; L_gB_1 = 0
  double dLgB0_dpsi = 0.0;     // -dB/dx sin(psi) + dB/dy cos(psi) [1/m^3]: > 0 when a left turn raises L_gB_0
  double obstacle_rate = 0.0;  // Eq. (29), corrected sign: sum_i dB/dx_oi . xdot_oi [1/(m^2 s)]
  std::size_t violations = 0;  // obstacles with q_i <= 0 (robot on or inside the safe circle)
  int nearest = -1;            // index of the obstacle with the smallest clearance d_i - r_i, -1 if none
  double nearest_q = kInf;     // its q_i = d_i^2 - r_i^2 [m^2] (unfloored; Eq. (48) uses it)
};

// Eqs. (26), (28), (29) with q_i = (x - x_oi)^2 + (y - y_oi)^2 - r_i^2 and B_i = 1 / q_i:
//   dB/dx = sum -2 (x - x_oi) / q_i^2,   dB/dy = sum -2 (y - y_oi) / q_i^2,   dB/dpsi = 0
//   L_gB  = [dB/dx cos psi + dB/dy sin psi, 0]                                       (28), erratum 3
//   dL_gB_0/dpsi = -dB/dx sin psi + dB/dy cos psi      (which turn points the robot further into the barrier)
//   sum dB/dx_oi . xdot_oi = + sum 2 ((x - x_oi) xdot_oi + (y - y_oi) ydot_oi) / q_i^2   (29), erratum 2
// Each q_i is floored at params.q_floor (the radial direction is kept), so the result is finite everywhere.
BarrierState barrier_state(const Pose2& pose, const ObstacleSet& obstacles, const CbfParams& params);

// Eq. (27): B_dot = L_gB u + sum dB/dx_oi . xdot_oi for a command u (only its surge part matters).
double barrier_rate(const BarrierState& b, const VelocityCommand& u);

// Eq. (30): I = L_gB u_c + sum dB/dx_oi . xdot_oi (= B_dot under u_c alone).
double cbf_term_I(const BarrierState& b, const VelocityCommand& u_c);

// Eq. (31): J = K B + C.
double cbf_term_J(const BarrierState& b, const CbfParams& params);

struct CbfOutput {
  VelocityCommand u_o;         // Eq. (32)
  double B = 0.0;              // Eq. (26)
  double I = 0.0;              // Eq. (30)
  double J = 0.0;              // Eq. (31)
  double H = 0.0;              // turning argument of Eq. (32) [m/s]
  double r_turn = 0.0;         // the turning term of Eq. (32) [rad/s], its side chosen by D25
  double LgB0 = 0.0;           // Eq. (28)
  bool active = false;         // I > J
  bool turned_away = false;    // D25 turned to the side opposite to the preferred one
  bool cancelling = false;     // D24: active, the tracker's yaw opposes r_turn and the two cancel while the robot
                               // creeps: |u_c.r + u_o.r| < cancel_ratio |r_turn| and |u_c.u + u_o.u| < creep_speed
  std::size_t violations = 0;  // see BarrierState
  int nearest = -1;
  double nearest_q = kInf;
};

// Eq. (32) with erratum 3. With L_gB = [L0, 0] and n(L0) = L0 / max(L0^2, lgb_floor^2) (= 1/L0 when
// |L0| >= lgb_floor), beta = rate_fraction:
//   I <= J:  u_o = 0
//   I >  J:  u_o.u  = -(I - beta J) n(L0)    (B_dot under u_c + u_o is beta J when |L0| >= floor; the printed
//                                             surge part -I / L0 is beta = 0, B_dot = 0)
//            H      = (I - J) n(L0)
//            r_turn = s k_cbf r_max tanh(H / r_max),  s = sigma = +1 for left, -1 for right;
//            u_o.r  = r_turn.
// The printed yaw term, -k_cbf r_max tanh(H / r_max), is sigma = -1 with Z up (a right turn).
// Without stall_repair, beta is forced to 0 while the robot is on or inside a safe circle (D9). With it (D25):
//   - s = -sigma when L0 > 0, sigma dL0/dpsi > tan(dead_ahead_angle) L0 and sigma u_c.r < 0: the preferred
//     turn would point the robot further into the barrier, the obstacles are not ahead, and the tracker already
//     turns the other way, to the nearer tangent, so the turn joins the tracker's instead of cancelling it;
//   - beta is scaled by min(1, q / q_floor) for the nearest obstacle's q > 0 (0 on the circle), and on or inside
//     (q <= 0) u_o.u = -I n(L0) + v_out (h . n_out): the robot moves out along the nearest obstacle's outward
//     normal n_out at v_out = min(recovery_speed, recovery_gain * depth) times (h . n_out)^2, h its heading.
//     The surge is continuous across the circle and bounded there by |I| / lgb_floor + recovery_speed.
// D26, last, in every case: u_o.u = clamp(u_c.u + u_o.u, min(-surge_limit, u_c.u), max(surge_limit, u_c.u)) - u_c.u,
// the executable surge closest to the one above. B_dot is linear in the surge, so when the clamp acts no executable
// surge reaches the target B_dot and the clamped one is the executable surge with the least B_dot; it never raises
// B_dot above I (u_c alone). |u_o.u| <= surge_limit + |u_c.u|.
// With yaw_precedence (D24): when u_c.r and r_turn have opposite signs, u_o.r = r_turn - w u_c.r with
// w = min(1, (I - J) / (precedence_band J)) (1 when J = 0), so that once I >= (1 + precedence_band) J the yaw of
// u_a = u_c + u_o is the turning term alone, and the yaw stays continuous at activation (w = r_turn = 0 at I = J);
// |u_o.r| <= k_cbf r_max + |u_c.r|.
CbfOutput cbf_avoidance(const Pose2& pose, const VelocityCommand& u_c, const ObstacleSet& obstacles,
                        const CbfParams& params);

}  // namespace trellis::laws
