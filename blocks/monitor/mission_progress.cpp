#include "blocks/monitor/mission_progress.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace trellis::laws {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d closest_point(const Eigen::Vector2d& p, const Segment& s) noexcept {
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double f = len2 > 0.0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return s.a + f * d;
}

// Narrows the gap on the side of `toward` (a boundary's nearest point seen from the centre) to `gap`.
void narrow(PassageGaps& g, const Eigen::Vector2d& tangent, const Eigen::Vector2d& toward, double gap) noexcept {
  const double side = cross(tangent, toward);
  if (side >= 0.0) g.left = std::min(g.left, gap);
  if (side <= 0.0) g.right = std::min(g.right, gap);
}

}  // namespace

MissionPath::MissionPath(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("a mission path needs at least 2 points");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double len = (points_[i] - points_[i - 1]).norm();
    if (!(len > 0.0)) throw std::invalid_argument("mission path point " + std::to_string(i) + " repeats the one before");
    cumulative_.push_back(cumulative_.back() + len);
  }
}

PathPoint MissionPath::nearest(const Eigen::Vector2d& p, double s_from, double s_to) const noexcept {
  s_from = std::clamp(s_from, 0.0, length());
  s_to = std::clamp(s_to, s_from, length());
  PathPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const double s0 = cumulative_[i], s1 = cumulative_[i + 1];
    if (s1 < s_from || s0 > s_to) continue;
    const Eigen::Vector2d d = points_[i + 1] - points_[i];
    const double len = s1 - s0;
    // The segment's part inside the window, as fractions of the segment.
    const double f_lo = std::max(0.0, (s_from - s0) / len), f_hi = std::min(1.0, (s_to - s0) / len);
    const double f = std::clamp((p - points_[i]).dot(d) / (len * len), f_lo, f_hi);
    const double dist = (p - (points_[i] + f * d)).norm();
    if (dist < best.distance) best = {s0 + f * len, dist, d / len};
  }
  return best;
}

PassageGaps passage_gaps(const Circle& obstacle, const Eigen::Vector2d& tangent, std::span<const Segment> rows,
                         std::span<const Circle> others, double half_width, double open_gap) noexcept {
  PassageGaps g{open_gap, open_gap};
  for (const Segment& row : rows) {
    const Eigen::Vector2d q = closest_point(obstacle.centre, row);
    narrow(g, tangent, q - obstacle.centre, (q - obstacle.centre).norm() - obstacle.radius - half_width);
  }
  for (const Circle& o : others) {
    const Eigen::Vector2d to = o.centre - obstacle.centre;
    narrow(g, tangent, to, to.norm() - obstacle.radius - o.radius);
  }
  return g;
}

}  // namespace trellis::laws
