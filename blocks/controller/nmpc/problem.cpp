#include "blocks/controller/nmpc/problem.h"

#include <algorithm>

namespace trellis::nmpc {

Problem::Problem() : x0(Eigen::Vector3d::Zero()), u_prev(Eigen::Vector2d::Zero()) {
  x_ref.fill(Eigen::Vector3d::Zero());
  u_ref.fill(Eigen::Vector2d::Zero());
  for (auto& stage : obstacles) stage.fill(Eigen::Vector2d::Zero());
}

void Problem::set_obstacles_constant_velocity(int count, const Eigen::Vector2d* positions,
                                              const Eigen::Vector2d* velocities, int horizon,
                                              double sample_time) {
  num_obstacles = std::clamp(count, 0, kMaxObstacles);
  horizon = std::clamp(horizon, 0, kMaxHorizon);
  for (int k = 0; k <= horizon; ++k) {
    for (int j = 0; j < num_obstacles; ++j) {
      obstacles[k][j] = positions[j] + (k * sample_time) * velocities[j];
    }
  }
}

}  // namespace trellis::nmpc
