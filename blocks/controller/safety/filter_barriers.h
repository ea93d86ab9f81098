// The safety filter's barriers (docs/safety.md): for each obstacle and each tree row a distance h >= 0 that must
// stay non-negative, its time derivative along the unicycle, affine in the command (u, r), and the step that turns
// it into one linear constraint on the next command under the actuator limits. Pure functions, no allocation.
#pragma once

#include <array>
#include <cmath>

#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/safety/filter_qp.h"
#include "blocks/library/types.h"
#include "runtime/param_table.h"

namespace trellis::laws {

// A tree row (or any wall) as a segment from (x0, y0) to (x1, y1), world frame [m].
struct RowSegment {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

struct FilterParams {
  double max_u = 1.0;        // |u| <= max_u [m/s] (Husky A200)
  double max_r = 2.0;        // |r| <= max_r [rad/s] (Husky A200)
  double max_du = 3.0;       // |du/dt| <= max_du [m/s^2] (Husky A200)
  double max_dr = 6.0;       // |dr/dt| <= max_dr [rad/s^2] (Husky A200)
  double lookahead = 0.1;    // l: the obstacle barriers watch the point l ahead of the centre [m]
  double gamma = 2.0;        // class-K rate: H may shrink at most like e^{-gamma t} [1/s]
  double weight_u = 1.0;     // weight of (u - u_d)^2 in the objective [s^2/m^2]
  double weight_r = 0.25;    // weight of (r - r_d)^2 [s^2/rad^2]
  double length = 1.0;       // footprint length along the heading [m] (Husky: 1 m)
  double width = 1.0;        // footprint width [m] (the paper's 1 m)
  double row_margin = 0.0;   // extra gap kept between the footprint and a tree row [m]
  double obstacle_margin = 0.0;  // extra gap kept outside every safe circle [m] (e.g. the localisation error)
  double disturbance_u = 0.0;  // bound of an additive surge disturbance on the plant, |d_u| [m/s]
  double disturbance_r = 0.0;  // bound of an additive yaw-rate disturbance on the plant, |d_r| [rad/s]
  // Liveness (filter_liveness.h): slide along the binding barrier when the filtered surge speed falls below this
  // share of the reachable nominal one (0: never) [-]; back away from it at this speed when the slide leaves the
  // robot stopped (0: never) [m/s].
  double slide_fraction = 0.5;
  double escape_speed = 0.3;

  static const ParamTable<FilterParams>& param_table();  // every field's declaration (runtime/param_table.h)
};

// h and its derivative along the unicycle x' = u cos psi, y' = u sin psi, psi' = r:
//   h_dot = a u + b r + c,
// `lever`: every point whose motion moves h lies within `lever` of the centre, so h changes at most by
// (|u| + lever |r|) per second (h is 1-Lipschitz in those points); `bend`: the lever that bounds h's second-order
// change over a tick (docs/safety.md, "Discretisation").
struct Barrier {
  double h = kInf;  // [m]
  double a = 0.0;   // [-]
  double b = 0.0;   // [m/rad]
  double c = 0.0;   // [m/s]
  double lever = 0.0;
  double bend = 0.0;
  double nx = 0.0, ny = 0.0;  // world-frame unit direction in which moving the robot increases h (0: none)
  double ox = 0.0, oy = 0.0;  // the way round it, if only one leads past it (a row's end: away from the row)
  // H = h - M(w): braking, M = braking_margin (static obstacles, rows); closing, M = closing_margin (a moving
  // obstacle, see below).
  enum class Margin { braking, closing } margin = Margin::braking;
};

// The look-ahead point p = (x + l cos psi, y + l sin psi) against a (moving) obstacle's safe circle, inflated by l
// so that h >= 0 keeps the centre out of it (|centre - o| >= |p - o| - l):
//   h = |p - o| - (r_safe + l),  n = (p - o) / |p - o|,  p_dot = u e + l r e_perp  (e = (cos, sin), e_perp = (-sin,
//   cos)), o_dot = v:  h_dot = n . (p_dot - v) = (n . e) u + l (n . e_perp) r - n . v.
// `buffer` [m] is added to the radius (the obstacle margin).
Barrier obstacle_barrier(const Pose2& pose, const Obstacle& o, double lookahead, double buffer);

// The margin of a moving obstacle's barrier: the distance the look-ahead point still closes on it while the
// closing speed s = -h_dot(w) = n . v - a u - b r is brought to 0 at max_du, M = max(0, s)^2 / (2 max_du).
// Against an obstacle that keeps coming the robot must not only stop but recede at the obstacle's approaching
// speed, and braking_margin, which grows with the robot's own speed, would forbid receding fast; this one is 0
// while the robot recedes, and for a follower that keeps the obstacle's pace (an obstacle moving away, or across
// the robot's path, costs nothing), and grows with the speed at which the two actually close. Plus what an
// approaching obstacle closes while the robot turns to face away from it (reversing recedes only along e):
// max(0, n . v) acos(|a|) / max_r. Its first term enters the constraint with its gradient; the second, like the
// change of n and v over a tick, does not (docs/safety.md: the moving-obstacle claim is not proven).
double closing_margin(const Barrier& b, const VelocityCommand& w, const FilterParams& p);

// One corner of the footprint (body offset (sx, sy)) against a row: h = dist(corner, segment) - margin. The
// corner k = centre + R(psi) s moves with k_dot = u e + r J R s (J: +90 deg), and with n the unit vector from the
// segment's nearest point to the corner, h_dot = (n . e) u + (n . J R s) r.
Barrier corner_barrier(const Pose2& pose, double sx, double sy, const RowSegment& row, double margin, double lever);

// A row's end point s against the footprint box |q_x| <= length/2, |q_y| <= width/2 in the body frame:
// q = R^T (s - centre), h = dist(q, box) - margin. q_dot = -u e_x - r J q, so with g the unit vector from the
// box's nearest point to q, h_dot = -g_x u + (g_x q_y - g_y q_x) r.
Barrier endpoint_barrier(const Pose2& pose, double ex, double ey, double length, double width, double margin,
                         double lever);

// The braking margin M(w) = u^2 / (2 max_du) + lever r^2 / (2 max_dr): braking both u and r at the largest
// rates moves any point within `lever` of the centre by at most M, and M shrinks under braking at least as fast
// as h can (docs/safety.md, "The backup").
double braking_margin(const VelocityCommand& w, double lever, const FilterParams& p);

// The constraint on the next command w' = (u', r') (held for one period T) that keeps H = h - M(w) from shrinking
// faster than (1 - gamma T) per tick, from the current command w0 = (u0, r0) (docs/safety.md, "The constraint"):
//   a_u u' + a_r r' - slope_u |u' - u0| - slope_r |r' - r0| >= bound,
// concave and piecewise linear in w', so the intersection of the four half-planes of `half_planes`. The absolute
// values carry the hold's second-order terms, which vanish at w' = w0: with Delta = w' - w0 (|Delta| within one
// rate step s = (max_du T, max_dr T)),
//   h' >= h + T (a u' + b r' + c) - delta,  delta <= K (|r'| + D_r) T^2 / 2 <= K (|r0| + D_r + |Delta_r|) T^2 / 2,
//       K = u_top + bend r_top (the largest plant speeds in the reachable box, disturbance included)
//   M(w') = M(w0) + grad M(w0) . Delta + Delta_u^2 / (2 max_du) + lever Delta_r^2 / (2 max_dr)
//        <= M(w0) + grad M(w0) . Delta + (T / 2) |Delta_u| + lever (T / 2) |Delta_r|      (Delta^2 <= s |Delta|)
//   h' - M(w') >= (1 - gamma T) (h - M(w0))
// <=  (T a - u0 / max_du) u' + (T b - lever r0 / max_dr) r' - (T/2) |Delta_u| - (lever T/2 + K T^2/2) |Delta_r|
//       >= -gamma T (h - M(w0)) - T c - u0^2 / max_du - lever r0^2 / max_dr + K (|r0| + D_r) T^2 / 2.
// With a bounded disturbance on the plant's velocities (x' = (u + d_u) cos psi, psi' = r + d_r), h_dot is lower by
// at most |a| D_u + |b| D_r: the bound grows by T (|a| D_u + |b| D_r).
// With the closing margin instead (a moving obstacle), the same steps with M = closing_margin: its gradient is
// -k (a, b), k = max(0, s(w0)) / max_du (of its first term), and its curvature term
// (a Delta_u + b Delta_r)^2 / (2 max_du) <= G (|a| |Delta_u| + |b| |Delta_r|), G = (|a| s_u + |b| s_r) / (2 max_du):
//   (T + k) (a u' + b r') - G |a| |Delta_u| - (G |b| + K T^2/2) |Delta_r|
//       >= -gamma T (h - M(w0)) - T c + k (a u0 + b r0) + K (|r0| + D_r) T^2 / 2.
struct BarrierConstraint {
  HalfPlane linear;             // a_u, a_r, bound
  double slope_u = 0.0, slope_r = 0.0;
  VelocityCommand origin;       // w0
  // lhs - bound at w: >= 0 is the constraint.
  double room(const VelocityCommand& w) const {
    return linear.a_u * w.u + linear.a_r * w.r - slope_u * std::abs(w.u - origin.u) -
           slope_r * std::abs(w.r - origin.r) - linear.bound;
  }
  // The four half-planes whose intersection it is (one per sign of Delta_u, Delta_r: -s |x| = min over +-s x).
  std::array<HalfPlane, 4> half_planes() const;
};

BarrierConstraint barrier_constraint(const Barrier& b, const VelocityCommand& w, const FilterParams& p, double period);

}  // namespace trellis::laws
