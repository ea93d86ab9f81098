#include "blocks/controller/safety/filter_barriers.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {

const ParamTable<FilterParams>& FilterParams::param_table() {
  static const ParamTable<FilterParams> table{
      real_field(&FilterParams::max_u, "max_u", "m/s", Interval::above(0), "surge speed limit |u| (Husky: 1)"),
      real_field(&FilterParams::max_r, "max_r", "rad/s", Interval::above(0), "yaw rate limit |r| (Husky: 2)"),
      real_field(&FilterParams::max_du, "max_du", "m/s^2", Interval::above(0),
                 "surge acceleration limit |du/dt| (Husky: 3)"),
      real_field(&FilterParams::max_dr, "max_dr", "rad/s^2", Interval::above(0),
                 "yaw acceleration limit |dr/dt| (Husky: 6)"),
      real_field(&FilterParams::lookahead, "lookahead", "m", Interval::above(0),
                 "distance ahead of the centre of the point the obstacle barriers watch"),
      real_field(&FilterParams::gamma, "gamma", "1/s", Interval::above(0),
                 "barrier decay rate: the margin may shrink at most like exp(-gamma t)"),
      real_field(&FilterParams::weight_u, "weight_u", "s^2/m^2", Interval::above(0),
                 "weight of the surge change in the objective"),
      real_field(&FilterParams::weight_r, "weight_r", "s^2/rad^2", Interval::above(0),
                 "weight of the yaw-rate change in the objective"),
      real_field(&FilterParams::length, "length", "m", Interval::above(0), "footprint length along the heading"),
      real_field(&FilterParams::width, "width", "m", Interval::above(0), "footprint width"),
      real_field(&FilterParams::row_margin, "row_margin", "m", Interval::at_least(0),
                 "gap kept between the footprint and a tree row"),
      real_field(&FilterParams::obstacle_margin, "obstacle_margin", "m", Interval::at_least(0),
                 "gap kept outside every safe circle (e.g. the localisation error's bound)"),
      real_field(&FilterParams::disturbance_u, "disturbance_u", "m/s", Interval::at_least(0),
                 "bound of an additive surge-speed disturbance on the plant (world.disturbance: sqrt(surge_share C_d))"),
      real_field(&FilterParams::disturbance_r, "disturbance_r", "rad/s", Interval::at_least(0),
                 "bound of an additive yaw-rate disturbance on the plant (sqrt((1 - surge_share) C_d))"),
      real_field(&FilterParams::slide_fraction, "slide_fraction", "", Interval::closed(0, 1),
                 "slide along the binding barrier towards the goal when the filtered surge speed falls below this "
                 "share of the nominal one (0: never; docs/safety.md, Liveness)"),
      real_field(&FilterParams::escape_speed, "escape_speed", "m/s", Interval::at_least(0),
                 "speed at which the look-ahead point backs away from the binding barrier when the slide leaves "
                 "the robot stopped (0: never)"),
  };
  return table;
}

namespace {

// The point of the segment nearest to (px, py).
void nearest_on_segment(const RowSegment& s, double px, double py, double& qx, double& qy) {
  const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::clamp(((px - s.x0) * dx + (py - s.y0) * dy) / len2, 0.0, 1.0) : 0.0;
  qx = s.x0 + t * dx;
  qy = s.y0 + t * dy;
}

}  // namespace

Barrier obstacle_barrier(const Pose2& pose, const Obstacle& o, double lookahead, double buffer) {
  const double ce = std::cos(pose.psi), se = std::sin(pose.psi);
  const double px = pose.x + lookahead * ce, py = pose.y + lookahead * se;
  const double dx = px - o.x, dy = py - o.y;
  const double d = std::hypot(dx, dy);
  Barrier b;
  b.h = d - (o.r_safe + lookahead + buffer);
  b.lever = lookahead;
  b.bend = lookahead;
  if (d > 0.0) {  // at d = 0 the gradient is undefined: a = b = c = 0 leaves only braking feasible
    const double nx = dx / d, ny = dy / d;
    b.a = nx * ce + ny * se;
    b.b = lookahead * (-nx * se + ny * ce);
    b.c = -(nx * o.vx + ny * o.vy);
    b.nx = nx;
    b.ny = ny;
  }
  return b;
}

Barrier corner_barrier(const Pose2& pose, double sx, double sy, const RowSegment& row, double margin, double lever) {
  const double ce = std::cos(pose.psi), se = std::sin(pose.psi);
  const double ox = ce * sx - se * sy, oy = se * sx + ce * sy;  // R s
  const double kx = pose.x + ox, ky = pose.y + oy;
  double qx = 0.0, qy = 0.0;
  nearest_on_segment(row, kx, ky, qx, qy);
  const double dx = kx - qx, dy = ky - qy;
  const double d = std::hypot(dx, dy);
  Barrier b;
  b.h = d - margin;
  b.lever = lever;
  b.bend = lever;
  if (d > 0.0) {
    const double nx = dx / d, ny = dy / d;
    b.a = nx * ce + ny * se;
    b.b = nx * (-oy) + ny * ox;  // n . J R s, J (x, y) = (-y, x)
    b.nx = nx;
    b.ny = ny;
  }
  return b;
}

Barrier endpoint_barrier(const Pose2& pose, double ex, double ey, double length, double width, double margin,
                         double lever) {
  const double ce = std::cos(pose.psi), se = std::sin(pose.psi);
  const double wx = ex - pose.x, wy = ey - pose.y;
  const double qx = ce * wx + se * wy, qy = -se * wx + ce * wy;  // R^T (s - centre)
  const double hx = 0.5 * length, hy = 0.5 * width;
  const double gx = qx - std::clamp(qx, -hx, hx), gy = qy - std::clamp(qy, -hy, hy);
  const double d = std::hypot(gx, gy);
  Barrier b;
  b.h = d - margin;
  b.lever = lever;
  b.bend = std::hypot(qx, qy);
  if (d > 0.0) {  // inside the box (the row's end under the footprint) the barrier has no gradient
    const double nx = gx / d, ny = gy / d;
    b.a = -nx;
    b.b = nx * qy - ny * qx;
    b.nx = -(ce * nx - se * ny);  // the footprint moves away from the end point along -R g
    b.ny = -(se * nx + ce * ny);
  }
  return b;
}

double closing_margin(const Barrier& b, const VelocityCommand& w, const FilterParams& p) {
  const double closing = std::max(0.0, -(b.a * w.u + b.b * w.r + b.c));
  const double turn = std::acos(std::min(1.0, std::abs(b.a))) / p.max_r;
  return closing * closing / (2.0 * p.max_du) + std::max(0.0, -b.c) * turn;
}

double braking_margin(const VelocityCommand& w, double lever, const FilterParams& p) {
  return w.u * w.u / (2.0 * p.max_du) + lever * w.r * w.r / (2.0 * p.max_dr);
}

std::array<HalfPlane, 4> BarrierConstraint::half_planes() const {
  std::array<HalfPlane, 4> out;
  std::size_t k = 0;
  for (const double su : {1.0, -1.0})
    for (const double sr : {1.0, -1.0})
      out[k++] = {linear.a_u - su * slope_u, linear.a_r - sr * slope_r,
                  linear.bound - su * slope_u * origin.u - sr * slope_r * origin.r};
  return out;
}

BarrierConstraint barrier_constraint(const Barrier& b, const VelocityCommand& w, const FilterParams& p,
                                     double period) {
  const double T = period;
  // The plant's speeds over the tick: the next command lies in the reachable box (|u'| <= min(max_u, |u0| +
  // max_du T), likewise r'), plus the disturbance. While a point moves at most (u_top + r_top lever) T in one
  // tick, the second-order bound uses the bend lever at the tick's start grown by that motion.
  // (a previous command beyond the limit is brought back by at most one step: |u'| >= |u0| - max_du T).
  const double u_top = std::max(std::min(p.max_u, std::abs(w.u) + p.max_du * T), std::abs(w.u) - p.max_du * T) +
                       p.disturbance_u;
  const double r_top = std::max(std::min(p.max_r, std::abs(w.r) + p.max_dr * T), std::abs(w.r) - p.max_dr * T) +
                       p.disturbance_r;
  const double bend = b.bend + (u_top + r_top * b.lever) * T;
  // delta <= K (|r'| + D_r) T^2 / 2: |p''| <= |u| |r| + bend r^2 <= (u_top + bend r_top) |r| at the plant's speeds.
  const double k_delta = (u_top + bend * r_top) * T * T / 2.0;
  const double delta_at_w0 = k_delta * (std::abs(w.r) + p.disturbance_r);
  const double pushed = T * (std::abs(b.a) * p.disturbance_u + std::abs(b.b) * p.disturbance_r);
  BarrierConstraint out;
  out.origin = w;
  if (b.margin == Barrier::Margin::closing) {
    const double k = std::max(0.0, -(b.a * w.u + b.b * w.r + b.c)) / p.max_du;
    const double g = (std::abs(b.a) * p.max_du + std::abs(b.b) * p.max_dr) * T / (2.0 * p.max_du);
    const double H = b.h - closing_margin(b, w, p);
    out.linear = {(T + k) * b.a, (T + k) * b.b,
                  -p.gamma * T * H - T * b.c + k * (b.a * w.u + b.b * w.r) + delta_at_w0 + pushed};
    out.slope_u = g * std::abs(b.a);
    out.slope_r = g * std::abs(b.b) + k_delta;
    return out;
  }
  const double H = b.h - braking_margin(w, b.lever, p);
  out.linear = {T * b.a - w.u / p.max_du, T * b.b - b.lever * w.r / p.max_dr,
                -p.gamma * T * H - T * b.c - w.u * w.u / p.max_du - b.lever * w.r * w.r / p.max_dr + delta_at_w0 +
                    pushed};
  out.slope_u = T / 2.0;
  out.slope_r = b.lever * T / 2.0 + k_delta;
  return out;
}

}  // namespace trellis::laws
