#include "blocks/world/obstacles/obstacle_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trellis::laws {

ObstacleSample LinearMotion::at(double t) const noexcept {
  const bool moving = t >= t_start;
  const double dt = moving ? t - t_start : 0.0;
  return {x0 + vx * dt, y0 + vy * dt, moving ? vx : 0.0, moving ? vy : 0.0, r_safe};
}

PathMotion::PathMotion(std::span<const Eigen::Vector2d> points, double speed, double r_safe, double t_start,
                       PathEnd end)
    : points_(points.begin(), points.end()), speed_(speed), r_safe_(r_safe), t_start_(t_start), end_(end) {
  if (points_.size() < 2) throw std::invalid_argument("a path needs at least 2 waypoints");
  if (!(std::isfinite(speed) && speed > 0.0)) throw std::invalid_argument("the speed must be finite and > 0");
  if (!(std::isfinite(r_safe) && r_safe > 0.0)) throw std::invalid_argument("r_safe must be finite and > 0");
  if (!std::isfinite(t_start)) throw std::invalid_argument("t_start must be finite");
  if (!points_.front().allFinite()) throw std::invalid_argument("waypoint 0 is not finite");
  if (end == PathEnd::loop) points_.push_back(points_.front());
  cumulative_.assign(1, 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (!points_[i].allFinite()) throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite");
    const double l = (points_[i] - points_[i - 1]).norm();
    if (!(l > 0.0)) {
      throw std::invalid_argument(end == PathEnd::loop && i + 1 == points_.size()
                                      ? std::string("the last waypoint equals the first (a loop closes by itself)")
                                      : "waypoints " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
    }
    cumulative_.push_back(cumulative_.back() + l);
  }
}

ObstacleSample PathMotion::at(double t) const noexcept {
  const double total = cumulative_.back();
  const bool started = t >= t_start_;
  double s = started ? speed_ * (t - t_start_) : 0.0;
  double direction = 1.0;  // +1 forwards along the polyline, -1 backwards
  bool moving = started;
  if (!std::isfinite(s)) {
    s = 0.0;
    moving = false;
  }
  switch (end_) {
    case PathEnd::stop:
      if (s >= total) {
        s = total;
        moving = false;
      }
      break;
    case PathEnd::loop:
      s = std::fmod(s, total);
      break;
    case PathEnd::reverse: {
      const double s2 = std::fmod(s, 2.0 * total);
      if (s2 > total) {
        s = 2.0 * total - s2;
        direction = -1.0;
      } else {
        s = s2;
      }
      break;
    }
  }
  // Segment i spans [cumulative_[i], cumulative_[i + 1]].
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t i = it == cumulative_.begin() ? 0 : static_cast<std::size_t>(it - cumulative_.begin()) - 1;
  i = std::min(i, points_.size() - 2);
  const Eigen::Vector2d a = points_[i], b = points_[i + 1];
  const double l = cumulative_[i + 1] - cumulative_[i];
  const Eigen::Vector2d unit = (b - a) / l;
  const Eigen::Vector2d p = a + unit * (s - cumulative_[i]);
  const Eigen::Vector2d v = moving ? Eigen::Vector2d(direction * speed_ * unit) : Eigen::Vector2d::Zero();
  return {p.x(), p.y(), v.x(), v.y(), r_safe_};
}

}  // namespace trellis::laws
