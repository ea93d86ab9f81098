// Helpers of the safety filter's tests: seeded random numbers, the ideal unicycle (exact arcs under a held
// command) and an actuator limiter at the Husky's limits, and an exact footprint-vs-segment overlap test written
// independently of the filter's barriers.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "blocks/controller/safety/filter.h"

namespace trellis::laws::testing {

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

// The unicycle under a command held for dt, integrated exactly (an arc, or a straight line when r = 0).
inline Pose2 unicycle_arc(const Pose2& p, const VelocityCommand& w, double dt) {
  const double psi1 = p.psi + w.r * dt;
  if (std::abs(w.r) < 1e-12) return {p.x + w.u * dt * std::cos(p.psi), p.y + w.u * dt * std::sin(p.psi), psi1};
  return {p.x + w.u / w.r * (std::sin(psi1) - std::sin(p.psi)), p.y + w.u / w.r * (std::cos(p.psi) - std::cos(psi1)),
          psi1};
}

// The plant-side limiter: magnitude and rate limits per period, as the real base applies them.
inline VelocityCommand limited(const VelocityCommand& cmd, const VelocityCommand& last, const FilterParams& p,
                               double period) {
  const auto one = [&](double v, double v0, double limit, double rate) {
    return std::clamp(std::clamp(v, v0 - rate * period, v0 + rate * period), -limit, limit);
  };
  return {one(cmd.u, last.u, p.max_u, p.max_du), one(cmd.r, last.r, p.max_r, p.max_dr)};
}

// Whether the closed segments [a, b] and [c, d] share a point (orientation tests).
inline bool segments_touch(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
  const auto orient = [](double px, double py, double qx, double qy, double rx, double ry) {
    return (qx - px) * (ry - py) - (qy - py) * (rx - px);
  };
  const auto on = [](double px, double py, double qx, double qy, double rx, double ry) {
    return std::min(px, qx) <= rx && rx <= std::max(px, qx) && std::min(py, qy) <= ry && ry <= std::max(py, qy);
  };
  const double o1 = orient(ax, ay, bx, by, cx, cy), o2 = orient(ax, ay, bx, by, dx, dy);
  const double o3 = orient(cx, cy, dx, dy, ax, ay), o4 = orient(cx, cy, dx, dy, bx, by);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  return (o1 == 0 && on(ax, ay, bx, by, cx, cy)) || (o2 == 0 && on(ax, ay, bx, by, dx, dy)) ||
         (o3 == 0 && on(cx, cy, dx, dy, ax, ay)) || (o4 == 0 && on(cx, cy, dx, dy, bx, by));
}

// Whether the length x width rectangle at the pose overlaps the row: a row end inside it, or the row crossing
// one of its four sides.
inline bool footprint_overlaps(const Pose2& pose, double length, double width, const RowSegment& s) {
  const double c = std::cos(pose.psi), sn = std::sin(pose.psi), hx = 0.5 * length, hy = 0.5 * width;
  const auto inside = [&](double x, double y) {
    const double qx = c * (x - pose.x) + sn * (y - pose.y), qy = -sn * (x - pose.x) + c * (y - pose.y);
    return std::abs(qx) <= hx && std::abs(qy) <= hy;
  };
  if (inside(s.x0, s.y0) || inside(s.x1, s.y1)) return true;
  double kx[4], ky[4];
  const double bx[4] = {hx, -hx, -hx, hx}, by[4] = {hy, hy, -hy, -hy};
  for (int k = 0; k < 4; ++k) {
    kx[k] = pose.x + c * bx[k] - sn * by[k];
    ky[k] = pose.y + sn * bx[k] + c * by[k];
  }
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    if (segments_touch(kx[k], ky[k], kx[n], ky[n], s.x0, s.y0, s.x1, s.y1)) return true;
  }
  return false;
}

}  // namespace trellis::laws::testing
