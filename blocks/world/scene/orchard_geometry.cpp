#include "blocks/world/scene/orchard_geometry.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

int sign(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }

// p on the closed segment [a, b], given that a, b, p are collinear.
bool on_collinear_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) && p.y() >= std::min(a.y(), b.y()) &&
         p.y() <= std::max(a.y(), b.y());
}

}  // namespace

double point_segment_distance(const Eigen::Vector2d& p, const Segment& s) noexcept {
  const Eigen::Vector2d d = s.b - s.a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - s.a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (s.a + t * d - p).norm();
}

double box_signed_distance(const Eigen::Vector2d& q, double hx, double hy) noexcept {
  const double dx = std::abs(q.x()) - hx, dy = std::abs(q.y()) - hy;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  return outside + std::min(std::max(dx, dy), 0.0);
}

double circle_clearance(const Eigen::Vector2d& centre, double radius, const Segment& s) noexcept {
  return point_segment_distance(centre, s) - radius;
}

double rectangle_clearance(const Pose2& pose, double length, double width, const Segment& s) noexcept {
  const double hx = 0.5 * length, hy = 0.5 * width;
  const double c = std::cos(pose.psi), sn = std::sin(pose.psi);
  auto to_body = [&](const Eigen::Vector2d& p) {
    const double dx = p.x() - pose.x, dy = p.y() - pose.y;
    return Eigen::Vector2d(c * dx + sn * dy, -sn * dx + c * dy);
  };
  const Eigen::Vector2d A = to_body(s.a), B = to_body(s.b), D = B - A;
  double best = std::min(box_signed_distance(A, hx, hy), box_signed_distance(B, hx, hy));
  // Breakpoints of the signed distance along the segment (the inside case).
  auto try_root = [&](double offset, double slope) {  // offset + t slope = 0
    if (slope != 0.0) {
      const double t = -offset / slope;
      if (t > 0.0 && t < 1.0) best = std::min(best, box_signed_distance(A + t * D, hx, hy));
    }
  };
  try_root(A.x(), D.x());
  try_root(A.y(), D.y());
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      try_root(sx * A.x() - sy * A.y() - (hx - hy), sx * D.x() - sy * D.y());
    }
  }
  // Box corners against the segment (the outside case).
  const Segment body{A, B};
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      best = std::min(best, point_segment_distance(Eigen::Vector2d(sx * hx, sy * hy), body));
    }
  }
  return best;
}

int side_of(const Segment& s, const Eigen::Vector2d& p) noexcept { return sign(cross(s.b - s.a, p - s.a)); }

bool segments_intersect(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Segment& s) noexcept {
  const int o1 = sign(cross(p1 - p0, s.a - p0));
  const int o2 = sign(cross(p1 - p0, s.b - p0));
  const int o3 = sign(cross(s.b - s.a, p0 - s.a));
  const int o4 = sign(cross(s.b - s.a, p1 - s.a));
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_collinear_segment(p0, p1, s.a)) return true;
  if (o2 == 0 && on_collinear_segment(p0, p1, s.b)) return true;
  if (o3 == 0 && on_collinear_segment(s.a, s.b, p0)) return true;
  if (o4 == 0 && on_collinear_segment(s.a, s.b, p1)) return true;
  return false;
}

int count_crossings(std::span<const Segment> lines, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                    std::span<double> sides) noexcept {
  if (!from.allFinite() || !to.allFinite()) return 0;
  int crossings = 0;
  const std::size_t n = std::min(lines.size(), sides.size());
  for (std::size_t i = 0; i < n; ++i) {
    const int before = sign(sides[i]);
    int now = side_of(lines[i], to);
    if (now == 0) now = before;  // on the line: still on the side it came from
    if (before != 0 && now != before && segments_intersect(from, to, lines[i])) ++crossings;
    sides[i] = now;
  }
  return crossings;
}

}  // namespace trellis::laws
