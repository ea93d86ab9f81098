#pragma once
// Closed-loop simulation helpers shared by the closed-loop tests and nmpc_bench: reference paths (straight line,
// circle, the orchard serpentine), constant-velocity obstacles, the exact unicycle plant, and filling an
// nmpc::Problem for the horizon from them.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "blocks/controller/nmpc/params.h"
#include "blocks/controller/nmpc/problem.h"

namespace trellis::nmpc::sim {

struct RefPoint {
  Eigen::Vector3d x;  // x_d, y_d, psi_d (continuous, not wrapped)
  Eigen::Vector2d u;  // u_d, r_d
};

class Path {
 public:
  virtual ~Path() = default;
  virtual RefPoint at(double t) const = 0;
  virtual double duration() const = 0;
};

class StraightLine : public Path {
 public:
  StraightLine(Eigen::Vector2d start, double heading, double speed, double duration)
      : start_(start), heading_(heading), speed_(speed), duration_(duration) {}
  RefPoint at(double t) const override {
    const Eigen::Vector2d dir(std::cos(heading_), std::sin(heading_));
    const Eigen::Vector2d p = start_ + speed_ * t * dir;
    return {Eigen::Vector3d(p(0), p(1), heading_), Eigen::Vector2d(speed_, 0.0)};
  }
  double duration() const override { return duration_; }

 private:
  Eigen::Vector2d start_;
  double heading_, speed_, duration_;
};

class Circle : public Path {
 public:
  // Counter-clockwise circle through `start` with initial heading 0 (centre above the start).
  Circle(Eigen::Vector2d start, double radius, double speed, double duration)
      : start_(start), radius_(radius), speed_(speed), duration_(duration) {}
  RefPoint at(double t) const override {
    const double a = speed_ * t / radius_;
    const Eigen::Vector2d c = start_ + Eigen::Vector2d(0.0, radius_);
    return {Eigen::Vector3d(c(0) + radius_ * std::sin(a), c(1) - radius_ * std::cos(a), a),
            Eigen::Vector2d(speed_, speed_ / radius_)};
  }
  double duration() const override { return duration_; }

 private:
  Eigen::Vector2d start_;
  double radius_, speed_, duration_;
};

// The orchard serpentine: `aisles` straight passes of `length` along +-X, spaced `spacing` apart in Y, joined by
// semicircular headland turns of radius spacing / 2 (left turns at x = length, right turns at x = 0). Starts at
// the origin heading +X; travelled at `speed`; beyond the end the last pass is extended.
class Serpentine : public Path {
 public:
  Serpentine(int aisles, double length, double spacing, double speed)
      : aisles_(aisles), length_(length), spacing_(spacing), radius_(spacing / 2), speed_(speed) {}
  double total_length() const { return aisles_ * length_ + (aisles_ - 1) * M_PI * radius_; }
  double duration() const override { return total_length() / speed_; }
  RefPoint at(double t) const override {
    double s = std::max(0.0, speed_ * t);
    const double seg = length_ + M_PI * radius_;
    int i = std::min(static_cast<int>(s / seg), aisles_ - 1);
    double rem = s - i * seg;
    const bool east = (i % 2 == 0);
    const double y = i * spacing_;
    if (rem <= length_ || i == aisles_ - 1) {
      const double x = east ? rem : length_ - rem;
      return {Eigen::Vector3d(x, y, east ? 0.0 : M_PI), Eigen::Vector2d(speed_, 0.0)};
    }
    const double a = (rem - length_) / radius_;  // angle turned so far
    if (east) {  // left turn about (length, y + R), heading 0 -> pi
      return {Eigen::Vector3d(length_ + radius_ * std::sin(a), y + radius_ - radius_ * std::cos(a), a),
              Eigen::Vector2d(speed_, speed_ / radius_)};
    }
    // right turn about (0, y + R), heading pi -> 0
    return {Eigen::Vector3d(-radius_ * std::sin(a), y + radius_ - radius_ * std::cos(a), M_PI - a),
            Eigen::Vector2d(speed_, -speed_ / radius_)};
  }

 private:
  int aisles_;
  double length_, spacing_, radius_, speed_;
};

struct Obstacle {
  Eigen::Vector2d p0;                           // position at t = 0
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // constant velocity
  Eigen::Vector2d at(double t) const { return p0 + t * v; }
};

// Exact integration of the unicycle over dt with the input held.
inline Eigen::Vector3d plant_step(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double dt) {
  const double psi = x(2), r = u(1);
  if (std::abs(r) < 1e-9) {
    return {x(0) + u(0) * dt * std::cos(psi), x(1) + u(0) * dt * std::sin(psi), psi};
  }
  const double psi1 = psi + r * dt;
  return {x(0) + u(0) / r * (std::sin(psi1) - std::sin(psi)), x(1) + u(0) / r * (std::cos(psi) - std::cos(psi1)),
          psi1};
}

inline void fill_problem(const Params& p, const Path& path, double t, const Eigen::Vector3d& x,
                         const Eigen::Vector2d& u_prev, const std::vector<Obstacle>& obstacles, Problem& pb) {
  pb.x0 = x;
  pb.u_prev = u_prev;
  for (int k = 0; k <= p.horizon; ++k) {
    const RefPoint rp = path.at(t + k * p.sample_time);
    pb.x_ref[static_cast<std::size_t>(k)] = rp.x;
    pb.u_ref[static_cast<std::size_t>(k)] = rp.u;
  }
  pb.num_obstacles = static_cast<int>(obstacles.size());
  for (int k = 0; k <= p.horizon; ++k) {
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      pb.obstacles[static_cast<std::size_t>(k)][j] = obstacles[j].at(t + k * p.sample_time);
    }
  }
}

inline double clearance(const Eigen::Vector3d& x, const std::vector<Obstacle>& obstacles, double t) {
  double c = 1e9;
  for (const Obstacle& o : obstacles) c = std::min(c, (x.head<2>() - o.at(t)).norm());
  return c;
}

inline double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace trellis::nmpc::sim
