#pragma once
// One instance of the optimal control problem (44): the measured state, the reference window, the last applied
// input and the predicted obstacle positions. Fixed capacity (no heap): fill it in place every tick.

#include <array>

#include <Eigen/Core>

#include "blocks/controller/nmpc/params.h"

namespace trellis::nmpc {

struct Problem {
  Problem();

  Eigen::Vector3d x0;  // measured state [x, y, psi] (44b)

  // Reference at t + k T_s. x_ref[k] for k = 1..N enters the state cost (x_ref[0] is accepted and ignored: x_0 is
  // fixed, so its cost term is a constant); u_ref[k] for k = 0..N-1 enters the input-tracking cost (45c).
  std::array<Eigen::Vector3d, kMaxHorizon + 1> x_ref;
  std::array<Eigen::Vector2d, kMaxHorizon + 1> u_ref;

  Eigen::Vector2d u_prev;  // u_{-1} of the smoothing term (45d): the input applied over the last interval

  // Predicted obstacle centres: obstacles[k][j] is obstacle j at t + k T_s, k = 0..N, j < num_obstacles.
  int num_obstacles = 0;
  std::array<std::array<Eigen::Vector2d, kMaxObstacles>, kMaxHorizon + 1> obstacles;

  // Fills obstacles[k][j] = position_j + k T_s velocity_j for k = 0..horizon (constant-velocity prediction).
  // count is clamped to [0, kMaxObstacles].
  void set_obstacles_constant_velocity(int count, const Eigen::Vector2d* positions,
                                       const Eigen::Vector2d* velocities, int horizon, double sample_time);
};

}  // namespace trellis::nmpc
