#pragma once
// Unicycle kinematics, paper Eqs. (1), (2), (9).

#include <Eigen/Core>
#include <cmath>

namespace trellis {

// Eq. (9) with g of Eq. (2): d[x, y, psi]/dt = g(psi) (u + d), u = [u, r], d = [d_x, d_psi].
inline Eigen::Vector3d unicycle_rate(const Eigen::Vector3d& pose, const Eigen::Vector2d& command,
                                     const Eigen::Vector2d& disturbance) {
  const double surge = command[0] + disturbance[0];
  const double yaw_rate = command[1] + disturbance[1];
  return {surge * std::cos(pose[2]), surge * std::sin(pose[2]), yaw_rate};
}

}  // namespace trellis
