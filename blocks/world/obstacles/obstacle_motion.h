// Obstacle motion for world.obstacles: static, constant velocity from a start position, or along a polyline
// of waypoints at a constant speed. Positions are exact functions of time (no integration): a CBF fed by these
// sees the same obstacle at t whatever the rate it runs at.
//
// Signal convention (shared with the CBF, the NMPC and the monitors): each obstacle is 5 numbers
// [x, y, vx, vy, r_safe] (m, m, m/s, m/s, m), world frame; a slot with r_safe <= 0 is absent.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace trellis::laws {

struct ObstacleSample {
  double x = 0.0, y = 0.0;    // [m]
  double vx = 0.0, vy = 0.0;  // [m/s]
  double r_safe = 0.0;        // [m]; <= 0: absent
};

// Constant velocity from (x0, y0) once t >= t_start; before t_start it waits at (x0, y0) with zero velocity.
// vx = vy = 0 is a static obstacle.
struct LinearMotion {
  double x0 = 0.0, y0 = 0.0;
  double vx = 0.0, vy = 0.0;
  double r_safe = 0.6;
  double t_start = 0.0;

  // p(t) = p0 + v max(0, t - t_start); velocity v for t >= t_start, else 0.
  ObstacleSample at(double t) const noexcept;
};

// What a path obstacle does at the end of its polyline.
enum class PathEnd {
  stop,     // stays at the last waypoint, velocity 0
  loop,     // drives back to the first waypoint along a closing segment and starts over
  reverse,  // drives the polyline backwards, then forwards again (back and forth)
};

// Constant speed along a polyline, starting at its first waypoint at t_start (waiting there before).
// Arc length s(t) = speed max(0, t - t_start); the position is the point at arc length s (with the end rule),
// the velocity is speed times the unit direction of the current segment (it jumps at corners).
class PathMotion {
 public:
  // Throws std::invalid_argument for fewer than 2 points, a zero-length segment, non-finite values,
  // speed <= 0 or r_safe <= 0.
  PathMotion(std::span<const Eigen::Vector2d> points, double speed, double r_safe, double t_start, PathEnd end);

  ObstacleSample at(double t) const noexcept;
  double length() const noexcept { return cumulative_.back(); }  // including the closing segment for loop

 private:
  std::vector<Eigen::Vector2d> points_;  // for loop: the first point repeated at the end
  std::vector<double> cumulative_;       // arc length at each point
  double speed_, r_safe_, t_start_;
  PathEnd end_;
};

}  // namespace trellis::laws
